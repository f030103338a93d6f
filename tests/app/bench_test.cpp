// Tests app/bench*.cpp: `vibrobed bench --tiny` (every sub-benchmark at its smallest size) through
// the built binary writes each CSV with its columns and finite numbers, and each PNG plot; the
// robust physics of the tables holds (velocity Verlet converges with K_N, PIV windows get slower
// with their size, stiffer springs cost more steps).
#include <gtest/gtest.h>

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "render/image_io.h"
#include "support/temp_folders.h"

namespace vibrobed::app {
namespace {

namespace fs = std::filesystem;

struct Csv {
  std::vector<std::string> columns;
  std::vector<std::vector<std::string>> rows;
  double at(size_t row, const std::string& column) const {
    for (size_t c = 0; c < columns.size(); ++c)
      if (columns[c] == column) return std::stod(rows.at(row).at(c));
    ADD_FAILURE() << "no column " << column;
    return NAN;
  }
  // the row whose first cell is key (or any row when key is empty) and whose `column` equals value
  int find(const std::string& key, const std::string& column, double value) const {
    for (size_t r = 0; r < rows.size(); ++r)
      if ((key.empty() || rows[r][0] == key) && at(r, column) == value) return int(r);
    return -1;
  }
};

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream s(line);
  std::string cell;
  while (std::getline(s, cell, ',')) cells.push_back(cell);
  return cells;
}

Csv readCsv(const fs::path& path) {
  Csv csv;
  std::ifstream f(path);
  std::string line;
  if (std::getline(f, line)) csv.columns = split(line);
  while (std::getline(f, line))
    if (!line.empty()) csv.rows.push_back(split(line));
  return csv;
}

// every cell after the first (which may be a name) a finite number
void expectTable(const fs::path& dir, const std::string& name, const std::vector<std::string>& columns, bool keyColumn) {
  SCOPED_TRACE(name);
  const Csv csv = readCsv(dir / (name + ".csv"));
  EXPECT_EQ(csv.columns, columns);
  EXPECT_FALSE(csv.rows.empty());
  for (const auto& row : csv.rows) {
    ASSERT_EQ(row.size(), columns.size());
    for (size_t c = keyColumn ? 1 : 0; c < row.size(); ++c) {
      char* end = nullptr;
      const double v = std::strtod(row[c].c_str(), &end);
      EXPECT_TRUE(end && *end == 0 && std::isfinite(v)) << columns[c] << " = '" << row[c] << "'";
    }
  }
}

void expectPlot(const fs::path& dir, const std::string& name) {
  const fs::path png = dir / (name + ".png");
  ASSERT_TRUE(fs::exists(png)) << png;
  const sim::GreyImage image = render::readGreyImage(png.string());
  EXPECT_GE(image.width, 480);
  EXPECT_GE(image.height, 360);
  int dark = 0;  // axes, text and curves on white
  for (uint8_t p : image.pixels) dark += p < 128;
  EXPECT_GT(dark, 500) << png;
}

TEST(Bench, TinySuiteWritesTablesAndPlots) {
  const fs::path dir = fs::temp_directory_path() / ("vibrobed_bench_test_" + std::to_string(::getpid()));
  test::tempFolders().paths.push_back(dir);
  const auto t0 = std::chrono::steady_clock::now();
  const std::string command = std::string(VIBROBED_BINARY) + " bench --tiny --out " + dir.string() + " > " +
                              (dir.string() + ".log") + " 2>&1";
  fs::create_directories(dir);
  const int status = std::system(command.c_str());
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::ifstream log(dir.string() + ".log");
  std::stringstream text;
  text << log.rdbuf();
  std::printf("%s\nbench --tiny: %.1f s\n", text.str().c_str(), seconds);
  fs::remove(dir.string() + ".log");
  ASSERT_EQ(status, 0);

  expectTable(dir, "accuracy", {"scheme", "K_N", "e_n", "abs_error", "rms_error_onsets", "max_abs_error_onsets", "steps_in_contact",
                                "wall_s_per_impact"}, true);
  expectTable(dir, "stiffness", {"k_n", "dt_s", "particles", "particle_steps", "wall_s", "particle_steps_per_s",
                                 "cost_relative_to_kn20", "final_h_rel_mm", "mean_h_rel_last_third_mm",
                                 "rms_diff_vs_kn20_mm", "max_abs_diff_vs_kn20_mm"}, false);
  expectTable(dir, "stiffness_curves", {"t_s", "h_rel_kn20_mm", "h_rel_kn200_mm", "h_rel_kn2000_mm"}, false);
  expectTable(dir, "gas_g1", {"sweep", "DT_s", "cells", "cell_size_m", "uz_max_rel_error", "dpdz_max_rel_error",
                              "uz_fraction_within_2pc", "dpdz_fraction_within_2pc", "wall_s"}, true);
  expectTable(dir, "gas_p1", {"sweep", "DT_s", "cells_z", "cell_size_m", "max_rel_error", "faces_checked", "wall_s"}, true);
  expectTable(dir, "piv", {"seeding", "window_px", "image_px", "vectors", "rms_error_px", "outlier_fraction", "seconds",
                           "windows_per_s"}, true);
  expectTable(dir, "throughput_dem", {"case", "particles", "threads", "particle_steps", "seconds", "particle_steps_per_s"}, true);
  expectTable(dir, "throughput_gas", {"case", "cells", "gas_steps", "seconds", "cells_per_s"}, true);
  expectTable(dir, "throughput_frames", {"case", "particles", "width", "height", "frames", "seconds", "frames_per_s",
                                         "cpu_ms_per_frame"}, true);
  expectTable(dir, "throughput_scaling", {"particles", "threads", "particle_steps", "seconds", "particle_steps_per_s",
                                          "cpu_s", "particle_steps_per_cpu_s", "neighbors_per_particle", "neighbor_s",
                                          "contacts_s", "walls_s", "integrate_s", "relative_to_10k",
                                          "cpu_relative_to_10k"}, false);
  expectTable(dir, "skipping", {"comparison", "particles", "particle_steps", "fast_particle_steps_per_s",
                                "slow_particle_steps_per_s", "speedup", "fast_cpu_s", "slow_cpu_s", "cpu_speedup",
                                "fast_stage_s", "slow_stage_s", "stage_speedup"}, true);
  for (const char* plot : {"accuracy", "stiffness", "gas", "piv", "throughput", "skipping"}) expectPlot(dir, plot);

  // velocity Verlet converges: the worst onset at K_N = 50 beats K_N = 5 (C1 asks 1e-4 at 50)
  const Csv accuracy = readCsv(dir / "accuracy.csv");
  const int v5 = accuracy.find("verlet", "K_N", 5), v50 = accuracy.find("verlet", "K_N", 50);
  ASSERT_GE(v5, 0);
  ASSERT_GE(v50, 0);
  const double e5 = accuracy.at(v5, "max_abs_error_onsets"), e50 = accuracy.at(v50, "max_abs_error_onsets");
  std::printf("verlet |e - e_n|: %.3e at K_N = 5, %.3e at K_N = 50\n", e5, e50);
  EXPECT_LT(e50, e5);
  EXPECT_LT(accuracy.at(v50, "abs_error"), 1e-4);
  // contact duration in steps ~ K_N
  EXPECT_NEAR(accuracy.at(v50, "steps_in_contact"), 50, 1.5);
  // a stiffer spring needs more particle steps for the same simulated time (dt ~ 1/sqrt(k_n))
  const Csv stiffness = readCsv(dir / "stiffness.csv");
  ASSERT_EQ(stiffness.rows.size(), 3u);
  EXPECT_NEAR(stiffness.at(2, "particle_steps") / stiffness.at(0, "particle_steps"), 10, 1.5);
  EXPECT_EQ(stiffness.at(0, "rms_diff_vs_kn20_mm"), 0);
  // a PIV window of 16 px costs less than one of 32 px
  const Csv piv = readCsv(dir / "piv.csv");
  const int w16 = piv.find("small-2-3px", "window_px", 16), w32 = piv.find("small-2-3px", "window_px", 32);
  ASSERT_GE(w16, 0);
  ASSERT_GE(w32, 0);
  EXPECT_GT(piv.at(w16, "windows_per_s"), piv.at(w32, "windows_per_s"));
  // the G1 column keeps dp/dz within 2 % on most samples at DT = 2.5e-5 s
  const Csv g1 = readCsv(dir / "gas_g1.csv");
  const int g = g1.find("DT", "DT_s", 2.5e-5);
  ASSERT_GE(g, 0);
  EXPECT_GE(g1.at(g, "dpdz_fraction_within_2pc"), 0.9);
  const Csv skipping = readCsv(dir / "skipping.csv");
  EXPECT_EQ(skipping.rows.size(), 5u);
  EXPECT_LT(seconds, 60.0) << "the tiny bench should take seconds";
}

}  // namespace
}  // namespace vibrobed::app
