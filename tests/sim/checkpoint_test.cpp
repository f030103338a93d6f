// sim/checkpoint.h: a run saved mid-way and loaded into a fresh State and Workspace continues bit for
// bit as the run that never stopped (gas, tangential springs, neighbor list mid-life, Verlet's F(t)),
// also on another thread count; archives that do not fit are refused with CheckpointError.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "sim/checkpoint.h"
#include "support/fixture.h"

using namespace vibrobed;

namespace {

// a frictional bronze/glass bed in air with a 2-D gas and rough bottom-wall particles
const char* kBed = R"(
[box]
size = [1.65e-3, 0.65e-3, 6e-3]
[[species]]
name = "bronze"
density = 8900
radius = 55e-6
radius_sigma = 7.5e-6
count = 400
[[species]]
name = "glass"
density = 2525
radius = 55e-6
radius_sigma = 7.5e-6
count = 1200
[contact]
friction = 0.3
normal_stiffness = 100
[vibration]
frequency = 55
gamma = 3
[gas]
pressure = 101325
cells = [5, 1, 15]
time_step = 2.5e-5
[neighbor]
sort_every = 3
)";

struct Sim {
  sim::Compiled c;
  sim::Workspace work;
};

void stepN(Sim& r, int n) {
  for (int k = 0; k < n; ++k) sim::step(r.c.model, r.c.state, r.work);
}

// steps `before` from the packed bed, saves, steps `after` (reference); loads the save into a new run on `resumeThreads`
// and steps `after`; returns whether both ended in the same state
bool resumesBitForBit(const std::string& toml, int threads, int resumeThreads, int before, int after) {
  Sim ref{test::compileInline(toml), {}};
  sim::prepareWorkspace(ref.c.model, ref.c.state, ref.work, threads);
  stepN(ref, before);
  const long long savedStep = ref.c.state.step;  // compileScene's packing already stepped
  sim::ArchiveWriter out;
  sim::saveSimulation(out, ref.c.state, ref.work);
  stepN(ref, after);

  Sim resumed{test::compileInline(toml), {}};
  sim::ArchiveReader in(out.bytes());
  sim::loadSimulation(in, resumed.c.model, resumed.c.state, resumed.work, resumeThreads);
  EXPECT_TRUE(in.atEnd());
  EXPECT_EQ(resumed.c.state.step, savedStep);
  stepN(resumed, after);
  const unsigned long long a = sim::stateHash(ref.c.state), b = sim::stateHash(resumed.c.state);
  std::printf("checkpoint after %d steps on %d thread(s) (%.1f kB, %lld list builds), resumed on %d: "
              "hash %016llx (never stopped) / %016llx (resumed), gas steps %lld / %lld\n",
              before, threads, out.bytes().size() / 1e3, static_cast<long long>(ref.work.neighbors.builds), resumeThreads, a, b,
              static_cast<long long>(ref.c.state.gas.gasSteps), static_cast<long long>(resumed.c.state.gas.gasSteps));
  return a == b && ref.c.state.gas.gasSteps == resumed.c.state.gas.gasSteps;
}

}  // namespace

TEST(Checkpoint, ResumesBitForBit) {
  // 1,337 steps: not at a gas step, neighbor-list build or re-sort boundary
  EXPECT_TRUE(resumesBitForBit(kBed, 1, 1, 1337, 600));
}

TEST(Checkpoint, ResumesBitForBitOnAnotherThreadCount) {
  EXPECT_TRUE(resumesBitForBit(kBed, 2, 1, 1201, 500));
  EXPECT_TRUE(resumesBitForBit(kBed, 1, 2, 1201, 500));
}

TEST(Checkpoint, ResumesVelocityVerletBitForBit) {
  // Verlet carries F(t) from one step to the next: it must come from the archive
  EXPECT_TRUE(resumesBitForBit(std::string(kBed) + "[time]\nintegrator = \"verlet\"\n", 1, 1, 911, 400));
}

TEST(Checkpoint, RefusesArchivesThatDoNotFit) {
  Sim r{test::compileInline(kBed), {}};
  sim::prepareWorkspace(r.c.model, r.c.state, r.work, 1);
  stepN(r, 50);
  sim::ArchiveWriter out;
  sim::saveSimulation(out, r.c.state, r.work);

  // truncated
  const std::string cut = out.bytes().substr(0, out.bytes().size() / 2);
  {
    Sim fresh{test::compileInline(kBed), {}};
    sim::ArchiveReader in(cut);
    try {
      sim::loadSimulation(in, fresh.c.model, fresh.c.state, fresh.work, 1);
      ADD_FAILURE() << "a truncated archive was accepted";
    } catch (const sim::CheckpointError& e) {
      std::printf("truncated: %s\n", e.what());
    }
  }
  // another scene: other particle count and gas grid
  std::string other = kBed;
  other.replace(other.find("count = 1200"), 12, "count = 1000");
  other.replace(other.find("cells = [5, 1, 15]"), 18, "cells = [5, 1, 12]");
  {
    Sim fresh{test::compileInline(other), {}};
    sim::ArchiveReader in(out.bytes());
    try {
      sim::loadSimulation(in, fresh.c.model, fresh.c.state, fresh.work, 1);
      ADD_FAILURE() << "an archive of another scene was accepted";
    } catch (const sim::CheckpointError& e) {
      std::printf("other scene: %s\n", e.what());
    }
  }
}
