// checkState: the runtime instability checks (STYLE.md §9). Throws Instability{check, where, time}.
#pragma once
#include "sim/model.h"
#include "sim/state.h"
#include "sim/workspace.h"

namespace vibrobed::sim {

void checkState(const Model& model, const State& state, const Workspace& work);

}  // namespace vibrobed::sim
