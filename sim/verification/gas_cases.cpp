// Gas verification cases of thesis appendix B / §2.4 and VALIDATION.md §2-3, in the box frame.
#include "sim/verification/gas_cases.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <memory>

#include "sim/coupling/drag.h"
#include "sim/coupling/drag_closures.h"
#include "sim/coupling/void_fraction.h"
#include "sim/gas/compile_gas.h"
#include "sim/gas/flow_solver.h"
#include "sim/gas/grid.h"
#include "sim/gas/moving_walls.h"
#include "sim/model.h"
#include "sim/scene/compile_scene.h"
#include "sim/step.h"
#include "sim/state.h"
#include "sim/workspace.h"

namespace vibrobed::sim {

namespace {

constexpr double kAtm = 101325;
constexpr double kAmplitude = 9.0e-4, kFrequency = 55;  // thesis §2.4.1
const Vec3 kColumn{8.25e-3, 6.5e-4, 8.25e-3};           // 25 x 1 x 25 cells of 3.3e-4 x 6.5e-4 x 3.3e-4 m

std::string fmt(const char* format, double v) {
  char buf[256];
  std::snprintf(buf, sizeof buf, format, v);
  return buf;
}

struct GasCase {
  Model model;
  State state;
  Workspace work;
};

std::unique_ptr<GasCase> makeCase(const std::string& gasToml, const Vec3& box, double amplitude, double frequency,
                                  const Vec3& gravity, const std::function<void(State&)>& addParticles = {}) {
  auto c = std::make_unique<GasCase>();
  c->model.box.size = box;
  c->model.vibration.amplitude = amplitude;
  c->model.vibration.frequency = frequency;
  c->model.gravity = gravity;
  const Scene scene = parseScene("[gas]\n" + gasToml);
  SceneReader reader(scene);
  compileGas(reader, c->model);
  reader.checkAllKeysUsed();
  if (addParticles) addParticles(c->state);
  initGasState(c->model, c->state);
  return c;
}

void addParticle(State& s, const Vec3& x, double radius, double invMass) {
  s.position.push_back(x);
  s.velocity.push_back({});
  s.force.push_back({});
  s.radius.push_back(radius);
  s.invMass.push_back(invMass);
  ++s.nParticles;
}

// fraction of samples within 2 % of the analytic value, counting those above 5 % of the amplitude
struct SampleCounter {
  long long samples = 0, good = 0;
  double maxError = 0;
  void add(double measured, double analytic, double amplitude) {
    if (std::fabs(analytic) <= 0.05 * amplitude) return;
    const double err = std::fabs(measured - analytic) / std::fabs(analytic);
    ++samples;
    good += err <= 0.02;
    maxError = std::max(maxError, err);
  }
  double fraction() const { return samples ? double(good) / samples : 0; }
};

// the gas layers of a lab-frame grid (all layers in the box frame)
struct GasLayers {
  int first = 0, last = 0;
};
GasLayers gasLayers(const GasCase& c) {
  const GasGrid g(c.model.gas);
  GasLayers l{g.n[2], -1};
  for (int k = 0; k < g.n[2]; ++k)
    if (layerActive(c.state.gas.wallFraction[k])) l.first = std::min(l.first, k), l.last = std::max(l.last, k);
  return l;
}

// shared by G1 and G3: lab-frame u_z on every interior z face, dp/dz on every z face, over `periods`.
// Box frame: the backward-Euler pressure balances the mean body force over the step, time level
// t - DT/2, and u_z = v_box(t) exactly. Lab frame: continuity makes u_z the mean plate velocity over
// the step (time level t - DT/2), and dp/dz balances its change between two steps (t - DT). The
// faces checked in the lab frame are those with gas on both sides, the cut cells' included; the
// lower and upper CSV columns are the faces over the bottom cut cell and under the top one.
CaseResult runVibratedColumn(CaseResult r, GasCase& c, double inflow, double periods) {
  const GasModel& gas = c.model.gas;
  const GasGrid g(gas);
  const bool lab = gas.labFrame();
  const double A = c.model.vibration.amplitude, f = c.model.vibration.frequency;
  const double DT = gas.timeStep, Aw = A * c.model.vibration.omega();
  const double gz = c.model.gravity.z, aMax = A * std::pow(c.model.vibration.omega(), 2);
  const long long steps = std::llround(periods / f / DT);
  const int ic = g.n[0] / 2, kc = g.n[2] / 2;
  SampleCounter uz, dpdz, dpdzCut;
  double dpMin = 1e300, dpMax = -1e300;
  long long layerChanges = 0;
  GasLayers layers = gasLayers(c);
  r.csvHeader = "time_s,uz_analytic_m_s,uz_centre_m_s,dpdz_analytic_Pa_m,dpdz_lower_Pa_m,dpdz_centre_Pa_m,dpdz_upper_Pa_m";
  auto dp = [&](int i, int k) {  // on the z face between cells k-1 and k
    return (c.state.gas.pressure[g.cell(i, 0, k)] - c.state.gas.pressure[g.cell(i, 0, k - 1)]) / g.h[2];
  };
  auto rhoFace = [&](int i, int k) {
    return 0.5 * (c.state.gas.density[g.cell(i, 0, k)] + c.state.gas.density[g.cell(i, 0, k - 1)]);
  };
  for (long long s = 1; s <= steps; ++s) {
    c.state.time += DT;
    solveGas(c.model, c.state, c.work);
    const double t = c.state.time;
    const double ua = boxMotionAt(c.model.vibration, lab ? t - 0.5 * DT : t).v + inflow;  // eq. 2.23 / 2.47
    const double aMid = boxMotionAt(c.model.vibration, lab ? t - DT : t - 0.5 * DT).a;
    int kLo = 1, kHi = g.n[2] - 1;  // faces with gas on both sides
    if (lab) {
      const GasLayers now = gasLayers(c);
      layerChanges += std::abs(now.first - layers.first) + std::abs(now.last - layers.last);
      layers = now;
      kLo = layers.first + 1;
      kHi = layers.last;
    }
    for (int k = kLo; k <= kHi; ++k)
      for (int i = 0; i < g.n[0]; ++i) {
        uz.add(labFaceVelocityZ(c.model, c.state, i, 0, k), ua, Aw);
        const double analytic = rhoFace(i, k) * (gz - aMid), scale = rhoFace(i, k) * (std::fabs(gz) + aMax);
        dpdz.add(dp(i, k), analytic, scale);
        if (lab && (k == kLo || k == kHi)) dpdzCut.add(dp(i, k), analytic, scale);
      }
    dpMin = std::min(dpMin, dp(ic, kc));
    dpMax = std::max(dpMax, dp(ic, kc));
    char row[256];
    std::snprintf(row, sizeof row, "%.7e,%.7e,%.7e,%.7e,%.7e,%.7e,%.7e", t, ua, labFaceVelocityZ(c.model, c.state, ic, 0, kc),
                  rhoFace(ic, kc) * (gz - aMid), dp(ic, kLo), dp(ic, kc), dp(ic, kHi));
    r.csvRows.push_back(row);
  }
  r.pass = uz.fraction() >= 0.98 && dpdz.fraction() >= 0.98;
  r.measured = fmt("%.2f%%", 100 * uz.fraction()) + " u_z, " + fmt("%.2f%%", 100 * dpdz.fraction()) + " dp/dz within 2%";
  r.target = ">=98% each";
  r.figures["uz_max_rel_error"] = uz.maxError;
  r.figures["dpdz_max_rel_error"] = dpdz.maxError;
  r.figures["uz_fraction_within_2pc"] = uz.fraction();
  r.figures["dpdz_fraction_within_2pc"] = dpdz.fraction();
  r.details.push_back("u_z samples " + std::to_string(uz.samples) + ", max rel error " + fmt("%.3e", uz.maxError));
  r.details.push_back("dp/dz samples " + std::to_string(dpdz.samples) + ", max rel error " + fmt("%.3e", dpdz.maxError));
  if (lab)
    r.details.push_back("lab frame: dp/dz on the faces over / under the cut cells " + fmt("%.2f%%", 100 * dpdzCut.fraction()) +
                        " within 2% (" + std::to_string(dpdzCut.samples) + " samples), " + std::to_string(layerChanges) +
                        " cell-layer changes");
  const double rho0 = c.state.gas.density[g.cell(ic, 0, kc)];
  r.details.push_back("centre dp/dz range [" + fmt("%.2f", dpMin) + ", " + fmt("%.2f", dpMax) + "] Pa/m, analytic [" +
                      fmt("%.2f", rho0 * (gz - aMax)) + ", " + fmt("%.2f", rho0 * (gz + aMax)) + "] Pa/m");
  r.details.push_back("pressure iterations in the last step " + std::to_string(c.state.gas.pressureIterations) +
                      ", max |def/(eps rho)| " + fmt("%.2e", c.state.gas.maxMassDefect));
  return r;
}

// the lab frame: the grid fixed, plates moving (thesis §2.3); `moving` = gas.moving_walls
std::string frameToml(bool lab, const std::string& moving) {
  return lab ? "frame = \"lab\"\nmoving_walls = \"" + moving + "\"\n" : "";
}

std::string columnToml(double pressure, double viscosity, double timeStep, int cells = 25) {
  const std::string n = std::to_string(cells);
  return "pressure = " + fmt("%.17g", pressure) + "\nviscosity = " + fmt("%.17g", viscosity) +
         "\ntemperature = 293.15\nmolar_mass = 28.8e-3\ncells = [" + n + ", 1, " + n + "]\ntime_step = " +
         fmt("%.17g", timeStep) + "\n";
}

}  // namespace

CaseResult verifyClosedColumn(const std::string& name, double pressureAtm, double viscosity, double timeStep,
                              double periods, bool lab, int cells) {
  auto c = makeCase(columnToml(pressureAtm * kAtm, viscosity, timeStep, cells) + frameToml(lab, "both"), kColumn,
                    kAmplitude, kFrequency, {0, 0, -9.81});
  CaseResult r;
  r.name = name;
  r.details.push_back(fmt("p = %g atm", pressureAtm) + fmt(", mu = %g Pa s", viscosity) + fmt(", DT = %g s", timeStep) +
                      fmt(", %g periods", periods) +
                      (lab ? fmt(", lab frame: rigid box through a fixed grid of %.4g mm cells", 1e3 * c->model.gas.cellSize[2]) : "") +
                      (cells == 25 ? "" : ", " + std::to_string(cells) + " x 1 x " + std::to_string(cells) + " cells"));
  return runVibratedColumn(r, *c, 0.0, periods);
}

CaseResult verifyFluidizedColumn(double periods, bool lab) {
  // lab frame: the inflow plate moves, the pressure cells at the top stay in place (§2.3.4)
  auto c = makeCase(columnToml(kAtm, 1.8e-5, 2.5e-5) + frameToml(lab, "bottom") +
                        "boundary.bottom = \"inflow\"\nboundary.bottom_velocity = 0.20\nboundary.top = \"pressure\"\n",
                    kColumn, kAmplitude, kFrequency, {0, 0, -9.81});
  if (!lab)
    for (double& u : c->state.gas.velocity[2]) u = 0.20;  // established inflow at t = 0 (lab: set by initGasState)
  CaseResult r;
  r.name = "G3";
  r.details.push_back(std::string("inflow 0.20 m/s at the bottom, prescribed pressure at the top") +
                      (lab ? " (lab frame: moving inflow plate, fixed top)" : ""));
  return runVibratedColumn(r, *c, 0.20, periods);
}

CaseResult verifyOpenColumn(double periods, bool lab) {
  // lab frame: the open ends are fixed at the grid edges (§2.3.4), so nothing cuts the grid
  auto c = makeCase(columnToml(kAtm, 1.8e-5, 2.5e-5) + frameToml(lab, "none") +
                        "boundary.bottom = \"pressure\"\nboundary.top = \"pressure\"\n",
                    kColumn, kAmplitude, kFrequency, {0, 0, 0});
  const GasGrid g(c->model.gas);
  // gas at rest in the lab: box-frame velocity -v_box(0)
  for (double& u : c->state.gas.velocity[2]) u = lab ? 0.0 : -boxMotionAt(c->model.vibration, 0).v;
  const long long steps = std::llround(periods / kFrequency / c->model.gas.timeStep);
  double maxU = 0, maxGrad = 0;
  for (long long s = 0; s < steps; ++s) {
    c->state.time += c->model.gas.timeStep;
    solveGas(c->model, c->state, c->work);
    for (int k = 0; k <= g.n[2]; ++k)
      for (int i = 0; i < g.n[0]; ++i) maxU = std::max(maxU, std::fabs(labFaceVelocityZ(c->model, c->state, i, 0, k)));
    for (double u : c->state.gas.velocity[0]) maxU = std::max(maxU, std::fabs(u));
    for (int k = 1; k < g.n[2]; ++k)
      for (int i = 0; i < g.n[0]; ++i)
        maxGrad = std::max(maxGrad, std::fabs(c->state.gas.pressure[g.cell(i, 0, k)] - c->state.gas.pressure[g.cell(i, 0, k - 1)]) / g.h[2]);
  }
  CaseResult r;
  r.name = "G2";
  r.pass = maxU < 1e-6 && maxGrad < 1e-3;
  r.measured = fmt("max|u|=%.2e m/s", maxU) + fmt(" max|dp/dz|=%.2e Pa/m", maxGrad);
  r.target = "<1e-6 m/s, <1e-3 Pa/m";
  r.details.push_back(fmt("pressure top and bottom, g = 0, lab-frame gas at rest at t = 0, %g periods", periods) +
                      (lab ? " (lab frame: the open ends stay at the grid edges)" : ""));
  r.csvHeader = "max_abs_u_m_s,max_abs_dpdz_Pa_m";
  r.csvRows.push_back(fmt("%.6e", maxU) + "," + fmt("%.6e", maxGrad));
  return r;
}

CaseResult verifyMassConservation(double seconds, bool lab) {
  auto c = makeCase(columnToml(kAtm, 1.8e-5, 2.5e-5) + frameToml(lab, "both"), kColumn, kAmplitude, kFrequency, {0, 0, -9.81});
  GasLayers layers = gasLayers(*c);
  long long layerChanges = 0;
  const double DT = c->model.gas.timeStep, m0 = gasMass(c->model, c->state);
  const long long steps = std::llround(seconds / DT), every = std::max(1LL, std::llround(0.01 / DT));
  CaseResult r;
  r.name = "G4";
  r.csvHeader = "time_s,relative_mass_change";
  double maxChange = 0;
  for (long long s = 1; s <= steps; ++s) {
    c->state.time += DT;
    solveGas(c->model, c->state, c->work);
    const GasLayers now = gasLayers(*c);
    layerChanges += std::abs(now.first - layers.first) + std::abs(now.last - layers.last);
    layers = now;
    const double change = std::fabs(gasMass(c->model, c->state) - m0) / m0;
    maxChange = std::max(maxChange, change);
    if (s % every == 0) r.csvRows.push_back(fmt("%.6f", c->state.time) + "," + fmt("%.6e", change));
  }
  // lab frame: the issue's bound (thesis: 1e-9 % over 7 s with cell changes)
  const double bound = lab ? 1e-11 : 1e-12;
  r.pass = maxChange < bound;
  r.measured = fmt("%.3e", maxChange);
  r.target = lab ? "<1e-11" : "<1e-12";
  r.details.push_back(fmt("closed vibrated column, %g s simulated", seconds) +
                      fmt(", gas cells/s %.3e", gasStats(c->model, c->state, c->work).cellsPerSecond));
  if (lab) r.details.push_back("lab frame: " + std::to_string(layerChanges) + " cell-layer changes (removed + added)");
  return r;
}

CaseResult verifyPiston(const std::string& name, double frequency, double amplitude, int cellsZ, double periods) {
  // only the bottom plate moves, under a fixed column open at the top (thesis §2.3.4): the gas
  // column follows the plate, u_z = v_plate and dp/dz = rho (g - a_plate) as in G3 without inflow
  std::string toml = columnToml(kAtm, 1.8e-5, 2.5e-5) + frameToml(true, "bottom") + "boundary.top = \"pressure\"\n";
  const std::string cells = "cells = [25, 1, 25]";
  toml.replace(toml.find(cells), cells.size(), "cells = [25, 1, " + std::to_string(cellsZ) + "]");
  auto c = makeCase(toml, kColumn, amplitude, frequency, {0, 0, -9.81});
  CaseResult r;
  r.name = name;
  const double h = c->model.gas.cellSize[2];
  r.details.push_back(fmt("lab-frame piston: f = %g Hz", frequency) + fmt(", A = %.3g mm", 1e3 * amplitude) +
                      fmt(" = %.2f cells", amplitude / h) + fmt(", Gamma = %.2f", c->model.vibration.gamma(9.81)) +
                      fmt(", %g periods, open top", periods));
  return runVibratedColumn(r, *c, 0.0, periods);
}

CaseResult verifyPlateNearCellTop(double periods) {
  // a rigid box whose bottom plate turns 1e-3 cell heights under a cell top, amplitude 10 cells:
  // DZ = 0.4 mm, A = 4 mm, gap 19.001 cells, grid bottom 0.999 cells under the lowest plate position;
  // 250 Hz with DT = 2.5e-5 s (the plate moves up to 0.39 cells per step; compileGas allows 0.5)
  const double h = 0.4e-3, A = 10 * h, delta = (1 - 1e-3) * h, L = 20 * h - delta;
  auto c = makeCase("pressure = 101325\nviscosity = 1.8e-5\ncells = [4, 1, 40]\ntime_step = 2.5e-5\n" + frameToml(true, "both") +
                        "grid_bottom = " + fmt("%.17g", -delta) + "\n",
                    {4 * 3.3e-4, 6.5e-4, L}, A, 250, {0, 0, -9.81});
  const GasModel& gas = c->model.gas;
  const double DT = gas.timeStep, m0 = gasMass(c->model, c->state);
  const long long steps = std::llround(periods / 250.0 / DT);
  GasLayers layers = gasLayers(*c);
  long long layerChanges = 0;
  double maxChange = 0, minOpen = 1;
  bool finite = true;
  for (long long n = 1; n <= steps; ++n) {
    c->state.time += DT;
    solveGas(c->model, c->state, c->work);
    const GasLayers now = gasLayers(*c);
    layerChanges += std::abs(now.first - layers.first) + std::abs(now.last - layers.last);
    layers = now;
    minOpen = std::min(minOpen, c->state.gas.wallFraction[now.first]);
    maxChange = std::max(maxChange, std::fabs(gasMass(c->model, c->state) - m0) / m0);
    for (double p : c->state.gas.pressure) finite = finite && std::isfinite(p);
  }
  CaseResult r;
  r.name = "G4-stress";
  r.pass = finite && maxChange < 1e-11;
  r.measured = fmt("mass change %.3e", maxChange) + (finite ? ", finite" : ", NaN");
  r.target = "<1e-11, no NaN";
  r.details.push_back(fmt("lab frame, A = %.0f cells", A / gas.cellSize[2]) + fmt(", plate to %.1e cells under a cell top", 1e-3) +
                      fmt(", %g periods at 250 Hz", periods) + ", " + std::to_string(layerChanges) + " cell-layer changes" +
                      fmt(", smallest eps_wall of the lowest gas layer %.2e", minOpen));
  r.csvHeader = "periods,relative_mass_change,layer_changes";
  r.csvRows.push_back(fmt("%g", periods) + "," + fmt("%.6e", maxChange) + "," + std::to_string(layerChanges));
  return r;
}

CaseResult verifyPackedBed(int columns, const std::vector<double>& shifts, int maxSteps, int guardCells, bool lab,
                           double timeStep, int cellsZ) {
  constexpr double d = 1e-3, width = 8e-3, U = 1.0, mu = 1.8e-5;
  const double h = 0.2 / cellsZ;  // DZ [m]
  const double epsBed = 1 - M_PI / 6;  // simple cubic lattice
  CaseResult r;
  r.name = "P1";
  r.target = "within 0.3% of Ergun at the local density";
  r.csvHeader = "shift_percent,face_k,fully_inside,dpdz_Pa_m,dpdz_ergun_plus_convection_Pa_m,relative_error";
  double worst = 0;
  int checked = 0;
  for (double shift : shifts) {
    // box frame: the lattice raised by shift x h above the distributor at the box bottom. Lab frame
    // (thesis §2.4.2, table 2.1): the inflow plate at shift x h inside the lowest cell (the grid
    // starts below it), the lattice resting on the plate
    const double z0 = shift * h;
    auto lattice = [&](State& s) {
      const double base = lab ? 0.0 : z0;
      for (int k = 0; k < 96; ++k)
        for (int b = 0; b < 4; ++b)
          for (int a = 0; a < 8 * columns; ++a) addParticle(s, {(a + 0.5) * d, (b + 0.5) * d, base + (k + 0.5) * d}, 0.5 * d, 0);
    };
    const std::string labKeys = lab ? frameToml(true, "none") + "grid_bottom = " + fmt("%.17g", -z0) + "\n" : "";
    auto c = makeCase("pressure = 101325\ntemperature = 300\nviscosity = 1.8e-5\ncells = [" + std::to_string(columns) +
                          ", 1, " + std::to_string(cellsZ) + "]\ntime_step = " + fmt("%.17g", timeStep) +
                          "\nboundary.bottom = \"inflow\"\nboundary.bottom_velocity = 1.0\n"
                          "boundary.top = \"pressure\"\nboundary.top_pressure = 101325\n" + labKeys,
                      {columns * width, 4e-3, lab ? 0.2 - z0 : 0.2}, 0, 0, {0, 0, 0}, lattice);
    const GasGrid g(c->model.gas);
    GasState& s = c->state.gas;
    // eps of the flux through z faces: eps_em in the lab frame (eq. 2.33)
    auto epsZ = [&](int cell) { return lab ? s.voidFraction[cell] / s.wallFraction[cell / g.n[0]] : s.voidFraction[cell]; };
    for (int k = lab ? 1 : 0; k <= g.n[2]; ++k)
      for (int i = 0; i < g.n[0]; ++i) {
        const int below = std::max(k - 1, 0), above = std::min(k, g.n[2] - 1);
        const double epsF = 0.5 * (epsZ(g.cell(i, 0, below)) + epsZ(g.cell(i, 0, above)));
        s.velocity[2][g.face(2, i, 0, k)] = U / epsF;
      }
    std::vector<double> previous = s.pressure;
    int steps = 0;
    for (; steps < maxSteps; ++steps) {
      computeVoidFraction(c->model, c->state, c->work);
      c->state.time += c->model.gas.timeStep;
      solveGas(c->model, c->state, c->work);
      double change = 0;
      for (int cc = 0; cc < g.nCells(); ++cc) change = std::max(change, std::fabs(s.pressure[cc] - previous[cc]));
      previous = s.pressure;
      if (steps > 20 && change < 1e-9) break;
    }
    double shiftWorst = 0;
    for (int k = 1; k < g.n[2]; ++k) {
      const int i = g.n[0] / 2;
      // lab frame: the lowest cell is cut by the plate and its gas region lies wholly in the bed
      const bool lower = lab ? k - 1 - guardCells >= 0 : (k - 1 - guardCells) * h >= z0 - 1e-12;
      const bool inside = lower && (k + 1 + guardCells) * h <= z0 + 96 * d + 1e-12;
      const double dp = (s.pressure[g.cell(i, 0, k)] - s.pressure[g.cell(i, 0, k - 1)]) / h;
      const double rho = 0.5 * (s.density[g.cell(i, 0, k)] + s.density[g.cell(i, 0, k - 1)]);
      const double epsF = 0.5 * (epsZ(g.cell(i, 0, k)) + epsZ(g.cell(i, 0, k - 1)));
      const double Us = epsF * s.velocity[2][g.face(2, i, 0, k)];  // local superficial velocity
      const double e3 = epsBed * epsBed * epsBed, phi = 1 - epsBed;
      // Ergun (eq. 2.12 lower branch integrated over the bed) plus the convective acceleration
      // rho u du/dz of step 1 in flow_solver.cpp, which is zero in the bed interior and carries the
      // acceleration of the gas entering the bed where the face below sees the gap under it
      const double uf = s.velocity[2][g.face(2, i, 0, k)], ub = s.velocity[2][g.face(2, i, 0, k - 1)];
      const double ergun = -(150 * mu * phi * phi * Us / (e3 * d * d) + 1.75 * rho * phi * Us * Us / (e3 * d)) -
                           rho * uf * (uf - ub) / h;
      const double err = inside ? std::fabs(dp - ergun) / std::fabs(ergun) : 0;
      if (inside) {
        shiftWorst = std::max(shiftWorst, err);
        ++checked;
      }
      if (k <= 14) {
        char row[160];
        std::snprintf(row, sizeof row, "%.1f,%d,%d,%.3f,%.3f,%.3e", 100 * shift, k, inside ? 1 : 0, dp, ergun,
                      inside ? std::fabs(dp - ergun) / std::fabs(ergun) : 0.0);
        r.csvRows.push_back(row);
      }
      if (inside && err > 3e-3)
        r.details.push_back(fmt("shift %5.1f%%", 100 * shift) + " face " + std::to_string(k) + fmt(": %.1f", dp) +
                            fmt(" Pa/m vs Ergun %.1f", ergun));
      if (inside && k <= 4)
        r.details.push_back(fmt("shift %5.1f%%", 100 * shift) + " face " + std::to_string(k) + fmt(": %.1f", dp) +
                            fmt(" Pa/m vs Ergun %.1f", ergun));
    }
    r.details.push_back(fmt("shift %5.1f%%", 100 * shift) + ": " + std::to_string(steps) +
                        fmt(" steps, worst rel error %.3e", shiftWorst));
    worst = std::max(worst, shiftWorst);
  }
  r.pass = checked > 0 && worst <= 3e-3;
  r.measured = fmt("%.3f%%", 100 * worst);
  r.figures["max_rel_error"] = worst;
  r.figures["faces_checked"] = checked;
  return r;
}

CaseResult verifyTerminalVelocity(const std::string& name, double density, double diameter, double seconds, bool lab) {
  const double R = 0.5 * diameter, mass = density * 4.0 / 3.0 * M_PI * R * R * R;
  auto c = makeCase("pressure = 101325\ntemperature = 293.15\nviscosity = 1.8e-5\ncells = [1, 1, 2]\ntime_step = 2.5e-5\n" +
                        frameToml(lab, "none"),
                    {2e-2, 2e-2, 4e-2}, 0, 0, {0, 0, -9.81},
                    [&](State& s) { addParticle(s, {1e-2, 1e-2, 1e-2}, R, 1 / mass); });
  const GasModel& gas = c->model.gas;
  const int sub = 10;
  const double dt = gas.timeStep / sub;
  const long long steps = std::llround(seconds / gas.timeStep);
  State& s = c->state;
  for (long long n = 0; n < steps; ++n) {
    for (int k = 0; k < sub; ++k) {
      s.force[0] = mass * c->model.gravity;
      addDragForces(c->model, s, c->work);
      s.velocity[0] += dt * s.invMass[0] * s.force[0];  // position held: the sphere stays in its cell
    }
    s.time += gas.timeStep;
    computeVoidFraction(c->model, s, c->work);
    solveGas(c->model, s, c->work);
  }
  // force balance at eps -> 1: m g (1 - rho_g / rho_s) = 6 pi mu R v F(Re(v), 1)
  const double rhoG = s.gas.density[0], mu = gas.viscosity, weight = mass * 9.81 * (1 - rhoG / density);
  double lo = 0, hi = 100;
  for (int it = 0; it < 200; ++it) {
    const double v = 0.5 * (lo + hi), Re = 2 * R * rhoG * v / mu;
    (6 * M_PI * mu * R * v * dragFactor(gas.closure, Re, 1.0) > weight ? hi : lo) = v;
  }
  const double root = 0.5 * (lo + hi), measured = -s.velocity[0].z;
  CaseResult r;
  r.name = name;
  const double err = std::fabs(measured - root) / root;
  r.pass = err <= 5e-3;
  r.measured = fmt("%.6f m/s", measured);
  r.target = fmt("%.6f m/s", root) + " +-0.5%";
  r.details.push_back(fmt("rho_s = %g kg/m^3", density) + fmt(", d = %g m", diameter) + fmt(", %g s simulated", seconds) +
                      fmt(", rel error %.3e", err));
  r.csvHeader = "density_kg_m3,diameter_m,measured_m_s,root_m_s,relative_error";
  r.csvRows.push_back(fmt("%g", density) + "," + fmt("%g", diameter) + "," + fmt("%.8e", measured) + "," +
                      fmt("%.8e", root) + "," + fmt("%.3e", err));
  return r;
}

CaseResult verifyHeldSuspension(const std::string& name, double diameter, double seconds, double bedBottomCells) {
  // 1 x 1 x 40 cells of 4 d; a simple cubic bed 24 cells high starting bedBottomCells above the
  // distributor, positions held, velocities free: at steady state every particle's drag + pressure
  // force carries its weight, so the pressure drop from the distributor (bottomPressure) to a layer
  // above the bed is the bed weight per area plus the gas column plus the net momentum flux
  // rho U^2 (1 - 1/eps_0) (gas enters the lowest cell at U / eps_0, leaves at U). The momentum
  // balance of P3 without contacts; with the bed on the distributor it checks the half cell
  // between the inflow face and the lowest cell centres (bottomPressure, the fixed-face gradient).
  const double d = diameter, h = 4 * d, R = 0.5 * d, rhoS = 2525;
  const double mass = rhoS * M_PI / 6 * d * d * d, U = 0.18 * std::pow(d / 0.25e-3, 2);
  auto lattice = [&](State& s) {
    for (int k = 0; k < 96; ++k)
      for (int b = 0; b < 4; ++b)
        for (int a = 0; a < 4; ++a)
          addParticle(s, {(a + 0.5) * d, (b + 0.5) * d, bedBottomCells * h + (k + 0.5) * d}, R, 1 / mass);
  };
  auto c = makeCase("pressure = 101325\ntemperature = 293.15\ncells = [1, 1, 40]\ntime_step = 2.5e-5\n"
                    "boundary.bottom = \"inflow\"\nboundary.bottom_velocity = " + fmt("%.17g", U) +
                        "\nboundary.top = \"pressure\"\n",
                    {h, h, 40 * h}, 0, 0, {0, 0, -9.81}, lattice);
  State& s = c->state;
  const GasModel& gas = c->model.gas;
  const int sub = 10;
  const long long steps = std::llround(seconds / gas.timeStep);
  for (long long n = 0; n < steps; ++n) {
    for (int k = 0; k < sub; ++k) {
      for (int p = 0; p < s.nParticles; ++p) s.force[p] = mass * c->model.gravity;
      addDragForces(c->model, s, c->work);
      for (int p = 0; p < s.nParticles; ++p) s.velocity[p] += gas.timeStep / sub * s.invMass[p] * s.force[p];
    }
    s.time += gas.timeStep;
    computeVoidFraction(c->model, s, c->work);
    solveGas(c->model, s, c->work);
  }
  // from the distributor to the centre of cell 38 (above the bed)
  const int ka = 38;
  const double rhoG = s.gas.density[ka], A = h * h, zA = (ka + 0.5) * h, eps0 = s.gas.voidFraction[0];
  const double dp = bottomPressure(c->model, s) - s.gas.pressure[ka];
  const double solidVolume = s.nParticles * M_PI / 6 * d * d * d;
  const double target = (s.nParticles * mass * 9.81 + rhoG * 9.81 * (A * zA - solidVolume)) / A +
                        rhoG * U * U * (1 - 1 / eps0);
  double vMean = 0;
  for (const Vec3& v : s.velocity) vMean += v.z / s.nParticles;
  CaseResult r;
  r.name = name;
  const double err = std::fabs(dp - target) / target;
  // the balance is exact at steady state (1.5e-6 after 1 s); 1e-3 leaves room for a short run's
  // transient and is 4-7 times below the error a wrong half-cell balance at the distributor gives
  r.pass = err <= 1e-3;
  r.measured = fmt("%.3f Pa", dp);
  r.target = fmt("%.3f Pa", target) + " +-0.1% (bed weight per area + gas column + momentum flux)";
  r.details.push_back(fmt("d = %g m", d) + fmt(", inflow %.3f m/s", U) + fmt(", bed from %g cells", bedBottomCells) +
                      fmt(" (eps_0 = %.3f)", eps0) + fmt(", %g s, ", seconds) + fmt("rel error %.3e, ", err) +
                      fmt("mean particle v_z %.4f m/s (positions held)", vMean));
  r.details.push_back("not the fluidized-bed P3: that needs contacts (step()); this checks the coupled momentum balance");
  r.csvHeader = "dp_Pa,target_Pa,relative_error";
  r.csvRows.push_back(fmt("%.6f", dp) + "," + fmt("%.6f", target) + "," + fmt("%.3e", err));
  return r;
}

// P3 set-up. The bed must be deep compared with the lowest gas cells: the distributor takes a
// load of about 1.8 Pa per mm of cell height from the particles landing on it (measured: 6.2,
// 4.5, 2.6 Pa for 3, 2, 1 mm cells with 1,000 particles, the same at twice the width), which is
// 2.6 % of a 12-layer bed on 2 mm cells but under 1 % of a 24-layer bed on 1.5 mm cells; and
// the slugging of this narrow bed (pressure drop swinging by +-20 % over ~0.3 s) needs seconds
// of averaging after a start-up of 0.5 s (docs/verification.md).
const FluidizedBedCase kFluidizedBed{"P3", 2000, 0.98, 3.0, 2.5, 0.1, 75e-3, 50, 1};
const FluidizedBedCase kFluidizedBedLong{"P3-long", 2000, 0.98, 8.5, 8.0, 0.1, 75e-3, 75, 1};

CaseResult verifyFluidizedBed(const FluidizedBedCase& bed) {
  // glass d = 1 mm (thesis ch. 5 parameters), pseudo-2D box, gas distributor at the bottom
  char scene[1024];
  std::snprintf(scene, sizeof scene, R"([scene]
seed = %d
[box]
size = [15e-3, 5e-3, %.17g]
[[species]]
name = "glass"
density = 2525
radius = 0.5e-3
count = %d
[contact]
normal_stiffness = 2500
restitution_normal = 0.97
restitution_tangential = 0.33
friction = %.17g
wall_friction = %.17g
[packing]
settle_time = 0.05
[gas]
cells = [5, 1, %d]
time_step = 2.5e-5
boundary.bottom = "inflow"
boundary.bottom_velocity = %.17g
boundary.top = "pressure"
)", bed.seed, bed.boxHeight, bed.count, bed.friction, bed.friction, bed.cellsZ, bed.inflow);
  Compiled c = compileScene(parseScene(scene, "P3.toml"));
  Workspace work;
  prepareWorkspace(c.model, c.state, work, 1);
  const GasGrid g(c.model.gas);
  State& s = c.state;
  const double A = c.model.box.size.x * c.model.box.size.y;
  double weight = 0, solidVolume = 0;
  for (int p = 0; p < s.nParticles; ++p) {
    weight += 9.81 / s.invMass[p];
    solidVolume += 4.0 / 3.0 * M_PI * std::pow(s.radius[p], 3);
  }
  auto momentumZ = [&] {
    double m = 0;
    for (int p = 0; p < s.nParticles; ++p)
      if (s.invMass[p] > 0) m += s.velocity[p].z / s.invMass[p];
    return m;
  };
  const int ka = g.n[2] - 2;  // a layer well above the bed
  double sumDp = 0, sumTarget = 0, bedTop = 0, sumFloor = 0, sumWalls = 0, sumEps0 = 0, momentum0 = 0;
  long long samples = 0;
  CaseResult r;
  r.name = bed.name;
  r.csvHeader = "time_s,bed_pressure_drop_Pa,target_Pa";
  const double start = bed.seconds - bed.average;
  while (s.time < bed.seconds) {
    step(c.model, s, work);
    if (s.time < start) continue;  // the start-up (bed lifting off, first slugs) is not averaged
    if (samples == 0) momentum0 = momentumZ();
    // p at the distributor (bottomPressure) minus p at layer ka (row means); the momentum
    // balance of gas + particles between them: weights per area and the gas momentum flux
    // rho U^2 (1 - 1/eps_0) (the gas enters the lowest cells at U / eps_0 and leaves at U)
    double pa = 0, eps0 = 0;
    for (int i = 0; i < g.n[0]; ++i) {
      pa += s.gas.pressure[g.cell(i, 0, ka)] / g.n[0];
      eps0 += s.gas.voidFraction[g.cell(i, 0, 0)] / g.n[0];
    }
    const double zA = (ka + 0.5) * g.h[2], rhoG = s.gas.density[g.cell(0, 0, ka)];
    const double dp = bottomPressure(c.model, s) - pa;
    const double target =
        (weight + rhoG * 9.81 * (A * zA - solidVolume)) / A + rhoG * bed.inflow * bed.inflow * (1 - 1 / eps0);
    sumDp += dp;
    sumTarget += target;
    sumEps0 += eps0;
    for (size_t q = 0; q < c.model.planes.size() && q < work.planeForce.size(); ++q)
      (c.model.planes[q].name == "z-" ? sumFloor : sumWalls) += -work.planeForce[q].z / A;
    ++samples;
    if (samples % 40 == 0) r.csvRows.push_back(fmt("%.5f", s.time) + "," + fmt("%.4f", dp) + "," + fmt("%.4f", target));
    double top = 0;
    for (const Vec3& x : s.position) top = std::max(top, x.z);
    bedTop = std::max(bedTop, top);
  }
  const double n = double(samples), dp = sumDp / n, target = sumTarget / n, err = std::fabs(dp - target) / target;
  const double floor = sumFloor / n, walls = sumWalls / n, inertia = (momentumZ() - momentum0) / (bed.average * A);
  r.pass = err <= 0.01 && bedTop < (ka - 1) * g.h[2];
  r.measured = fmt("%.2f Pa", dp);
  r.target = fmt("%.2f Pa", target) + " +-1% (bed weight per area minus buoyancy, plus the gas column and momentum flux)";
  r.details.push_back(std::to_string(s.nParticles) + fmt(" glass d = 1 mm, inflow %.3f m/s", bed.inflow) +
                      fmt(", 5 x 1 x %g cells", bed.cellsZ) + fmt(" (%.1f mm high)", 1e3 * g.h[2]) +
                      fmt(", averaged over the last %g s", bed.average) + fmt(" of %g s", bed.seconds) +
                      " (" + std::to_string(samples) + " samples)" + fmt(", rel error %.3e", err));
  // u_mf of eq. 2.12 at the settled bed's void fraction (0.43 in this box, from a run without inflow)
  auto umf = [&](double eps) {
    const double R = 0.5e-3, mu = c.model.gas.viscosity, rho = s.gas.density[g.cell(0, 0, ka)];
    const double need = eps * (2525 - rho) * 4.0 / 3.0 * M_PI * R * R * R * 9.81;  // drag share of the weight
    double lo = 0, hi = 10;
    for (int it = 0; it < 100; ++it) {
      const double u = 0.5 * (lo + hi), Re = 2 * R * rho * u / mu;
      (6 * M_PI * mu * R * dragFactor(c.model.gas.closure, Re, eps) * u / eps > need ? hi : lo) = u;
    }
    return 0.5 * (lo + hi);
  };
  r.details.push_back(fmt("u_mf (eq. 2.12) %.3f m/s at eps = 0.43", umf(0.43)) + fmt(", %.3f at 0.45", umf(0.45)) +
                      fmt("; mean eps of the lowest cells %.3f", sumEps0 / n));
  r.details.push_back(fmt("support of the bed [Pa]: gas %.2f", dp) + fmt(" + distributor contacts %.2f", floor) +
                      fmt(" + side walls %.2f", walls) + fmt(" - particle momentum gain rate %.2f", inertia) +
                      fmt(" = %.2f", dp + floor + walls - inertia) + fmt(" (target %.2f)", target));
  r.details.push_back(fmt("highest particle %.2f mm", 1e3 * bedTop) + fmt(" (pressure layer at %.1f mm)", 1e3 * (ka + 0.5) * g.h[2]));
  const GasStats st = gasStats(c.model, s, work);
  r.details.push_back(fmt("gas mass change %.2e", st.relativeMassChange) + " (inflow/outflow: not conserved)" +
                      fmt(", gas %.2f s", work.profile.gas) + fmt(" + void fraction %.2f s", work.profile.voidFraction) +
                      fmt(" + drag %.2f s", work.profile.drag) + fmt(" of %.2f s total", work.profile.total));
  return r;
}

CaseResult verifyClosures() {
  // (eps, Re, eq. 2.12, eq. 2.13) evaluated in 30-digit arithmetic (mpmath) from the same doubles
  static const double table[10][4] = {
      {0.4, 0.1, 12.524305555555554399, 15.13839082585570247},
      {0.45, 1.0, 10.401234567901234106, 12.424233720093433422},
      {0.476, 65.0, 22.449813258636789427, 22.01508098083577686},
      {0.6, 10.0, 7.1759259259259264999, 8.0785549452547636537},
      {0.7, 250.0, 38.293650793650796609, 24.964352834046128063},
      {0.79, 0.01, 2.2164205344585086676, 3.4902064122940968977},
      {0.81, 0.5, 1.9107463946753947438, 3.2413337453542246226},
      {0.9, 5.0, 1.9212363294692069988, 2.5468746918987763413},
      {0.95, 100.0, 5.2111897008473558664, 6.5378084283719708561},
      {0.999, 1000.0, 18.310488606341841532, 30.944840679991951126},
  };
  CaseResult r;
  r.name = "P4";
  r.csvHeader = "eps,Re,ergun_wen_yu,reference,beetstra,reference";
  double worst = 0;
  for (const auto& row : table) {
    const double e = ergunWenYu(row[1], row[0]), b = beetstra(row[1], row[0]);
    worst = std::max({worst, std::fabs(e - row[2]) / row[2], std::fabs(b - row[3]) / row[3]});
    char line[200];
    std::snprintf(line, sizeof line, "%.4g,%.4g,%.17g,%.17g,%.17g,%.17g", row[0], row[1], e, row[2], b, row[3]);
    r.csvRows.push_back(line);
  }
  r.pass = worst <= 1e-12;
  r.measured = fmt("max rel error %.2e", worst);
  r.target = "<=1e-12";
  r.details.push_back("10 (eps, Re) points for eq. 2.12 and eq. 2.13");
  return r;
}

std::vector<std::string> verifyCaseNames(bool lab) {
  if (lab) return {"G1", "G2", "G3", "G4", "P1", "P2", "P4"};  // P3: a fixed bed, no lab-frame version
  return {"G1", "G2", "G3", "G4", "P1", "P2", "P3", "P4"};
}

std::vector<CaseResult> runVerifyCase(const std::string& name, bool lab) {
  std::vector<CaseResult> out;
  const std::vector<double> shifts = {0, 0.125, 0.25, 0.375, 0.5, 0.625, 0.75, 0.875};
  if (name == "G1") {
    out.push_back(verifyClosedColumn("G1", 1.0, 1.8e-5, 2.5e-5, 2, lab));
    out.push_back(verifyClosedColumn("G1-0.01atm", 0.01, 1.8e-5, 5e-6, 2, lab));
    out.push_back(verifyClosedColumn("G1-100atm", 100, 1.8e-5, 2.5e-5, 2, lab));
    out.push_back(verifyClosedColumn("G1-mu100", 1.0, 1.8e-3, 5e-6, 2, lab));
  } else if (name == "G2") {
    out.push_back(verifyOpenColumn(2, lab));
  } else if (name == "G3") {
    out.push_back(verifyFluidizedColumn(2, lab));
  } else if (name == "G4") {
    out.push_back(verifyMassConservation(7.0, lab));
  } else if (name == "P1") {
    out.push_back(verifyPackedBed(8, shifts, 4000, 0, lab));
  } else if (name == "P2") {
    out.push_back(verifyTerminalVelocity("P2-glass-110um", 2525, 110e-6, 1.0, lab));
    out.push_back(verifyTerminalVelocity("P2-bronze-110um", 8900, 110e-6, 3.0, lab));
    out.push_back(verifyTerminalVelocity("P2-glass-1mm", 2525, 1e-3, 6.0, lab));
  } else if (name == "P3" && !lab) {
    out.push_back(verifyFluidizedBed(kFluidizedBed));
    out.push_back(verifyFluidizedBed(kFluidizedBedLong));
    out.push_back(verifyHeldSuspension("P3-held", 0.5e-3, 1.0, 8));
    out.push_back(verifyHeldSuspension("P3-held-on-floor", 0.5e-3, 1.0, 0));
    out.push_back(verifyHeldSuspension("P3-held-half-cell", 0.5e-3, 1.0, 0.5));
  } else if (name == "P4") {
    out.push_back(verifyClosures());
  }
  return out;
}

}  // namespace vibrobed::sim
