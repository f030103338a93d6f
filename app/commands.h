// Each CLI command lives in its own app/*.cpp and registers a CLI11 subcommand here.
#pragma once
#include <CLI/CLI.hpp>

namespace vibrobed::app {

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
