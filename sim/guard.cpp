// The stability guard (issue 7): Delta t against the shortest contact (eq. 2.20), DT against the
// explicit terms of the gas step (flow_solver.cpp), the overlap a landing bed produces (thesis
// §2.2.4: below ~1 % of d) and the plate stroke under the lid. docs/scenes.md#stability-guard.
#include "sim/guard.h"

#include <algorithm>
#include <cmath>

#include "sim/coupling/drag_closures.h"
#include "sim/errors.h"
#include "sim/particle_frame.h"
#include "sim/scene/compile_scene.h"
#include "sim/scene/scene.h"

namespace vibrobed::sim {

namespace {

constexpr double kPackedVoidFraction = 0.4;  // a settled bed (drag relaxation estimate)
constexpr double kDenseVoidFraction = 0.35;  // interstitial speed U / eps of an inflow in a dense bed
constexpr double kColumnImpactFactor = 2.0;  // landing column vs one bead, see the overlap estimate

double sphereMass(double density, double radius) { return density * 4.0 / 3.0 * M_PI * radius * radius * radius; }

double gravityOf(const Model& m) { return norm(m.gravity); }

// sum over the solved directions of 1/h^n (y is not solved in a 2-D gas)
double inverseSpacingSum(const GasModel& gas, int power) {
  double s = 0;
  for (int d = 0; d < 3; ++d)
    if (!(d == 1 && gas.twoDimensional())) s += 1.0 / std::pow(gas.cellSize[d], power);
  return s;
}

double lowestGasPressure(const GasModel& gas) {
  double p = gas.initialPressure;
  for (const GasFaceCondition& c : gas.boundary)
    if (c.type == GasBoundary::Pressure && c.pressure > 0) p = std::min(p, c.pressure);
  return p;
}

double largestInflow(const GasModel& gas) {
  double u = 0;
  for (const GasFaceCondition& c : gas.boundary)
    if (c.type == GasBoundary::Inflow) u = std::max(u, c.inflowVelocity);
  return u;
}

bool hasLid(const Model& m) {
  for (const Plane& p : m.planes)
    if (p.name == "z+") return true;
  return false;
}

// the lid's lowest height over the stroke in the particle frame: L_z, or L_z - A for a lid that
// moves relative to the bottom plate (lab-frame walls, sim/particle_frame.h) [m]
double lowestLid(const Model& m) {
  for (const Plane& p : m.planes)
    if (p.name == "z+") return -p.offset - planeReach(m, p);
  return m.box.size.z;
}

SceneError refuse(const std::string& key, const std::string& allowed, const std::string& reason) {
  return SceneError("", key, 0, allowed, reason);
}

}  // namespace

StabilityLimits stabilityLimits(const Model& m) {
  StabilityLimits L;
  L.particleStep = shortestContactTime(m, true) / kMinStepsPerContact;  // eq. 2.20
  const double g = gravityOf(m);
  const double w = m.vibration.omega(), A = m.vibration.amplitude;
  const double gamma = g > 0 ? A * w * w / g : 0;

  // gas: the momentum step is explicit in advection and viscous stress (flow_solver.cpp step 1).
  // FTCS: the shear mode is stable for nu DT sum_d 4/h_d^2 <= 2; the checkerboard mode of both
  // components also carries the 1/3 grad div term, 4/3 nu, and is damped by the implicit pressure
  // only when c DT / h >> 1, so the bound is 3/4 of the shear one (measured: nu = 1.5 m^2/s blows
  // up at 0.97 x the shear bound x 0.835, runs at 0.95 x that). Upwind advection: DT sum_d
  // |u|/h_d <= 1. Pressure and drag are implicit: no acoustic or drag-relaxation limit.
  const GasModel& gas = m.gas;
  if (gas.enabled) {
    const double rho = gas.densityPerPressure() * lowestGasPressure(gas);
    L.gasShearModeStep = rho / (2 * gas.viscosity * inverseSpacingSum(gas, 2));
    L.gasViscousStep = 0.75 * L.gasShearModeStep;
    L.gasSpeedEstimate = 2 * A * w + largestInflow(gas) / kDenseVoidFraction;
    L.gasStep = 1.0 / (1.0 / L.gasViscousStep + L.gasSpeedEstimate * inverseSpacingSum(gas, 1));
    double hMin = 1e300;
    for (int d = 0; d < 3; ++d)
      if (!(d == 1 && gas.twoDimensional())) hMin = std::min(hMin, gas.cellSize[d]);
    const double soundSpeed = std::sqrt(kGasConstant * gas.temperature / gas.molarMass);  // isothermal
    L.acousticCourant = soundSpeed * gas.timeStep / hMin;
    L.dragRelaxationTime = 1e300;
    const double F = dragFactor(gas.closure, 0, kPackedVoidFraction);  // eq. 2.11 at Re -> 0
    for (const Species& s : m.species) {
      if (s.count == 0) continue;
      const double r = s.radiusMin;
      L.dragRelaxationTime = std::min(L.dragRelaxationTime, sphereMass(s.density, r) / (6 * M_PI * gas.viscosity * r * F));
    }
  }

  // overlap: above Gamma = 1 the bed leaves the plate at up to A w and meets it coming back at up
  // to A w, v = 2 A w. One bead landing at v compresses its contact by v sqrt(m / k_n); the beads
  // of a landing column push on it, up to twice that (measured 1.8x on a 150-bead bed at Gamma =
  // 11, tests/sim/guard_test.cpp). Plus the column's weight pressed with up to (1 + Gamma) g:
  // m g (1 + Gamma) N_layers / k_n. Mean-size bead of each species.
  L.impactSpeed = gamma > 1 ? 2 * A * w : 0;
  for (int s = 0; s < m.nSpecies; ++s) {
    const Species& sp = m.species[s];
    if (sp.count == 0) continue;
    const double r = sp.radius, d = 2 * r, mass = sphereMass(sp.density, r);
    double k = m.wallPairs[s].normalStiffness;
    for (int b = 0; b < m.nSpecies; ++b) k = std::min(k, m.pair(s, b).normalStiffness);
    const double layers = std::max(1.0, m.bedHeight / (2 * sp.radius));
    const double weight = mass * g * (1 + gamma) * layers;
    const double overlap = (kColumnImpactFactor * L.impactSpeed * std::sqrt(mass / k) + weight / k) / d;
    L.expectedOverlap = std::max(L.expectedOverlap, overlap);
    // W s^2 + 2 v sqrt(m) s = 1 % d with s = 1/sqrt(k)
    const double b = kColumnImpactFactor * L.impactSpeed * std::sqrt(mass), c = kOverlapTarget * d;
    const double root = weight > 0 ? (-b + std::sqrt(b * b + 4 * weight * c)) / (2 * weight) : (b > 0 ? c / b : 1e300);
    L.overlapSafeStiffness = std::max(L.overlapSafeStiffness, 1.0 / (root * root));
  }
  L.headroom = hasLid(m) ? lowestLid(m) - m.bedHeight : 1e300;
  return L;
}

std::vector<std::string> guardModel(Model& m, GuardSource source) {
  std::vector<std::string> notices;
  const bool controls = source == GuardSource::Controls;
  const StabilityLimits L = stabilityLimits(m);

  // 1. gas DT against the explicit viscous and advection terms
  GasModel& gas = m.gas;
  if (gas.enabled) {
    const double DT = gas.requestedTimeStep;
    const std::string why = "the gas step DT = " + formatNumber(DT) + " s exceeds the stability limit " +
                            formatNumber(L.gasStep) + " s of the explicit viscous term (nu = " +
                            formatNumber(gas.viscosity / (gas.densityPerPressure() * lowestGasPressure(gas))) +
                            " m^2/s) and advection (u ~ " + formatNumber(L.gasSpeedEstimate) + " m/s)";
    if (gas.timeStepGiven && DT > L.gasStep * (1 + 1e-5)) {  // the printed (6-digit) limit is accepted
      if (!controls) throw refuse("gas.time_step", "<= " + formatNumber(L.gasStep) + " s", why);
      // which control can restore it: nu ~ 1/p (the viscous part), else the plate speed
      const double advection = L.gasSpeedEstimate * inverseSpacingSum(gas, 1);
      if (1.0 / DT > advection) {
        const double neededViscous = 1.0 / (1.0 / DT - advection);
        const double pSafe = gas.initialPressure * neededViscous / L.gasViscousStep;
        throw refuse("gas.pressure", ">= " + formatNumber(pSafe) + " Pa (or a smaller gas.time_step in the scene)", why);
      }
      const double uSafe = std::max(0.0, (1.0 / DT - 1.0 / L.gasViscousStep) / inverseSpacingSum(gas, 1) -
                                             largestInflow(gas) / kDenseVoidFraction);
      throw refuse("vibration.amplitude", "<= " + formatNumber(uSafe / (2 * m.vibration.omega())) + " m", why);
    }
    gas.timeStep = gas.timeStepGiven ? DT : std::min(DT, kAutomaticGasStepShare * L.gasStep);
    if (gas.timeStep < DT)
      notices.push_back("gas.time_step: automatic DT shortened from " + formatNumber(DT) + " s to " +
                        formatNumber(gas.timeStep) + " s (" + formatNumber(kAutomaticGasStepShare) + " x the limit " +
                        formatNumber(L.gasStep) + " s of the explicit viscous and advection terms)");
    m.gasTimeStep = gas.timeStep;
    if (gas.timeStep > 0.1 * L.dragRelaxationTime)
      notices.push_back("gas.time_step: DT = " + formatNumber(gas.timeStep) + " s is " +
                        formatNumber(gas.timeStep / L.dragRelaxationTime) +
                        " x the drag relaxation time of the lightest particle in a packed bed (" +
                        formatNumber(L.dragRelaxationTime) + " s): stable (implicit drag), but the held drag is " +
                        "reduced by 1/(1 + DT/tau_p) = " + formatNumber(1 / (1 + gas.timeStep / L.dragRelaxationTime)));
  } else {
    m.gasTimeStep = 0;
  }

  // 2. Delta t against the shortest contact (eq. 2.20); a given step is kept or refused
  if (controls && m.requestedParticleStep > L.particleStep) {
    const double k = m.pairs.empty() ? 0 : m.pairs[0].normalStiffness;
    const double kMax = k * std::pow(L.particleStep / m.requestedParticleStep, 2);
    throw refuse("contact.normal_stiffness", "<= " + formatNumber(kMax) + " N/m with time.particle_step = " +
                 formatNumber(m.requestedParticleStep) + " s",
                 "the contacts become shorter than 5 steps of the given particle step (eq. 2.20)");
  }
  finalizeTimeStep(m, m.requestedParticleStep, "time.particle_step", &notices);

  // 3. the plate stroke under the lid: bed height + 2 A <= L_z
  const double A = m.vibration.amplitude;
  if (A > 0 && 2 * A > L.headroom) {
    // a lid moving relative to the bottom plate comes down by A itself: 2 A <= L_z - A - bed
    const double lidDrop = hasLid(m) ? m.box.size.z - lowestLid(m) : 0.0;
    const double fit = L.headroom + lidDrop;  // L_z - bed
    const double limit = lidDrop > 0 ? fit / 3 : fit / 2;
    const std::string allowed = limit > 0 ? "<= " + formatNumber(limit) + " m" : "0 (the bed fills the box)";
    throw refuse("vibration.amplitude", allowed,
                 "the plate stroke 2A = " + formatNumber(2 * A) + " m does not fit between the bed (" +
                     formatNumber(m.bedHeight) + " m high) and the lid at " + formatNumber(lowestLid(m)) + " m" +
                     (lowestLid(m) < m.box.size.z ? " (its lowest position: the lid moves relative to the bottom plate)" : ""));
  }

  // 4. the overlap a landing bed produces, against 1 % of d
  if (L.expectedOverlap > kOverlapTarget) {
    const std::string what = "expected overlap " + formatNumber(L.expectedOverlap) + " d (bed landing at " +
                             formatNumber(L.impactSpeed) + " m/s plus the column's weight) exceeds " +
                             formatNumber(kOverlapTarget) + " d";
    if (m.strictOverlap)
      throw refuse("contact.normal_stiffness", ">= " + formatNumber(L.overlapSafeStiffness) + " N/m", what);
    std::string n = "contact.normal_stiffness: " + what + "; k_n >= " + formatNumber(L.overlapSafeStiffness) +
                    " N/m keeps it below";
    if (L.expectedOverlap > m.maxOverlapLimit)
      n += "; above check.max_overlap = " + formatNumber(m.maxOverlapLimit) + ", the run may stop with an overlap instability";
    notices.push_back(n);
  }
  return notices;
}

}  // namespace vibrobed::sim
