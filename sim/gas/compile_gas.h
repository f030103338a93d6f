// Reads the [gas] table of a scene into Model::gas (thesis §2.2.8, §2.3.4). Keys: docs/scenes.md.
#pragma once
#include "sim/model.h"
#include "sim/scene/scene.h"

namespace vibrobed::sim {

// Fills model.gas from every gas.* key (range-checked). Needs model.box.size. Pressure 0 or
// gas.enabled = false leaves the gas disabled (no grid, no stages).
void compileGas(SceneReader& reader, Model& model);

constexpr double kMaxGasCells = 4e6;   // nx ny nz beyond this are refused (memory of the solver)
constexpr double kMinGasPressure = 1;  // [Pa]; lower non-zero pressures are refused

}  // namespace vibrobed::sim
