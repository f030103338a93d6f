// The parameter grid of `vibrobed sweep`: --vary axes, their cartesian product as numbered
// points, the --set overrides of each point, and the point folders' files (point.json, summary.json).
#pragma once
#include <optional>
#include <string>
#include <vector>

namespace vibrobed::app {

struct SweepAxis {
  std::string name;                 // as given: "frequency", "gamma", "contact.friction"
  std::string key;                  // scene key: "vibration.frequency", ...
  std::vector<std::string> values;  // TOML values, in order
};

// "name=a:b:step" (inclusive, numeric) or "name=v1,v2,...". frequency, gamma, amplitude and
// pressure map to vibration.frequency, vibration.gamma, vibration.amplitude, gas.pressure; any
// other name must be a dotted scene key. Throws UsageError (app/usage_error.h) with the reason.
SweepAxis parseVaryOption(const std::string& option);

struct SweepPoint {
  int index = 0;                    // K of DIR/point_K; the first axis varies slowest
  std::vector<std::string> values;  // one per axis
};

std::vector<SweepPoint> expandGrid(const std::vector<SweepAxis>& axes);

// Vibration keys of the scene after the fixed --set overrides: which of amplitude / gamma it
// gives, its frequency and gravity, so a point can say Gamma where the scene says A (or back).
struct SceneVibration {
  bool hasAmplitude = false, hasGamma = false;
  double frequency = 0;  // [Hz]
  double gravity = 9.81;  // [m/s^2]
};
SceneVibration readSceneVibration(const std::string& scenePath, const std::vector<std::string>& fixedSets);

// The --set assignments of one point: the fixed ones, then one per axis, with Gamma turned into
// an amplitude (A = Gamma g / (2 pi f)^2) when the scene gives the amplitude, and back.
std::vector<std::string> pointOverrides(const std::vector<SweepAxis>& axes, const SweepPoint& point,
                                        const SceneVibration& vibration, const std::vector<std::string>& fixedSets);

// DIR/point_K
std::string pointDir(const std::string& outDir, int index);

// A flat JSON value by key ("status" -> completed); strings unquoted. Empty when absent.
std::optional<std::string> jsonValue(const std::string& json, const std::string& key);
std::string readTextFile(const std::string& path);  // "" when missing

}  // namespace vibrobed::app
