// step(): determinism (same scene, same threads -> identical state hash) and the neighbor list
// against brute force, including history carried through rebuilds and re-sorts.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>

#include "sim/dem/contacts_wide.h"
#include "sim/dem/neighbor_list.h"
#include "support/fixture.h"

using namespace vibrobed;

namespace {
const char* kBed = R"(
[box]
size = [1.65e-3, 0.65e-3, 9e-3]
[[species]]
name = "bronze"
density = 8900
radius = 55e-6
radius_sigma = 7.5e-6
count = 1100
[[species]]
name = "glass"
density = 2525
radius = 55e-6
radius_sigma = 7.5e-6
count = 3300
[vibration]
frequency = 55
amplitude = 0.9e-3
[neighbor]
sort_every = 3
)";
}

TEST(Step, DeterministicForFixedThreadCount) {
  for (int threads : {1, 2}) {
    unsigned long long hash[2];
    int used = 0;
    for (int run = 0; run < 2; ++run) {
      sim::Compiled c = test::compileInline(kBed);
      sim::Workspace work;
      sim::prepareWorkspace(c.model, c.state, work, threads);
      for (int k = 0; k < 1000; ++k) sim::step(c.model, c.state, work);
      used = work.nThreads;
      hash[run] = sim::stateHash(c.state);
    }
    std::printf("determinism, %d thread(s) asked, %d used: hash %016llx / %016llx\n", threads, used, hash[0], hash[1]);
    EXPECT_EQ(used, threads);
    EXPECT_EQ(hash[0], hash[1]);
  }
}

// a piston under a fixed column in vacuum (lab-frame walls, thesis §2.3): the bottom plate moves
// and its velocity enters the wall contacts
const char* kPiston = R"(
[box]
size = [1.65e-3, 0.65e-3, 6e-3]
[[species]]
name = "glass"
density = 2525
radius = 55e-6
radius_sigma = 7.5e-6
count = 1500
[vibration]
frequency = 55
amplitude = 0.9e-3
[gas]
pressure = 0
frame = "lab"
moving_walls = "bottom"
[neighbor]
sort_every = 3
)";

TEST(Step, WidePassesMatchScalarPassesBitForBit) {
  // the AVX-512 passes (sim/dem/contacts_wide.h, integrate_wide.h: the pair touching test and law,
  // the wall passes, the integration) against the scalar and two-lane code: a vibrated, polydisperse
  // two-species bed (per-pair parameters, tangential history) and a piston (moving plane), 1,000
  // steps each; the particle state and the forces on the planes must agree bit for bit
  const bool wide = sim::wideContactsAvailable();
  // the bed with rough side walls: glued beads (infinite mass) among the contacts
  const std::string roughBed = std::string(kBed).replace(std::string(kBed).find("[[species]]"), 0,
                                                         "[box.rough_walls]\nfaces = [\"x-\", \"x+\"]\nheight = 3e-3\n");
  for (const char* scene : {roughBed.c_str(), kPiston}) {
    for (int threads : {1, 2}) {
      unsigned long long hash[2];
      std::vector<sim::Vec3> planeForce[2];
      int contacts = 0, wallEntries = 0;
      for (int run = 0; run < 2; ++run) {
        sim::Compiled c = test::compileInline(scene);
        sim::Workspace work;
        sim::prepareWorkspace(c.model, c.state, work, threads);
        EXPECT_EQ(work.wideContacts, wide);
        work.wideContacts = run == 0 && wide;
        for (int k = 0; k < 1000; ++k) sim::step(c.model, c.state, work);
        hash[run] = sim::stateHash(c.state);
        planeForce[run] = work.planeForce;
        contacts = static_cast<int>(work.neighbors.partner.size());
        wallEntries = static_cast<int>(work.walls.particle.size());
        if (scene == kPiston) {
          EXPECT_TRUE(c.model.movingPlanes);
        } else {
          EXPECT_GT(std::count(c.state.invMass.begin(), c.state.invMass.end(), 0.0), 0) << "glued beads";
        }
      }
      std::printf("%s, %d thread(s): %s hash %016llx, scalar hash %016llx (%d pair-list and %d wall-list entries at the end)\n",
                  scene == kPiston ? "piston" : "vibrated bed, rough side walls", threads,
                  wide ? "AVX-512" : "AVX-512 not on this CPU; scalar again:", hash[0], hash[1], contacts, wallEntries);
      EXPECT_EQ(hash[0], hash[1]);
      ASSERT_EQ(planeForce[0].size(), planeForce[1].size());
      for (size_t p = 0; p < planeForce[0].size(); ++p)
        for (int e = 0; e < 3; ++e) EXPECT_EQ(planeForce[0][p][e], planeForce[1][p][e]) << "plane " << p;
    }
  }
}

TEST(Step, NeighborListHoldsEveryContact) {
  sim::Compiled c = test::compileInline(kBed);
  sim::Workspace work;
  sim::prepareWorkspace(c.model, c.state, work, 2);
  for (int k = 0; k < 2000; ++k) {
    sim::step(c.model, c.state, work);
    if (k % 250 != 0) continue;
    // every overlapping pair must be in the half list
    const sim::State& s = c.state;
    const sim::NeighborList& nl = work.neighbors;
    for (int i = 0; i < s.nParticles; ++i)
      for (int j = i + 1; j < s.nParticles; ++j) {
        if (sim::norm(s.position[i] - s.position[j]) >= s.radius[i] + s.radius[j]) continue;
        bool found = false;
        for (int e = nl.start[i]; e < nl.start[i + 1]; ++e) found = found || nl.partner[e] == j;
        ASSERT_TRUE(found) << "pair " << i << "," << j << " missing at step " << k;
      }
  }
  std::printf("neighbor list: %lld builds in 2000 steps, %zu entries\n", work.neighbors.builds, work.neighbors.partner.size());
}

TEST(Step, TangentialHistorySurvivesRebuildsAndResorts) {
  // the same bed stepped with lists rebuilt (and re-sorted) every step must follow the normal run
  sim::Compiled a = test::compileInline(kBed);
  sim::Compiled b = a;
  b.model.sortEveryRebuilds = 1;
  sim::Workspace wa, wb;
  sim::prepareWorkspace(a.model, a.state, wa, 1);
  sim::prepareWorkspace(b.model, b.state, wb, 1);
  for (int k = 0; k < 300; ++k) {
    sim::step(a.model, a.state, wa);
    sim::updateNeighborList(b.model, b.state, wb, true);
    sim::step(b.model, b.state, wb);
  }
  double worst = 0;
  for (int i = 0; i < a.state.nParticles; ++i) {
    const int j = test::indexOf(b.state, a.state.id[i]);
    worst = std::max(worst, sim::norm(a.state.velocity[i] - b.state.velocity[j]));
  }
  std::printf("history carry-over: max velocity difference after 300 steps = %.3e m/s (%lld vs %lld builds)\n", worst,
              wa.neighbors.builds, wb.neighbors.builds);
  EXPECT_LT(worst, 1e-9);
}
