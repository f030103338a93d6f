// Tests of sim/coupling/drag.cpp: P1 packed bed (Ergun), P2 terminal velocity, exact exchange.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "sim/coupling/drag.h"
#include "sim/coupling/void_fraction.h"
#include "sim/gas/compile_gas.h"
#include "sim/gas/flow_solver.h"
#include "sim/gas/grid.h"
#include "sim/verification/gas_cases.h"

using namespace vibrobed::sim;

namespace {
void report(const CaseResult& r) {
  std::printf("%s %s measured=%s target=%s\n", r.name.c_str(), r.pass ? "PASS" : "FAIL", r.measured.c_str(), r.target.c_str());
  for (const auto& d : r.details) std::printf("    %s\n", d.c_str());
}
const std::vector<double> kShifts = {0, 0.125, 0.25, 0.375, 0.5, 0.625, 0.75, 0.875};
}  // namespace

TEST(Drag, PackedBedOneColumnAllShifts) {
  const CaseResult r = verifyPackedBed(1, kShifts, 3000, 0);
  report(r);
  EXPECT_TRUE(r.pass);
}

TEST(Drag, PackedBedStraddlingLattice) {
  // lattice raised by half a particle: every particle layer straddles a cell face
  const CaseResult r = verifyPackedBed(1, {0.0625, 0.5625}, 3000, 1);
  report(r);
  EXPECT_TRUE(r.pass);
}

TEST(Drag, TerminalVelocityGlass110um) {
  const CaseResult r = verifyTerminalVelocity("P2-glass-110um", 2525, 110e-6, 0.4);
  report(r);
  EXPECT_TRUE(r.pass);
}

TEST(Drag, ExchangeConservesMomentumToRoundOff) {
  // closed 3-D box, g = 0, particles moving through the gas: over one gas step the drag impulse
  // the gas loses equals the impulse the particles get in the next DT (sum F_d DT).
  Model m;
  m.box.size = {4e-3, 4e-3, 4e-3};
  m.gravity = {0, 0, 0};
  const Scene scene = parseScene("[gas]\ncells = [4, 4, 4]\ntime_step = 2.5e-5\n");
  SceneReader reader(scene);
  compileGas(reader, m);
  State s;
  unsigned seed = 12345;
  auto rnd = [&]() { seed = seed * 1103515245u + 12345u; return ((seed >> 8) & 0xffff) / 65536.0; };
  for (int p = 0; p < 200; ++p) {
    // keep clear of the walls: every covered face is a solved interior face
    s.position.push_back({1.2e-3 + 1.6e-3 * rnd(), 1.2e-3 + 1.6e-3 * rnd(), 1.2e-3 + 1.6e-3 * rnd()});
    s.velocity.push_back({rnd() - 0.5, rnd() - 0.5, rnd() - 0.5});
    s.force.push_back({});
    s.radius.push_back(55e-6);
    s.invMass.push_back(1 / (2525 * 4.0 / 3.0 * M_PI * std::pow(55e-6, 3)));
    ++s.nParticles;
  }
  initGasState(m, s);
  Workspace w;
  const GasGrid g(m.gas);
  double worst = 0;
  for (int step = 0; step < 5; ++step) {
    computeVoidFraction(m, s, w);
    // gas-side drag impulse over DT: V DT sum_f (betaVelocity_f - beta_f u_f')
    s.time += m.gas.timeStep;
    solveGas(m, s, w);
    Vec3 gasSide;
    for (int d = 0; d < 3; ++d)
      for (int f = 0; f < g.nFaces(d); ++f)
        gasSide[d] += g.volume() * m.gas.timeStep * (s.gas.betaVelocity[d][f] - s.gas.beta[d][f] * s.gas.velocity[d][f]);
    for (auto& f : s.force) f = {};
    addDragForces(m, s, w);
    Vec3 particleSide, scale;
    for (int p = 0; p < s.nParticles; ++p) {
      particleSide += m.gas.timeStep * s.gas.particleDrag[p];
      scale += m.gas.timeStep * Vec3{std::fabs(s.gas.particleDrag[p].x), std::fabs(s.gas.particleDrag[p].y),
                                     std::fabs(s.gas.particleDrag[p].z)};
    }
    const double err = norm(gasSide + particleSide) / norm(scale);
    std::printf("step %d: particle impulse (%.6e, %.6e, %.6e) N s, gas + particle %.3e relative\n", step,
                particleSide.x, particleSide.y, particleSide.z, err);
    worst = std::max(worst, err);
    for (int p = 0; p < s.nParticles; ++p) s.velocity[p] += m.gas.timeStep * s.invMass[p] * s.force[p];
  }
  EXPECT_LT(worst, 1e-12);
}

TEST(DragLong, PackedBedThesisSize) {
  for (const CaseResult& r : runVerifyCase("P1")) {
    report(r);
    EXPECT_TRUE(r.pass);
  }
}

TEST(DragLong, TerminalVelocities) {
  for (const CaseResult& r : runVerifyCase("P2")) {
    report(r);
    EXPECT_TRUE(r.pass) << r.name;
  }
}

TEST(Drag, StiffCouplingStaysStable) {
  // 1 um glass spheres at solids fraction ~0.4 in 10 um cells, 10 atm: DT / tau_p ~ 10 on the
  // particle side and DT beta / (eps rho) ~ 1e3 on the gas side; held drag and implicit beta
  // must keep both bounded (an explicit drag c (u - v) held over DT would amplify the slip by
  // |1 - DT/tau_p| ~ 5 per gas step)
  Model m;
  m.box.size = {30e-6, 30e-6, 30e-6};
  const Scene scene = parseScene("[gas]\npressure = 1013250\ncells = [3, 3, 3]\ntime_step = 2.5e-5\n");
  SceneReader reader(scene);
  compileGas(reader, m);
  State s;
  unsigned seed = 7;
  auto rnd = [&]() { seed = seed * 1103515245u + 12345u; return ((seed >> 8) & 0xffff) / 65536.0; };
  const double R = 1e-6, mass = 2525 * 4.0 / 3.0 * M_PI * R * R * R;
  for (int p = 0; p < 2500; ++p) {
    s.position.push_back({30e-6 * rnd(), 30e-6 * rnd(), 30e-6 * rnd()});
    s.velocity.push_back({0.01 * (rnd() - 0.5), 0.01 * (rnd() - 0.5), 0.01 * (rnd() - 0.5)});
    s.force.push_back({});
    s.radius.push_back(R);
    s.invMass.push_back(1 / mass);
    ++s.nParticles;
  }
  initGasState(m, s);
  Workspace w;
  const int sub = 10;
  double maxV = 0, maxU = 0;
  for (int n = 0; n < 200; ++n) {
    for (int k = 0; k < sub; ++k) {
      for (int p = 0; p < s.nParticles; ++p) s.force[p] = mass * m.gravity;
      addDragForces(m, s, w);
      for (int p = 0; p < s.nParticles; ++p) s.velocity[p] += m.gas.timeStep / sub * s.invMass[p] * s.force[p];
    }
    s.time += m.gas.timeStep;
    computeVoidFraction(m, s, w);
    solveGas(m, s, w);
    maxV = 0;
    maxU = 0;
    for (const Vec3& v : s.velocity) maxV = std::max(maxV, norm(v));
    for (int d = 0; d < 3; ++d)
      for (double u : s.gas.velocity[d]) maxU = std::max(maxU, std::fabs(u));
  }
  std::printf("after 200 DT: max particle speed %.3e m/s, max gas speed %.3e m/s, eps min %.3f\n", maxV, maxU,
              *std::min_element(s.gas.voidFraction.begin(), s.gas.voidFraction.end()));
  EXPECT_TRUE(std::isfinite(maxV) && std::isfinite(maxU));
  EXPECT_LT(maxV, 1e-3);  // started at up to 0.009 m/s; settles to the hindered terminal velocity
  EXPECT_LT(maxU, 1e-3);
}

// VALIDATION.md P3 through compileScene + step(): 2,000 glass spheres d = 1 mm at 0.98 m/s;
// the time-averaged pressure drop from the distributor to above the bed is the bed weight per
// area (minus buoyancy, plus the gas column and momentum flux) within 1 % (about 65 s on one core)
TEST(Drag, FluidizedBedPressureDropCarriesTheBedWeight) {
  const CaseResult r = verifyFluidizedBed(kFluidizedBed);
  report(r);
  EXPECT_TRUE(r.pass);
}

// the same bed on 1 mm cells, averaged over 8 s
TEST(DragLong, FluidizedBedFineGridLongAverage) {
  const CaseResult r = verifyFluidizedBed(kFluidizedBedLong);
  report(r);
  EXPECT_TRUE(r.pass);
}

TEST(Drag, HeldSuspensionCarriesTheBedWeight) {
  const CaseResult r = verifyHeldSuspension("P3-held", 0.25e-3, 0.4, 8);
  report(r);
  EXPECT_TRUE(r.pass);
}

// the bed on the distributor, and half a cell above it: the drag the lowest cells give to the
// inflow face is balanced in the half cell below their centres (bottomPressure and the particles'
// pressure gradient there); a half-counted reaction made these 0.7 % and 0.4 % low
TEST(Drag, HeldSuspensionOnTheDistributorCarriesTheBedWeight) {
  for (double bottom : {0.0, 0.5}) {
    const CaseResult r = verifyHeldSuspension("P3-held-" + std::to_string(bottom), 0.25e-3, 0.4, bottom);
    report(r);
    EXPECT_TRUE(r.pass);
  }
}
