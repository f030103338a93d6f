// Output files of `vibrobed run`: stats.csv (a complete row per output interval, flushed) and
// summary.json (written atomically at the end, also after an instability).
#pragma once
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include "sim/model.h"
#include "sim/state.h"
#include "sim/workspace.h"

namespace vibrobed::app {

class StatsWriter {
 public:
  StatsWriter(const std::string& path, const sim::Model& model);  // throws std::runtime_error
  // A resumed run: keeps the header and the first keepRows rows of the existing file (the rows
  // up to the checkpoint; later ones came from the run after it) and appends from there.
  // A file from an earlier build that lacks columns this one writes gets them, empty in the kept
  // rows (addedColumns()); one with a column this build does not write is refused.
  StatsWriter(const std::string& path, const sim::Model& model, int keepRows);
  ~StatsWriter();
  void writeRow(const sim::Model& model, const sim::State& state, const sim::Workspace& work);
  int rows() const { return rows_; }
  const std::vector<std::string>& addedColumns() const { return added_; }

 private:
  std::vector<std::string> added_;
  std::FILE* file_ = nullptr;
  int rows_ = 0;
};

// A flat JSON object built key by key, written atomically (temp file + rename).
class JsonObject {
 public:
  void add(const std::string& key, const std::string& value);
  void add(const std::string& key, const char* value) { add(key, std::string(value)); }
  void add(const std::string& key, double value);
  void add(const std::string& key, long long value);
  void add(const std::string& key, int value) { add(key, static_cast<long long>(value)); }
  void add(const std::string& key, bool value);
  void addRaw(const std::string& key, const std::string& json);  // value already JSON
  void setRaw(const std::string& key, const std::string& json);  // replaces the key's value, or adds it
  std::string str() const;
  void write(const std::string& path) const;

 private:
  std::vector<std::pair<std::string, std::string>> items_;
};

std::string jsonEscape(const std::string& s);
// The value of KEY, as JSON text, in a summary.json as JsonObject writes it (one key per line), or
// nullopt.
std::optional<std::string> summaryRawValue(const std::string& json, const std::string& key);
void writeFileAtomically(const std::string& path, const std::string& text);
// "time.end=T" for --time T: all 17 digits, so that the scene gets the very number asked for
// (std::to_string kept 6 decimals: --time 4e-7 became 0, 0.0123456789 became 0.012346)
std::string endTimeOverride(double seconds);
// Why more threads than cores is a notice (vibrobed run --threads, sweep --jobs x --threads-per-job)
inline constexpr const char* kSharedCoresCost =
    "threads that share a core wait for each other at every parallel step (the 2-thread S4 reference beside a "
    "1-thread run on 2 cores ran about 4.5 times slower)";

}  // namespace vibrobed::app
