// Tests app/piv_output.cpp through `vibrobed run SCENE --piv`: the output files, V3 (VALIDATION.md
// §5: image-based vs particle-average front-layer field in the bed interior) on a small pseudo-2D
// bed of glass spheres with rough side walls, and a clear error for a run too short for the cycles.
#include <gtest/gtest.h>

#include "support/temp_folders.h"
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

// thesis ch. 3 base case, reduced: d = 2.5 mm glass, k_n = 20000 N/m, 30 Hz, Gamma = 9, glued side walls
const char* kBed = R"([scene]
name = "piv-bed"
seed = 3
[box]
size = [40e-3, 7.5e-3, 60e-3]
[box.rough_walls]
faces = ["x-", "x+"]
[[species]]
name = "red"
density = 2525
radius = 1.25e-3
count = 600
color = [0.85, 0.3, 0.25]
[contact]
normal_stiffness = 20000
restitution_normal = 0.97
restitution_tangential = 0.33
friction = 0.1
[vibration]
frequency = 30
gamma = 9
[packing]
settle_time = 0.15
[output]
interval = 0.05
)";

using vibrobed::test::tempFolders;

fs::path freshDir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("vibrobed_piv_output_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  tempFolders().paths.push_back(dir);
  std::ofstream(dir / "bed.toml") << kBed;
  return dir;
}

std::string slurp(const fs::path& p) {
  std::stringstream s;
  s << std::ifstream(p).rdbuf();
  return s.str();
}

double jsonNumber(const std::string& json, const std::string& key) {
  const size_t at = json.find("\"" + key + "\":");
  if (at == std::string::npos) return -1;
  return std::atof(json.c_str() + at + key.size() + 3);
}

// runs the bed with --piv; returns the exit code and fills the piv summary
int runBed(const fs::path& dir, double time, int cycles, std::string& summary, double& wall) {
  const std::string command = std::string(VIBROBED_BINARY) + " run '" + (dir / "bed.toml").string() +
                              "' --time " + std::to_string(time) + " --threads 1 --quiet --piv --piv-cycles " +
                              std::to_string(cycles) + " --piv-phase 180 --out '" + dir.string() + "' > '" +
                              (dir / "log.txt").string() + "' 2>&1";
  const auto start = std::chrono::steady_clock::now();
  const int code = std::system(command.c_str());
  wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  summary = slurp(dir / "piv" / "summary.json");
  return code;
}

void printV3(const char* name, const std::string& s, double wall) {
  std::printf("%s: %g pairs, %g interior windows: RMS front-layer particle field %.4g m/s, PIV %.4g m/s, "
              "RMS difference %.4g m/s = %.1f %% (its split-half sampling noise %.1f %%; %.1f %% without the PIV validity "
              "criterion); against the visible "
              "particles %.1f %%, visible vs front layer %.1f %%; outliers %.1f %%; PIV %.0f windows/s; run %.1f s\n",
              name, jsonNumber(s, "pairs"), jsonNumber(s, "interior_windows"), jsonNumber(s, "rms_particle_front"),
              jsonNumber(s, "rms_piv"), jsonNumber(s, "rms_difference"), 100 * jsonNumber(s, "rms_difference_relative"),
              100 * jsonNumber(s, "rms_difference_noise_relative"),
              100 * jsonNumber(s, "rms_difference_relative_without_validity"),
              100 * jsonNumber(s, "rms_difference_visible_relative"), 100 * jsonNumber(s, "rms_visible_minus_front_relative"),
              100 * jsonNumber(s, "outlier_fraction"),
              jsonNumber(s, "piv_windows_per_s"), wall);
}

TEST(PivOutputTest, RunWritesImagesFieldsHistogramsAndAReducedV3) {
  const fs::path dir = freshDir("reduced");
  std::string summary;
  double wall = 0;
  ASSERT_EQ(runBed(dir, 1.0, 10, summary, wall), 0) << slurp(dir / "log.txt");
  const fs::path piv = dir / "piv";
  for (const char* f : {"piv_field.csv", "particle_front.csv", "particle_depth.csv", "particle_visible.csv", "solids_flux.csv",
                        "difference.csv", "histogram_vx_piv.csv", "histogram_vz_piv.csv",
                        "histogram_vx_particle_front.csv", "histogram_vz_particle_front.csv", "profiles_piv.csv",
                        "profiles_particle_front.csv", "vectors_last_pair.png", "correlation_mosaic_last_pair.png",
                        "images/image_00000.png", "images/image_00010.png"})
    EXPECT_TRUE(fs::exists(piv / f)) << f;
  EXPECT_FALSE(fs::exists(piv / "images" / "image_00011.png"));
  EXPECT_EQ(slurp(piv / "piv_field.csv").rfind("px,py,x,z,vx,vz,weight,valid\n", 0), 0u);
  EXPECT_EQ(jsonNumber(summary, "pairs"), 10);
  printV3("V3 reduced (10 cycles)", summary, wall);
  EXPECT_GT(jsonNumber(summary, "interior_windows"), 10);
  EXPECT_GT(jsonNumber(summary, "rms_particle_front"), 0);
  // the halves of 10 pairs differ: a noise figure, positive and below the RMS of the field itself
  EXPECT_GT(jsonNumber(summary, "rms_difference_noise"), 0);
  EXPECT_GT(jsonNumber(summary, "rms_particle_front_noise"), 0);
  EXPECT_LT(jsonNumber(summary, "rms_particle_front_noise"), jsonNumber(summary, "rms_particle_front"));
  // the full V3 target (10 %) is PivLong's; ten cycles leave PIV noise at the bed top
  EXPECT_LT(jsonNumber(summary, "rms_difference_relative"), 0.5);
}

TEST(PivOutputTest, RunTooShortForTheCyclesIsAClearError) {
  const fs::path dir = freshDir("short");
  std::string summary;
  double wall = 0;
  EXPECT_NE(runBed(dir, 0.1, 10, summary, wall), 0);
  EXPECT_NE(slurp(dir / "log.txt").find("--piv-cycles 10 needs the run to last"), std::string::npos)
      << slurp(dir / "log.txt");
}

// 3000 cycles (about 10 min on one thread). Each cycle of this bed rearranges the packing by
// 0.7-0.9 px per window against 0.07 px of mean flow, so the split-half sampling noise of the
// difference is 17-19 % of the RMS velocity at 100 cycles and 11-14 % at 1000, above the target
// either way; at 3000 it is 7.5 % (docs/validation.md, sessions 13-14)
TEST(PivLong, V3ImageFieldMatchesTheFrontLayerParticleField) {
  const fs::path dir = freshDir("long");
  std::string summary;
  double wall = 0;
  ASSERT_EQ(runBed(dir, 101.0, 3000, summary, wall), 0) << slurp(dir / "log.txt");
  printV3("V3 (3000 cycles)", summary, wall);
  EXPECT_LE(jsonNumber(summary, "rms_difference_relative"), 0.10);
  // a difference at its noise is not resolved: the noise must be below the target too
  EXPECT_LT(jsonNumber(summary, "rms_difference_noise_relative"), 0.10);
}

}  // namespace
