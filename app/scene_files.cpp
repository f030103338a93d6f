// Scene preset lookup and the load -> override -> compile path shared by all commands.
#include "app/scene_files.h"

#include <algorithm>
#include <cstdlib>
#include <filesystem>

namespace vibrobed::app {

namespace fs = std::filesystem;

std::string assetsDir() {
  if (const char* env = std::getenv("VIBROBED_ASSETS")) return env;
  return VIBROBED_ASSETS_DIR;
}

std::string resolveScenePath(const std::string& name) {
  if (fs::is_regular_file(name)) return name;  // a folder of the same name (an output dir) is no scene
  const fs::path preset = fs::path(assetsDir()) / "scenes" / (name + (fs::path(name).extension() == ".toml" ? "" : ".toml"));
  if (fs::exists(preset)) return preset.string();
  throw sim::SceneError(name, "(file)", 0, "a scene file or a preset name (see `vibrobed scenes`)",
                        "no such scene file or preset");
}

std::vector<std::string> presetPaths() {
  std::vector<std::string> out;
  const fs::path dir = fs::path(assetsDir()) / "scenes";
  if (!fs::exists(dir)) return out;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().extension() == ".toml") out.push_back(e.path().string());
  // by name, so that each preset comes before its -small variant (the paths sort "x-small.toml"
  // before "x.toml")
  std::sort(out.begin(), out.end(), [](const std::string& a, const std::string& b) {
    return fs::path(a).stem().string() < fs::path(b).stem().string();
  });
  return out;
}

sim::Compiled loadAndCompile(const std::string& nameOrPath, const std::vector<std::string>& overrides) {
  sim::Scene scene = sim::loadScene(resolveScenePath(nameOrPath));
  for (const std::string& o : overrides) sim::applyOverride(scene, o);
  return sim::compileScene(scene);
}

}  // namespace vibrobed::app
