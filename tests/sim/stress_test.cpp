// Stress tests (issue 7): sweeps of Gamma, A, gas pressure and viscosity, k_n, DT at and past its
// limit, beds packed to the lid, overlapping starts, nearly empty cells. Every case either keeps
// every check (finite, energy bounded, closed-box gas mass, overlap < 5 % of d) or stops with a
// diagnosis: an Instability naming check, place and time, or a SceneError before stepping.
// StabilitySweep is the fast default subset; StabilitySweepStress (ctest label stress) the sweeps.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <string>

#include "sim/check.h"
#include "sim/coupling/drag.h"
#include "sim/errors.h"
#include "sim/gas/flow_solver.h"
#include "sim/guard.h"
#include "sim/scene/compile_scene.h"
#include "sim/step.h"
#include "support/fixture.h"

namespace vibrobed::sim {
namespace {

// one stress case: a small glass bed in a closed box, vacuum unless pressure > 0
struct Case {
  std::string name;
  double frequency = 55, gamma = 11, amplitude = -1;  // amplitude >= 0 replaces gamma
  double pressure = 0, viscosity = 1.8e-5, gasStep = 0;  // gasStep 0 = automatic DT
  double stiffness = 20;
  int count = 100;
  double radius = 100e-6;
  std::string box = "[2e-3, 0.6e-3, 6e-3]";
  std::string cells = "[6, 1, 15]";
  double seconds = 0.03;
  double storedSpeed = 0;  // speed the stored elastic energy of an overlapping start can give [m/s]
  std::function<void(Compiled&)> tweak;  // after compiling: bypass the guard, place particles
  std::string expect;  // "" = any diagnosed outcome; else "completed", "refused:<key>", "unstable:<check>"
};

std::string toml(const Case& c) {
  std::string s = "[box]\nsize = " + c.box + "\n[[species]]\nname = \"glass\"\nradius = " + formatNumber(c.radius) +
                  "\ncount = " + std::to_string(c.count) + "\n[contact]\nnormal_stiffness = " + formatNumber(c.stiffness) +
                  "\n[vibration]\nfrequency = " + formatNumber(c.frequency) + "\n";
  s += c.amplitude >= 0 ? "amplitude = " + formatNumber(c.amplitude) + "\n" : "gamma = " + formatNumber(c.gamma) + "\n";
  if (c.pressure > 0) {
    s += "[gas]\npressure = " + formatNumber(c.pressure) + "\nviscosity = " + formatNumber(c.viscosity) +
         "\ncells = " + c.cells + "\n";
    if (c.gasStep > 0) s += "time_step = " + formatNumber(c.gasStep) + "\n";
  }
  return s;
}

struct Outcome {
  std::string kind;  // completed | refused:<key> | unstable:<check>
  std::string detail;
  double maxOverlap = 0, maxSpeed = 0, massChange = 0, simulated = 0, wall = 0;
};

// runs a case and asserts its outcome is healthy or diagnosed
Outcome runCase(const Case& c) {
  Outcome o;
  const auto start = std::chrono::steady_clock::now();
  try {
    Compiled comp = compileScene(parseScene(toml(c), c.name + ".toml"));
    if (c.tweak) c.tweak(comp);
    Model& m = comp.model;
    State& s = comp.state;
    Workspace w;
    prepareWorkspace(m, s, w, 1);
    // no run gets faster than the plate plus the fall over the box and what it started with
    const double vBound = 3 * (2 * m.vibration.amplitude * m.vibration.omega() +
                               std::sqrt(2 * norm(m.gravity) * m.box.size.z)) + 0.1 + 2 * c.storedSpeed;
    s.time = 0;
    while (s.time < c.seconds) {
      step(m, s, w);
      o.maxOverlap = std::max(o.maxOverlap, w.maxOverlapRatio);
      for (int i = 0; i < s.nParticles; ++i) o.maxSpeed = std::max(o.maxSpeed, norm(s.velocity[i]));
      if (o.maxSpeed > vBound) throw Instability("energy", "stress test bound", s.time, "speed above " + formatNumber(vBound));
    }
    checkState(m, s, w);
    o.kind = "completed";
    o.simulated = s.time;
    if (m.gas.enabled) o.massChange = gasMass(m, s) / s.gas.initialMass - 1;
    EXPECT_LE(o.maxOverlap, 0.05) << c.name;
    EXPECT_LE(std::fabs(o.massChange), 1e-9) << c.name;
    EXPECT_LE(o.maxSpeed, vBound) << c.name;
    for (int i = 0; i < s.nParticles; ++i) EXPECT_TRUE(std::isfinite(norm(s.position[i]))) << c.name;
  } catch (const SceneError& e) {
    o.kind = "refused:" + e.key;
    o.detail = e.what();
    EXPECT_FALSE(e.key.empty()) << c.name;
    EXPECT_FALSE(e.allowed.empty()) << c.name << ": " << e.what();
  } catch (const Instability& e) {
    o.kind = "unstable:" + e.check;
    o.detail = e.what();
    o.simulated = e.time;
    EXPECT_FALSE(e.where.empty()) << c.name;
    EXPECT_TRUE(std::isfinite(e.time)) << c.name;
  }
  o.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("%-34s %-34s overlap %.4f d  v_max %.3g m/s  gas mass %+.1e  t %.4f s  wall %.2f s%s%s\n", c.name.c_str(),
              o.kind.c_str(), o.maxOverlap, o.maxSpeed, o.massChange, o.simulated, o.wall, o.detail.empty() ? "" : "\n    ",
              o.detail.c_str());
  if (!c.expect.empty()) {
    EXPECT_EQ(o.kind, c.expect) << c.name << ": " << o.detail;
  }
  return o;
}

// the guard bypassed: DT set to `share` x the shear-mode bound after compiling (Delta t refitted)
std::function<void(Compiled&)> gasStepShare(double share) {
  return [share](Compiled& c) {
    c.model.gas.timeStep = share * stabilityLimits(c.model).gasShearModeStep;
    c.model.gasTimeStep = c.model.gas.timeStep;
    finalizeTimeStep(c.model, 0, "time.particle_step");
    initGasState(c.model, c.state);
  };
}

// a mobile particle placed onto particle 0 with the given overlap / d; the pair's stored energy
// 1/2 k delta^2 gives each bead up to delta sqrt(k / (2 m))
void overlapping(Case& c, double fraction) {
  const double m = 2525 * 4.0 / 3 * M_PI * std::pow(c.radius, 3);
  c.storedSpeed = fraction * 2 * c.radius * std::sqrt(c.stiffness / (2 * m));
  c.tweak = [fraction](Compiled& comp) {
    const State& s = comp.state;
    const Vec3 x = s.position[0] + Vec3{0, 0, 2 * s.radius[0] * (1 - fraction)};
    test::addParticle(comp, x, {0, 0, 0}, s.radius[0]);
    if (comp.model.gas.enabled) initGasState(comp.model, comp.state);
  };
}

Case lowPressureColumn(double gasStep) {
  Case c;
  c.name = "0.01 atm, DT " + (gasStep > 0 ? formatNumber(gasStep) : std::string("auto"));
  c.pressure = 1013.25, c.gasStep = gasStep;
  c.box = "[2.64e-3, 0.65e-3, 10e-3]", c.cells = "[8, 1, 25]", c.radius = 55e-6, c.count = 100;
  c.amplitude = 0.9e-3, c.stiffness = 20;
  return c;
}

TEST(StabilitySweep, FastSubset) {
  std::vector<Case> cases;
  Case c;
  c.name = "Gamma 25, k_n 20, vacuum", c.gamma = 25, c.seconds = 0.06, c.expect = "unstable:overlap";
  cases.push_back(c);
  c = Case{};
  c.name = "Gamma 25, k_n 1e4, air", c.gamma = 25, c.stiffness = 1e4, c.pressure = 101325, c.seconds = 0.02,
  c.expect = "completed";
  cases.push_back(c);
  c = Case{};
  c.name = "A 10 mm in a 6 mm box", c.amplitude = 10e-3, c.expect = "refused:vibration.amplitude";
  cases.push_back(c);
  c = Case{};
  c.name = "A 10 mm, 5 Hz, 30 mm box, k_n 1e4", c.amplitude = 10e-3, c.frequency = 5, c.stiffness = 1e4,
  c.box = "[2e-3, 0.6e-3, 30e-3]", c.seconds = 0.02, c.expect = "completed";
  cases.push_back(c);
  cases.push_back(lowPressureColumn(2.5e-5));
  cases.back().expect = "refused:gas.time_step";
  cases.push_back(lowPressureColumn(0));
  cases.back().expect = "completed";
  c = lowPressureColumn(0);
  c.name = "0.01 atm, DT 1.15 x shear bound", c.tweak = gasStepShare(1.15), c.seconds = 0.05;
  cases.push_back(c);
  c = Case{};
  c.name = "100 bar", c.pressure = 1e7, c.expect = "completed";
  cases.push_back(c);
  c = Case{};
  c.name = "mu x 100, DT 2.5e-5", c.pressure = 101325, c.viscosity = 1.8e-3, c.gasStep = 2.5e-5,
  c.cells = "[8, 1, 25]", c.box = "[2.64e-3, 0.65e-3, 10e-3]", c.expect = "refused:gas.time_step";
  cases.push_back(c);
  c.name = "mu x 100, DT auto", c.gasStep = 0, c.expect = "completed";
  cases.push_back(c);
  c = Case{};
  c.name = "k_n 1e6", c.stiffness = 1e6, c.count = 30, c.seconds = 0.002, c.expect = "completed";
  cases.push_back(c);
  c = Case{};
  c.name = "packed to the lid, A 0.5 mm", c.count = 180, c.box = "[2e-3, 0.6e-3, 1.9e-3]", c.amplitude = 0.5e-3,
  c.expect = "refused:vibration.amplitude";
  cases.push_back(c);
  c.name = "packed to the lid, A 0.1 mm", c.amplitude = 0.1e-3, c.expect = "completed";
  cases.push_back(c);
  c = Case{};
  c.name = "starts 20 % overlapping", c.gamma = 0, c.frequency = 0, c.count = 1;
  overlapping(c, 0.2);
  c.expect = "unstable:overlap";
  cases.push_back(c);
  c.name = "starts 3 % overlapping", c.expect = "completed";
  overlapping(c, 0.03);
  cases.push_back(c);
  c = Case{};
  c.name = "2 beads, cells smaller than d", c.count = 2, c.pressure = 101325, c.cells = "[20, 1, 60]", c.expect = "completed";
  cases.push_back(c);
  c.name = "no beads, gas", c.count = 0, c.expect = "completed";
  cases.push_back(c);
  double wall = 0;
  for (const Case& k : cases) wall += runCase(k).wall;
  std::printf("%zu cases in %.1f s\n", cases.size(), wall);
}

TEST(StabilitySweepStress, GammaAndStiffness) {
  for (double kn : {20.0, 200.0, 2000.0, 2e4})
    for (double gamma : {1.0, 3.0, 6.0, 11.0, 15.0, 20.0, 25.0})
      for (double p : {0.0, 101325.0}) {
        Case c;
        c.name = "Gamma " + formatNumber(gamma) + ", k_n " + formatNumber(kn) + (p > 0 ? ", air" : ", vacuum");
        c.gamma = gamma, c.stiffness = kn, c.pressure = p, c.seconds = 0.04;
        const Outcome o = runCase(c);
        EXPECT_TRUE(o.kind == "completed" || o.kind == "unstable:overlap") << c.name << ": " << o.detail;
      }
}

TEST(StabilitySweepStress, AmplitudeFrequencyPlane) {
  for (double A : {0.1e-3, 1e-3, 3e-3, 10e-3})
    for (double f : {5.0, 20.0, 55.0}) {
      Case c;
      c.name = "A " + formatNumber(A * 1e3) + " mm, " + formatNumber(f) + " Hz, k_n 1e4";
      c.amplitude = A, c.frequency = f, c.stiffness = 1e4, c.box = "[2e-3, 0.6e-3, 30e-3]", c.seconds = 0.02;
      c.pressure = 101325, c.cells = "[6, 1, 40]";
      runCase(c);
    }
}

TEST(StabilitySweepStress, PressureViscosityAndGasStep) {
  for (double p : {1013.25, 1e4, 101325.0, 1e6, 1e7})
    for (double mu : {1.8e-5, 1.8e-4, 1.8e-3})
      for (double DT : {0.0, 2.5e-5}) {
        Case c = lowPressureColumn(DT);
        c.name = "p " + formatNumber(p) + " Pa, mu " + formatNumber(mu) + ", DT " + (DT > 0 ? "2.5e-5" : "auto");
        c.pressure = p, c.viscosity = mu, c.seconds = 0.03;
        const Outcome o = runCase(c);
        if (DT == 0) {
          EXPECT_EQ(o.kind, "completed") << c.name << ": " << o.detail;
        }
      }
  // DT as a share of the viscous limit, the guard bypassed: the onset lies between 1.0 and 1.07
  for (double share : {0.5, 0.9, 1.0, 1.02, 1.07, 1.15, 1.5, 3.0}) {
    Case c = lowPressureColumn(0);
    c.name = "0.01 atm, DT " + formatNumber(share) + " x shear-mode bound", c.tweak = gasStepShare(share), c.seconds = 0.1;
    c.stiffness = 2000, c.count = 50;  // stiff enough that the landing bed stays below 5 % of d
    const Outcome o = runCase(c);
    if (share <= 1.0) {
      EXPECT_EQ(o.kind, "completed") << c.name;
    } else if (share >= 1.07) {
      EXPECT_EQ(o.kind.rfind("unstable:gas", 0), 0u) << c.name << ": " << o.kind;
    }
  }
}

TEST(StabilitySweepStress, StiffnessUpTo1e6) {
  for (double kn : {1e3, 1e4, 1e5, 1e6})
    for (double p : {0.0, 101325.0}) {
      Case c;
      c.name = "k_n " + formatNumber(kn) + (p > 0 ? ", air" : ", vacuum");
      c.stiffness = kn, c.pressure = p, c.count = 50, c.seconds = kn >= 1e5 ? 0.004 : 0.02, c.expect = "completed";
      runCase(c);
    }
}

TEST(StabilitySweepStress, LidOverlapsAndEmptyCells) {
  for (double h : {1.9e-3, 2.2e-3, 3e-3})
    for (double A : {0.0, 0.1e-3, 0.3e-3, 0.6e-3}) {
      Case c;
      c.name = "180 beads, box " + formatNumber(h * 1e3) + " mm, A " + formatNumber(A * 1e3) + " mm";
      c.count = 180, c.box = "[2e-3, 0.6e-3, " + formatNumber(h) + "]", c.amplitude = A, c.pressure = 101325;
      c.cells = "[6, 1, 5]";
      runCase(c);
    }
  for (double f : {0.01, 0.04, 0.1, 0.3, 0.5}) {
    Case c;
    c.name = "starts " + formatNumber(100 * f) + " % overlapping, air", c.pressure = 101325;
    c.count = 1, c.gamma = 0, c.frequency = 0;
    overlapping(c, f);
    const Outcome o = runCase(c);
    if (f > 0.05) {
      EXPECT_EQ(o.kind, "unstable:overlap") << c.name;
    }
  }
  for (int n : {0, 1, 3, 10})
    for (const char* cells : {"[6, 1, 15]", "[40, 1, 120]", "[10, 3, 30]"}) {
      Case c;
      c.name = std::to_string(n) + " beads, cells " + cells, c.count = n, c.pressure = 101325, c.cells = cells;
      c.expect = "completed";
      runCase(c);
    }
}

}  // namespace
}  // namespace vibrobed::sim
