// Each CLI command lives in its own app/*.cpp and registers a CLI11 subcommand here.
#pragma once
#include <cmath>
#include <cstdlib>
#include <string>

#include <CLI/CLI.hpp>

#include "app/usage_error.h"

namespace vibrobed::app {

// Option checks with a readable message ("--fps: must be above 0, got -1"): CLI11 2.1's
// PositiveNumber and NonNegativeNumber print their range with the largest double in full.
inline CLI::Validator numberCheck(bool zeroAllowed) {
  return CLI::Validator(
      [zeroAllowed](std::string& text) -> std::string {
        char* end = nullptr;
        const double v = std::strtod(text.c_str(), &end);
        if (text.empty() || *end != '\0' || !std::isfinite(v)) return "expected a number, got " + text;
        if (zeroAllowed ? v < 0 : v <= 0) return std::string(zeroAllowed ? "must be 0 or more" : "must be above 0") + ", got " + text;
        return "";
      },
      zeroAllowed ? "NUMBER >= 0" : "NUMBER > 0");
}
inline CLI::Validator nonNegative() { return numberCheck(true); }
inline CLI::Validator positive() { return numberCheck(false); }

// Every register function adds one subcommand to `root`; its callback runs the command and
// sets `exitCode` (0 = success). Called from main.cpp in this order.
void registerRunCommand(CLI::App& root, int& exitCode);      // app/headless_run.cpp
void registerScenesCommand(CLI::App& root, int& exitCode);   // app/scenes_command.cpp
void registerBenchCommand(CLI::App& root, int& exitCode);    // app/bench.cpp
void registerPivCommand(CLI::App& root, int& exitCode);      // app/piv_run.cpp
void registerVerifyCommand(CLI::App& root, int& exitCode);   // app/verify.cpp
// `vibrobed gui [SCENE]`; also sets the root callback so `vibrobed` alone opens the GUI.
void registerGuiCommand(CLI::App& root, int& exitCode);      // app/gui_app.cpp
void registerSweepCommand(CLI::App& root, int& exitCode);    // app/sweep.cpp

}  // namespace vibrobed::app
