// One large sphere among small particles (thesis ch. 6): its own contact list found through the
// cell grid over the cells it covers, its wall contacts, the hold / release / guide constraint.
#pragma once
#include <cstdint>
#include <vector>

#include "sim/model.h"
#include "sim/state.h"
#include "sim/workspace.h"

namespace vibrobed::sim {

// Index of the intruder particle, -1 when the model has none.
int findIntruder(const Model& model, const State& state);

// Rebuilds the intruder's partner list when the pair list was rebuilt (`pairsRebuilt`) or the
// intruder moved more than model.intruder.moveSkin since its last build. Partners: every particle
// j within R + r_j + neighborSkin + moveSkin, found in the cells the sphere covers. Valid because
// small particles move at most skin/2 from the cell-list positions between pair-list builds.
void updateIntruderList(const Model& model, const State& state, Workspace& work, bool pairsRebuilt);

// After a re-sort: partner indices and the intruder index into the new order (history kept).
void remapIntruder(const std::vector<std::int32_t>& newIndex, IntruderList& list);

// Contact forces of the intruder with its partners (eqs. 2.2-2.9) and with the walls (eq. 2.10;
// guided: the y faces are frictionless guides, no contact). Adds to state.force / torque.
void addIntruderForces(const Model& model, State& state, Workspace& work);

// After each integration: before model.intruder.releaseTime the sphere is held still; at the
// first step past it, it gets its velocity (and, with surfaceGap >= 0, its height above the bed);
// guided, its y position and velocity stay fixed.
void constrainIntruder(const Model& model, State& state, const Workspace& work);

// The partners a brute-force search over all particles finds within R + r_j + reach (tests).
std::vector<std::int32_t> intruderPartnersBruteForce(const State& state, int intruder, double reach);

}  // namespace vibrobed::sim
