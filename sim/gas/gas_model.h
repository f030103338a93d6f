// Immutable gas-phase parameters of a Model (thesis §2.2.8). Filled by compileScene.
#pragma once

namespace vibrobed::sim {

struct GasModel {
  bool enabled = false;  // false: vacuum, no grid, no gas stages (issue: skip what a scene does not need)
};

}  // namespace vibrobed::sim
