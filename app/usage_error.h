// A usage error found after CLI11 has parsed the options: options that do not go together
// (--movie without frames, --reanalyse with --resume) or a malformed option value (--vary).
// main.cpp ends the program with 64 (EX_USAGE of sysexits.h), as for CLI11's own usage errors.
#pragma once
#include <stdexcept>
#include <string>

namespace vibrobed::app {

struct UsageError : std::invalid_argument {
  explicit UsageError(const std::string& message) : std::invalid_argument(message) {}
};

}  // namespace vibrobed::app
