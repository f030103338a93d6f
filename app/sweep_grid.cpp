// Sweep grid expansion and the per-point overrides of `vibrobed sweep` (thesis fig. 4.1 grids).
#include "app/sweep_grid.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "app/scene_files.h"
#include "app/usage_error.h"
#include "sim/scene/scene.h"

namespace vibrobed::app {

namespace {

std::string formatNumber(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.12g", v);
  return buf;
}

double toNumber(const std::string& s, const std::string& option) {
  size_t used = 0;
  double v = 0;
  try {
    v = std::stod(s, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != s.size() || s.empty()) throw UsageError("--vary " + option + ": '" + s + "' is not a number");
  return v;
}

std::optional<double> numberAt(const toml::table& root, const std::string& key) {
  const toml::node* n = root.at_path(key).node();
  if (!n) return std::nullopt;
  if (auto v = n->value<double>()) return *v;
  return std::nullopt;
}

}  // namespace

SweepAxis parseVaryOption(const std::string& option) {
  const size_t eq = option.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == option.size())
    throw UsageError("--vary '" + option + "': expected name=a:b:step or name=v1,v2,...");
  SweepAxis axis;
  axis.name = option.substr(0, eq);
  const std::string spec = option.substr(eq + 1);
  if (axis.name == "frequency") axis.key = "vibration.frequency";
  else if (axis.name == "gamma") axis.key = "vibration.gamma";
  else if (axis.name == "amplitude") axis.key = "vibration.amplitude";
  else if (axis.name == "pressure") axis.key = "gas.pressure";
  else if (axis.name.find('.') != std::string::npos) axis.key = axis.name;
  else
    throw UsageError("--vary " + axis.name + ": not frequency, gamma, amplitude, pressure or a dotted scene key");
  if (spec.find(':') != std::string::npos) {
    std::vector<std::string> parts;
    std::stringstream ss(spec);
    for (std::string part; std::getline(ss, part, ':');) parts.push_back(part);
    if (parts.size() != 3) throw UsageError("--vary " + option + ": a range is a:b:step");
    const double a = toNumber(parts[0], option), b = toNumber(parts[1], option), step = toNumber(parts[2], option);
    if (!(step > 0) || b < a) throw UsageError("--vary " + option + ": needs a <= b and step > 0");
    const int n = int(std::floor((b - a) / step + 1e-9)) + 1;
    if (n > 10000) throw UsageError("--vary " + option + ": more than 10000 values");
    for (int k = 0; k < n; ++k) axis.values.push_back(formatNumber(a + k * step));
  } else {
    std::stringstream ss(spec);
    for (std::string v; std::getline(ss, v, ',');)
      if (!v.empty()) axis.values.push_back(v);
  }
  if (axis.values.empty()) throw UsageError("--vary " + option + ": no values");
  if (axis.key != axis.name)  // frequency, gamma, amplitude, pressure: numbers, checked before any point starts
    for (const std::string& v : axis.values) toNumber(v, option);
  return axis;
}

std::vector<SweepPoint> expandGrid(const std::vector<SweepAxis>& axes) {
  std::vector<SweepPoint> points;
  if (axes.empty()) return points;
  size_t total = 1;
  for (const SweepAxis& a : axes) total *= a.values.size();
  for (size_t k = 0; k < total; ++k) {
    SweepPoint p;
    p.index = int(k);
    p.values.resize(axes.size());
    size_t rest = k;
    for (size_t a = axes.size(); a-- > 0;) {
      p.values[a] = axes[a].values[rest % axes[a].values.size()];
      rest /= axes[a].values.size();
    }
    points.push_back(p);
  }
  return points;
}

SceneVibration readSceneVibration(const std::string& scenePath, const std::vector<std::string>& fixedSets) {
  sim::Scene scene = sim::loadScene(resolveScenePath(scenePath));
  for (const std::string& s : fixedSets) sim::applyOverride(scene, s);
  SceneVibration v;
  v.hasAmplitude = scene.root.at_path("vibration.amplitude").node() != nullptr;
  v.hasGamma = scene.root.at_path("vibration.gamma").node() != nullptr;
  v.frequency = numberAt(scene.root, "vibration.frequency").value_or(0.0);
  v.gravity = numberAt(scene.root, "physics.gravity").value_or(9.81);
  return v;
}

std::vector<std::string> pointOverrides(const std::vector<SweepAxis>& axes, const SweepPoint& point,
                                        const SceneVibration& vib, const std::vector<std::string>& fixedSets) {
  std::vector<std::string> sets = fixedSets;
  double frequency = vib.frequency;
  bool setsAmplitude = false, setsGamma = false;
  for (size_t a = 0; a < axes.size(); ++a) {
    if (axes[a].key == "vibration.frequency") frequency = toNumber(point.values[a], axes[a].name);
    setsAmplitude |= axes[a].key == "vibration.amplitude";
    setsGamma |= axes[a].key == "vibration.gamma";
  }
  const double omega2 = std::pow(2 * M_PI * frequency, 2);
  for (size_t a = 0; a < axes.size(); ++a) {
    std::string key = axes[a].key, value = point.values[a];
    if (key == "vibration.gamma" && vib.hasAmplitude && !setsAmplitude && omega2 > 0) {
      key = "vibration.amplitude";  // the scene gives A: say Gamma as A = Gamma g / omega^2 (eq. 2.24)
      value = formatNumber(toNumber(value, axes[a].name) * vib.gravity / omega2);
    } else if (key == "vibration.amplitude" && vib.hasGamma && !setsGamma && vib.gravity > 0) {
      key = "vibration.gamma";
      value = formatNumber(toNumber(value, axes[a].name) * omega2 / vib.gravity);
    }
    sets.push_back(key + "=" + value);
  }
  return sets;
}

std::string pointDir(const std::string& outDir, int index) { return outDir + "/point_" + std::to_string(index); }

std::optional<std::string> jsonValue(const std::string& json, const std::string& key) {
  const std::string quoted = "\"" + key + "\":";
  size_t at = json.find(quoted);
  if (at == std::string::npos) return std::nullopt;
  at += quoted.size();
  while (at < json.size() && json[at] == ' ') ++at;
  if (at >= json.size()) return std::nullopt;
  if (json[at] == '"') {
    std::string out;
    for (size_t k = at + 1; k < json.size() && json[k] != '"'; ++k) {
      if (json[k] == '\\' && k + 1 < json.size()) ++k;
      out += json[k];
    }
    return out;
  }
  const size_t end = json.find_first_of(",}\n", at);
  std::string v = json.substr(at, end == std::string::npos ? std::string::npos : end - at);
  while (!v.empty() && v.back() == ' ') v.pop_back();
  return v;
}

std::string readTextFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) return "";
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace vibrobed::app
