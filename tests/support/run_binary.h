// Running the built `vibrobed` binary from app tests: exit code and combined output, file reads,
// and scene files written into a folder under the temp directory.
#pragma once
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <sys/wait.h>
#include <unistd.h>

namespace vibrobed::test {

struct RunResult {
  int exitCode;
  std::string output;  // stdout and stderr
};

inline std::string readFile(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// `vibrobed ARGS`; `tag` names the log file (one per test binary and process)
inline RunResult runBinary(const std::string& args, const std::string& tag) {
  const std::filesystem::path log =
      std::filesystem::temp_directory_path() / ("vibrobed_" + tag + "_" + std::to_string(::getpid()) + ".log");
  const int status = std::system((std::string(VIBROBED_BINARY) + " " + args + " > '" + log.string() + "' 2>&1").c_str());
  return {WEXITSTATUS(status), readFile(log)};
}

// writes TEXT to temp/FOLDER/NAME and returns the path
inline std::filesystem::path writeScene(const std::string& folder, const std::string& name, const std::string& text) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / folder;
  std::filesystem::create_directories(dir);
  std::ofstream(dir / name) << text;
  return dir / name;
}

}  // namespace vibrobed::test
