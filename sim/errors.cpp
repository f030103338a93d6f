// Formatting of the error types in errors.h.
#include "sim/errors.h"

#include <sstream>

namespace vibrobed::sim {

namespace {
std::string sceneMessage(const std::string& file, const std::string& key, int line, const std::string& allowed,
                         const std::string& message) {
  std::ostringstream s;
  if (!file.empty()) s << file << ":";
  if (line > 0) s << line << ": ";
  else if (!file.empty()) s << " ";
  s << "'" << key << "': " << message;
  if (!allowed.empty()) s << " (allowed: " << allowed << ")";
  return s.str();
}
std::string instabilityMessage(const std::string& check, const std::string& where, double time,
                               const std::string& detail) {
  std::ostringstream s;
  s << "instability: check '" << check << "' failed at t = " << time << " s, " << where << ": " << detail;
  return s.str();
}
}  // namespace

SceneError::SceneError(std::string file_, std::string key_, int line_, std::string allowed_, const std::string& message)
    : std::runtime_error(sceneMessage(file_, key_, line_, allowed_, message)),
      file(std::move(file_)), key(std::move(key_)), line(line_), allowed(std::move(allowed_)), detail(message) {}

Instability::Instability(std::string check_, std::string where_, double time_, const std::string& detail)
    : std::runtime_error(instabilityMessage(check_, where_, time_, detail)),
      check(std::move(check_)), where(std::move(where_)), time(time_) {}

}  // namespace vibrobed::sim
