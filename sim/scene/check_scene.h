// checkSceneValues: the scene's keys, types and ranges checked as compileScene checks them, without
// the packing or the stability guard (a sweep checks every point before it runs one).
#pragma once
#include "sim/scene/scene.h"

namespace vibrobed::sim {

// Throws the SceneError compileScene would throw for an unknown key, a wrong type or a value out of
// range; quick (no particles deposited). Guard refusals (GuardRefusal) are not found here.
void checkSceneValues(const Scene& scene);

}  // namespace vibrobed::sim
