// Tests app/run_analysis.cpp through the built binary: `vibrobed run` writes profile.csv,
// cycle.csv (phase-binned over cycles) and the classification in summary.json.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <sys/wait.h>
#include <unistd.h>

namespace {

namespace fs = std::filesystem;

std::string readFile(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::vector<std::string> splitLines(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  for (std::string line; std::getline(ss, line);) out.push_back(line);
  return out;
}

// 300 particles shaken for 4 cycles at 100 Hz, Gamma = 3
const char* kScene = R"(
[scene]
name = "analysis-tiny"
[box]
size = [0.88e-3, 0.55e-3, 4e-3]
[[species]]
name = "bronze"
density = 8900
radius = 55e-6
count = 75
[[species]]
name = "glass"
density = 2525
radius = 55e-6
count = 225
[vibration]
frequency = 100
gamma = 3
[time]
end = 0.04
[output]
interval = 0.01
)";

TEST(RunAnalysis, ProfileCycleAndClassification) {
  const fs::path dir = fs::temp_directory_path() / ("vibrobed_run_analysis_test_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::ofstream(dir / "scene.toml") << kScene;
  const fs::path out = dir / "out";
  const std::string cmd = std::string(VIBROBED_BINARY) + " run " + (dir / "scene.toml").string() + " --quiet --out " +
                          out.string() + " > " + (dir / "log.txt").string() + " 2>&1";
  const int status = std::system(cmd.c_str());
  ASSERT_EQ(WEXITSTATUS(status), 0) << readFile(dir / "log.txt");

  const std::vector<std::string> profile = splitLines(readFile(out / "profile.csv"));
  ASSERT_EQ(profile.size(), 21u);  // header + 20 height bins
  EXPECT_EQ(profile[0], "z_low,z_high,solids_fraction,volume_bronze,volume_glass,fraction_bronze,fraction_glass");

  const std::vector<std::string> cycle = splitLines(readFile(out / "cycle.csv"));
  ASSERT_EQ(cycle.size(), 21u);  // header + 20 phase bins
  EXPECT_EQ(cycle[0], "phase,plate_z,gap,packing_fraction,h_rel,samples");
  for (size_t k = 1; k < cycle.size(); ++k) {
    // 3 cycles after the first, 4 samples per bin and cycle
    const std::string samples = cycle[k].substr(cycle[k].rfind(',') + 1);
    EXPECT_GE(std::stoi(samples), 10) << cycle[k];
    std::stringstream row(cycle[k]);
    std::string phase, plate, gap, phi;
    std::getline(row, phase, ','), std::getline(row, plate, ','), std::getline(row, gap, ','), std::getline(row, phi, ',');
    EXPECT_GT(std::stod(phi), 0.2) << cycle[k];
    EXPECT_LT(std::stod(phi), 0.75) << cycle[k];
    EXPECT_GE(std::stod(gap), 0.0);
  }
  const std::string summary = readFile(out / "summary.json");
  EXPECT_NE(summary.find("\"classification\": \""), std::string::npos);
  EXPECT_NE(summary.find("\"final_h_rel\""), std::string::npos);
  EXPECT_NE(summary.find("\"gamma\": 3"), std::string::npos);
}

}  // namespace
