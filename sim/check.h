// checkState: the runtime instability checks (STYLE.md §9). Throws Instability{check, where, time}.
#pragma once
#include "sim/model.h"
#include "sim/state.h"
#include "sim/workspace.h"

namespace vibrobed::sim {

constexpr double kGasMassTolerance = 1e-8;  // relative gas-mass drift of a closed box that stops a run

void checkState(const Model& model, const State& state, const Workspace& work);

}  // namespace vibrobed::sim
