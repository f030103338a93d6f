// Checkpoint / restart (sim/checkpoint.h): State and springs by persistent id into a byte archive,
// and the Workspace rebuilt from it.
#include "sim/checkpoint.h"

#include <algorithm>
#include <string>

#include "sim/dem/neighbor_list.h"
#include "sim/step.h"

namespace vibrobed::sim {

namespace {

template <class Archive, class G>
void gasArrays(Archive& a, G& g) {
  a.vec(g.voidFraction);
  a.vec(g.pressure);
  a.vec(g.density);
  a.vec(g.voidFractionOld);
  a.vec(g.wallFraction);
  a.vec(g.wallFractionOld);
  for (int d = 0; d < 3; ++d) {
    a.vec(g.velocity[d]);
    a.vec(g.boundaryPressure[d]);
    a.vec(g.beta[d]);
    a.vec(g.betaVelocity[d]);
  }
  a.vec(g.dragCoefficient);
  a.vec(g.couplingPosition);
  a.vec(g.couplingVelocity);
  a.vec(g.particleForce);
  a.vec(g.particleDrag);
  a.pod(g.particleForceStale);
  a.pod(g.pressureIterations);
  a.pod(g.maxMassDefect);
  a.pod(g.initialMass);
  a.pod(g.gasSteps);
}

template <class Archive, class S>
void stateArrays(Archive& a, S& s) {
  a.pod(s.time);
  a.pod(s.step);
  a.pod(s.nParticles);
  a.vec(s.position);
  a.vec(s.velocity);
  a.vec(s.angularVelocity);
  a.vec(s.force);
  a.vec(s.torque);
  a.vec(s.radius);
  a.vec(s.invMass);
  a.vec(s.invInertia);
  a.vec(s.species);
  a.vec(s.id);
  a.pod(s.intruderReleased);
  gasArrays(a, s.gas);
}

template <class Archive, class W>
void listArrays(Archive& a, W& w) {
  auto& nl = w.neighbors;
  a.vec(nl.start);
  a.vec(nl.partner);
  a.vec(nl.history);
  a.vec(nl.touched);
  a.vec(nl.sqrtReducedMass);
  a.vec(nl.positionAtBuild);
  a.pod(nl.builds);
  a.pod(nl.valid);
  a.pod(nl.pairDisplacement2);
  a.pod(nl.displacementFresh);
  auto& wl = w.walls;
  a.vec(wl.positionAtBuild);
  a.pod(wl.maxDisplacement2);
  a.pod(wl.builds);
  a.vec(wl.particle);
  a.vec(wl.plane);
  a.vec(wl.sqrtMass);
  a.vec(wl.history);
  a.vec(wl.touched);
  auto& g = w.cells;  // the intruder's list searches it between pair-list builds
  a.pod(g.nx);
  a.pod(g.ny);
  a.pod(g.nz);
  a.pod(g.cellSize);
  a.pod(g.origin);
  a.vec(g.cellStart);
  a.vec(g.items);
  a.vec(g.cellOf);
  auto& il = w.intruder;
  a.pod(il.index);
  a.vec(il.partner);
  a.vec(il.history);
  a.vec(il.wallHistory);
  a.pod(il.positionAtBuild);
  a.pod(il.reach);
  a.pod(il.builds);
  a.pod(il.valid);
  a.vec(w.planeForce);
  a.pod(w.speedLimit);
  a.pod(w.forcesValid);
  a.pod(w.maxOverlapRatio);
  a.pod(w.peakOverlapRatio);
}

template <class T>
bool emptyOr(const std::vector<T>& v, size_t n) {  // per-particle gas arrays are filled at the first gas step
  return v.empty() || v.size() == n;
}

}  // namespace

void saveSimulation(ArchiveWriter& out, const State& state, const Workspace& work) {
  out.tag("STAT");
  stateArrays(out, state);
  out.tag("LIST");
  listArrays(out, work);
}

void loadSimulation(ArchiveReader& in, const Model& model, State& state, Workspace& work, int nThreads) {
  State loaded;
  in.tag("STAT");
  stateArrays(in, loaded);
  const size_t n = static_cast<size_t>(loaded.nParticles);
  if (loaded.nParticles < 0 || loaded.position.size() != n || loaded.velocity.size() != n ||
      loaded.angularVelocity.size() != n || loaded.force.size() != n || loaded.torque.size() != n ||
      loaded.radius.size() != n || loaded.invMass.size() != n || loaded.invInertia.size() != n ||
      loaded.species.size() != n || loaded.id.size() != n)
    throw CheckpointError("checkpoint: the particle arrays disagree in length (corrupt file)");
  if (state.nParticles > 0 && state.nParticles != loaded.nParticles)
    throw CheckpointError("checkpoint: it holds " + std::to_string(loaded.nParticles) + " particles, the scene " +
                          std::to_string(state.nParticles) + " (another scene)");
  for (int s : loaded.species)
    if (s < 0 || s >= model.nSpecies) throw CheckpointError("checkpoint: a particle of an unknown species (another scene)");
  const GasState& g = loaded.gas;
  // a gas switched off by the controls keeps its grid for a later change (applyControls)
  const size_t cells = g.voidFraction.empty() && !model.gas.enabled ? 0 : static_cast<size_t>(model.gas.nCells());
  if (g.voidFraction.size() != cells || g.pressure.size() != cells || g.density.size() != cells ||
      !emptyOr(g.dragCoefficient, n) || !emptyOr(g.couplingPosition, n) || !emptyOr(g.couplingVelocity, n) ||
      !emptyOr(g.particleForce, n) || !emptyOr(g.particleDrag, n))
    throw CheckpointError("checkpoint: its gas holds " + std::to_string(g.voidFraction.size()) + " cells, the scene " +
                          std::to_string(cells) + " (another scene or gas grid)");
  Workspace lists;
  in.tag("LIST");
  listArrays(in, lists);
  const NeighborList& nl = lists.neighbors;
  const WallList& wl = lists.walls;
  const bool springs = model.tangentialHistory;
  if (nl.start.size() != n + 1 || nl.start.back() != static_cast<std::int32_t>(nl.partner.size()) ||
      nl.sqrtReducedMass.size() != nl.partner.size() || nl.positionAtBuild.size() != n ||
      (springs && (nl.history.size() != nl.partner.size() || nl.touched.size() != nl.partner.size())) ||
      wl.positionAtBuild.size() != n || wl.plane.size() != wl.particle.size() || wl.sqrtMass.size() != wl.particle.size() ||
      (springs && (wl.history.size() != wl.particle.size() || wl.touched.size() != wl.particle.size())) ||
      lists.cells.cellOf.size() != n || lists.cells.items.size() != n || lists.planeForce.size() != model.planes.size())
    throw CheckpointError("checkpoint: the neighbor lists do not fit the particles or the scene (corrupt file)");
  // per-thread buffers for nThreads (its forced list build is then replaced by the archived lists,
  // and state by the archived one, in the archived particle order)
  Profile profile = work.profile;
  state = loaded;
  prepareWorkspace(model, state, work, nThreads);
  state = std::move(loaded);
  work.profile = profile;
  work.neighbors.start = std::move(lists.neighbors.start);
  work.neighbors.partner = std::move(lists.neighbors.partner);
  work.neighbors.history = std::move(lists.neighbors.history);
  work.neighbors.touched = std::move(lists.neighbors.touched);
  work.neighbors.sqrtReducedMass = std::move(lists.neighbors.sqrtReducedMass);
  work.neighbors.positionAtBuild = std::move(lists.neighbors.positionAtBuild);
  work.neighbors.builds = lists.neighbors.builds;
  work.neighbors.valid = lists.neighbors.valid;
  work.neighbors.pairDisplacement2 = lists.neighbors.pairDisplacement2;
  work.neighbors.displacementFresh = lists.neighbors.displacementFresh;
  setEntryOwners(state, work);
  balanceListThreads(work);
  work.walls.positionAtBuild = std::move(lists.walls.positionAtBuild);
  work.walls.maxDisplacement2 = lists.walls.maxDisplacement2;
  work.walls.builds = lists.walls.builds;
  work.walls.particle = std::move(lists.walls.particle);
  work.walls.plane = std::move(lists.walls.plane);
  work.walls.sqrtMass = std::move(lists.walls.sqrtMass);
  work.walls.history = std::move(lists.walls.history);
  work.walls.touched = std::move(lists.walls.touched);
  work.cells = std::move(lists.cells);
  work.intruder = std::move(lists.intruder);
  work.planeForce = std::move(lists.planeForce);
  work.speedLimit = lists.speedLimit;
  work.forcesValid = lists.forcesValid;
  work.maxOverlapRatio = lists.maxOverlapRatio;
  work.peakOverlapRatio = lists.peakOverlapRatio;
  work.gas.particleWeights.start.clear();  // rebuilt from GasState::couplingPosition in this order
}

}  // namespace vibrobed::sim
