// vibrobed entry point: dispatches to the subcommands registered in app/commands.h.
#include <cstdio>
#include <exception>

#include "app/commands.h"
#include "sim/errors.h"

int main(int argc, char** argv) {
  using namespace vibrobed;
  CLI::App root{"vibrobed: vertically vibrated granular beds with interstitial gas (DPM, soft-sphere DEM)"};
  root.require_subcommand(0, 1);
  int exitCode = 0;
  app::registerRunCommand(root, exitCode);
  app::registerScenesCommand(root, exitCode);
  app::registerBenchCommand(root, exitCode);
  app::registerPivCommand(root, exitCode);
  app::registerVerifyCommand(root, exitCode);
  app::registerGuiCommand(root, exitCode);  // and the GUI when no subcommand is given
  app::registerSweepCommand(root, exitCode);
  try {
    root.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return root.exit(e);
  } catch (const sim::SceneError& e) {
    std::fprintf(stderr, "vibrobed: scene error: %s\n", e.what());
    return 2;
  } catch (const sim::Instability& e) {
    std::fprintf(stderr, "vibrobed: %s\n", e.what());
    return 3;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "vibrobed: error: %s\n", e.what());
    return 1;
  }
  return exitCode;
}
