// `vibrobed scenes`: lists the presets in assets/scenes/ with their descriptions.
#include <cstdio>
#include <filesystem>

#include "app/commands.h"
#include "app/scene_files.h"

namespace vibrobed::app {

void registerScenesCommand(CLI::App& root, int& exitCode) {
  CLI::App* cmd = root.add_subcommand("scenes", "List the scene presets in assets/scenes/");
  cmd->callback([&exitCode]() {
    for (const std::string& path : presetPaths()) {
      std::string description;
      try {
        const sim::Scene scene = sim::loadScene(path);
        description = scene.root["scene"]["description"].value_or(std::string());
      } catch (const sim::SceneError& e) {
        description = std::string("(invalid: ") + e.what() + ")";
      }
      std::printf("%-28s %s\n", std::filesystem::path(path).stem().string().c_str(), description.c_str());
    }
    exitCode = 0;
  });
}

}  // namespace vibrobed::app
