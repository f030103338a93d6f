// Finding scene presets: a path, or a name in assets/scenes/ (VIBROBED_ASSETS overrides the folder).
#pragma once
#include <string>
#include <vector>

#include "sim/scene/compile_scene.h"

namespace vibrobed::app {

std::string assetsDir();
std::string resolveScenePath(const std::string& nameOrPath);  // throws SceneError if not found
std::vector<std::string> presetPaths();                        // assets/scenes/*.toml by name
// load + --set overrides + compile
sim::Compiled loadAndCompile(const std::string& nameOrPath, const std::vector<std::string>& overrides);

}  // namespace vibrobed::app
