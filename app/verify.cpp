// `vibrobed verify [NAME|all] [--frame box|lab] [--out DIR]`: the gas and coupling verification cases
// of VALIDATION.md §2-3 (thesis appendix B) at the thesis sizes; one verdict line per case, a CSV each.
// --frame lab runs them with the grid fixed in the lab and the plates moving through it (§2.3).
#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "app/commands.h"
#include "render/canvas.h"
#include "sim/verification/gas_cases.h"

namespace vibrobed::app {

namespace {

void writeCsv(const std::filesystem::path& dir, const sim::CaseResult& r) {
  std::filesystem::create_directories(dir);
  std::ofstream out(dir / (r.name + ".csv"));
  out << r.csvHeader << "\n";
  for (const auto& row : r.csvRows) out << row << "\n";
}

// thesis fig. 2.9: lab-frame u_z (top panel) and dp/dz (bottom panel) over two periods, analytic
// as black lines, simulated as crosses (u_z centre face red; dp/dz lower blue, centre red, upper green)
void writeColumnPlot(const std::filesystem::path& file, const sim::CaseResult& r) {
  std::vector<std::array<double, 7>> rows;
  for (const auto& line : r.csvRows) {
    std::array<double, 7> v{};
    if (std::sscanf(line.c_str(), "%lf,%lf,%lf,%lf,%lf,%lf,%lf", &v[0], &v[1], &v[2], &v[3], &v[4], &v[5], &v[6]) == 7)
      rows.push_back(v);
  }
  if (rows.size() < 2) return;
  const int W = 900, H = 640, margin = 40, panel = (H - 3 * margin) / 2;
  render::Canvas canvas(W, H, {255, 255, 255});
  const double t0 = rows.front()[0], t1 = rows.back()[0];
  auto drawPanel = [&](int top, const std::vector<int>& columns, const std::vector<render::Rgb>& colours) {
    double lo = 1e300, hi = -1e300;
    for (const auto& v : rows)
      for (int c : columns) lo = std::min(lo, v[c]), hi = std::max(hi, v[c]);
    const double pad = 0.05 * (hi - lo + 1e-30);
    lo -= pad, hi += pad;
    auto X = [&](double t) { return margin + (W - 2 * margin) * (t - t0) / (t1 - t0); };
    auto Y = [&](double y) { return top + panel * (hi - y) / (hi - lo); };
    const render::Rgb axis{120, 120, 120};
    canvas.drawLine(margin, top, margin, top + panel, axis);
    canvas.drawLine(margin, top + panel, W - margin, top + panel, axis);
    if (lo < 0 && hi > 0) canvas.drawLine(margin, Y(0), W - margin, Y(0), {200, 200, 200});
    // the analytic curve (first column) as a line, the simulated ones as crosses
    for (size_t i = 1; i < rows.size(); ++i)
      canvas.drawLine(X(rows[i - 1][0]), Y(rows[i - 1][columns[0]]), X(rows[i][0]), Y(rows[i][columns[0]]), {0, 0, 0});
    const size_t every = std::max<size_t>(1, rows.size() / 60);
    for (size_t k = 1; k < columns.size(); ++k)
      for (size_t i = (k * every) / columns.size(); i < rows.size(); i += every)
        canvas.drawCross(X(rows[i][0]), Y(rows[i][columns[k]]), 3, colours[k - 1]);
  };
  drawPanel(margin, {1, 2}, {{220, 60, 40}});
  drawPanel(2 * margin + panel, {3, 4, 5, 6}, {{40, 90, 220}, {220, 60, 40}, {40, 160, 60}});
  render::writeRgbPng(file.string(), canvas.image());
}

}  // namespace

void registerVerifyCommand(CLI::App& root, int& exitCode) {
  auto* cmd = root.add_subcommand("verify", "run the gas verification cases G1-G4, P1-P4 (VALIDATION.md)");
  auto name = std::make_shared<std::string>("all");
  auto outDir = std::make_shared<std::string>("verify-out");
  auto frame = std::make_shared<std::string>("box");
  cmd->add_option("name", *name, "case: G1 G2 G3 G4 P1 P2 P3 P4 or all")->capture_default_str();
  cmd->add_option("--frame", *frame, "box: grid fixed to the vibrating box; lab: fixed grid, moving plates (no P3)")
      ->check(CLI::IsMember({"box", "lab"}))
      ->capture_default_str();
  cmd->add_option("--out", *outDir, "directory for the CSV files")->capture_default_str();
  cmd->callback([name, outDir, frame, &exitCode]() {
    const bool lab = *frame == "lab";
    std::vector<std::string> names = *name == "all" ? sim::verifyCaseNames(lab) : std::vector<std::string>{*name};
    bool allPass = true;
    for (const std::string& n : names) {
      const auto results = sim::runVerifyCase(n, lab);
      if (results.empty()) {
        if (lab && n == "P3")
          std::fprintf(stderr, "vibrobed verify: P3 has no lab-frame version (its box does not vibrate; --frame box)\n");
        else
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
        if (r.name == "G1") writeColumnPlot(std::filesystem::path(*outDir) / "G1.png", r);
        allPass = allPass && r.pass;
      }
    }
    std::printf("    CSV files (and G1.png: u_z and dp/dz, analytic lines, simulated crosses) in %s\n", outDir->c_str());
    exitCode = allPass ? 0 : 1;
  });
}

}  // namespace vibrobed::app
