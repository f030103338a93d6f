// A Scene is the parsed TOML of a scene file plus --set overrides (STYLE.md §1); compileScene
// turns it into Model + State. SceneReader reads typed, range-checked keys and reports unknown ones.
#pragma once
#include <set>
#include <string>
#include <vector>

#include <toml++/toml.h>

#include "sim/errors.h"

namespace vibrobed::sim {

struct Scene {
  std::string path;                  // file it came from ("" for inline text)
  toml::table root;
  std::set<std::string> overridden;  // keys set by --set (reported with file "--set")
};

// Parses TOML text; syntax errors become SceneError with the line.
Scene parseScene(const std::string& text, const std::string& path = "");
// Reads a scene file (SceneError if missing or malformed).
Scene loadScene(const std::string& path);
// Applies "key=value" (value in TOML syntax; bare words are taken as strings). Creates tables.
void applyOverride(Scene& scene, const std::string& assignment);

// A number as error messages print it (shortest %g form).
std::string formatNumber(double v);

// A closed or open interval for numeric keys, printed in errors as e.g. "(0, 1e4] Hz".
struct Range {
  double lo = -1e300, hi = 1e300;
  bool loOpen = false, hiOpen = false;
  std::string unit;
  static Range closed(double lo, double hi, std::string unit = "") { return {lo, hi, false, false, std::move(unit)}; }
  static Range positive(double hi = 1e300, std::string unit = "") { return {0, hi, true, false, std::move(unit)}; }
  static Range nonNegative(double hi = 1e300, std::string unit = "") { return {0, hi, false, false, std::move(unit)}; }
  bool contains(double v) const;
  std::string str() const;
};

// Typed access by dotted path ("vibration.frequency", "species[1].radius"). Every key read is
// remembered; checkAllKeysUsed() rejects the rest as unknown.
class SceneReader {
 public:
  explicit SceneReader(const Scene& scene) : scene_(scene) {}
  bool has(const std::string& key) const;
  double number(const std::string& key, double fallback, const Range& range);
  int integer(const std::string& key, int fallback, const Range& range);
  bool boolean(const std::string& key, bool fallback);
  std::string text(const std::string& key, const std::string& fallback);
  std::string choice(const std::string& key, const std::string& fallback, const std::vector<std::string>& allowed);
  std::vector<double> numbers(const std::string& key, const std::vector<double>& fallback, size_t count,
                              const Range& range);
  std::vector<std::string> texts(const std::string& key, const std::vector<std::string>& allowed);
  size_t arraySize(const std::string& key);  // length of an array (of tables); 0 when absent
  // an error at `key`, with its line (or "--set") and the allowed range
  SceneError error(const std::string& key, const std::string& allowed, const std::string& message) const;
  void checkAllKeysUsed() const;
  const Scene& scene() const { return scene_; }

 private:
  const toml::node* node(const std::string& key) const;
  const Scene& scene_;
  std::set<std::string> used_;
};

}  // namespace vibrobed::sim
