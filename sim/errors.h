// The three tiers of errors (STYLE.md §9): bad input (SceneError) and runtime instability
// (Instability). Programmer errors are asserts.
#pragma once
#include <stdexcept>
#include <string>

namespace vibrobed::sim {

// Bad input from a scene file, a --set override or a GUI control.
struct SceneError : std::runtime_error {
  std::string file;     // scene file path ("" for --set / controls)
  std::string key;      // dotted key, e.g. "vibration.frequency"
  int line = 0;         // 1-based line in the file, 0 when unknown
  std::string allowed;  // allowed range or values, e.g. "(0, 1e4] Hz"
  std::string detail;   // the message without file, line and key
  SceneError(std::string file_, std::string key_, int line_, std::string allowed_, const std::string& message);
};

// A run that went unstable: which check failed, where (particle / cell) and when.
struct Instability : std::runtime_error {
  std::string check;  // "finite", "overlap", "energy", "escape", "gas_pressure", "gas_density", "gas_mass"
  std::string where;  // e.g. "particle 123 at (x, y, z)"
  double time = 0;    // simulated time [s]
  Instability(std::string check_, std::string where_, double time_, const std::string& detail);
};

}  // namespace vibrobed::sim
