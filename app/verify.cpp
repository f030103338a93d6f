// `vibrobed verify [NAME|all] [--out DIR]`: the gas and coupling verification cases of
// VALIDATION.md §2-3 (thesis appendix B) at the thesis sizes; one verdict line per case, a CSV each.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "app/commands.h"
#include "sim/verification/gas_cases.h"

namespace vibrobed::app {

namespace {

void writeCsv(const std::filesystem::path& dir, const sim::CaseResult& r) {
  std::filesystem::create_directories(dir);
  std::ofstream out(dir / (r.name + ".csv"));
  out << r.csvHeader << "\n";
  for (const auto& row : r.csvRows) out << row << "\n";
}

}  // namespace

void registerVerifyCommand(CLI::App& root, int& exitCode) {
  auto* cmd = root.add_subcommand("verify", "run the gas verification cases G1-G4, P1-P4 (VALIDATION.md)");
  auto name = std::make_shared<std::string>("all");
  auto outDir = std::make_shared<std::string>("verify-out");
  cmd->add_option("name", *name, "case: G1 G2 G3 G4 P1 P2 P3 P4 or all")->capture_default_str();
  cmd->add_option("--out", *outDir, "directory for the CSV files")->capture_default_str();
  cmd->callback([name, outDir, &exitCode]() {
    std::vector<std::string> names = *name == "all" ? sim::verifyCaseNames() : std::vector<std::string>{*name};
    bool allPass = true;
    for (const std::string& n : names) {
      const auto results = sim::runVerifyCase(n);
      if (results.empty()) {
        std::fprintf(stderr, "vibrobed verify: unknown case '%s' (G1 G2 G3 G4 P1 P2 P3 P4 all)\n", n.c_str());
        exitCode = 2;
        return;
      }
      for (const sim::CaseResult& r : results) {
        std::printf("%s %s measured=%s target=%s\n", r.name.c_str(), r.pass ? "PASS" : "FAIL", r.measured.c_str(),
                    r.target.c_str());
        for (const auto& d : r.details) std::printf("    %s\n", d.c_str());
        std::fflush(stdout);
        writeCsv(*outDir, r);
        allPass = allPass && r.pass;
      }
    }
    std::printf("    CSV files in %s (G1 PNG plot not written: no image writer on main yet)\n", outDir->c_str());
    exitCode = allPass ? 0 : 1;
  });
}

}  // namespace vibrobed::app
