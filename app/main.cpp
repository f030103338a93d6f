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
    // --help and --version end with 0; a usage error (unknown option, bad value) with 64, EX_USAGE
    // of sysexits.h, apart from the scene errors (2) and the unstable runs (3)
    return root.exit(e) == 0 ? 0 : 64;
  } catch (const app::UsageError& e) {
    std::fprintf(stderr, "vibrobed: usage: %s\n", e.what());
    return 64;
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
