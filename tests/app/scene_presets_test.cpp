// The S5-S7 test presets (assets/scenes/*-small.toml, thesis ch. 3, 5, 6) through the built binary:
// each loads and runs as it is, and `vibrobed run` writes its analysis (app/scene_analysis.cpp),
// which `run --reanalyse` writes again from the run's checkpoint.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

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

// runs `vibrobed run PRESET --out DIR --quiet`, returns summary.json
std::string runPreset(const std::string& preset, const fs::path& out, const std::string& extra = "") {
  fs::remove_all(out);
  const std::string log = out.string() + ".log";
  const std::string cmd = std::string(VIBROBED_BINARY) + " run " + preset + " --quiet --threads 2 --out " + out.string() + " " + extra + " > " + log + " 2>&1";
  const int status = std::system(cmd.c_str());
  EXPECT_EQ(WEXITSTATUS(status), 0) << readFile(log);
  std::printf("%s", readFile(log).c_str());
  return readFile(out / "summary.json");
}

double number(const std::string& json, const std::string& key) {
  std::smatch m;
  if (!std::regex_search(json, m, std::regex("\"" + key + "\": (-?[0-9.eE+-]+)"))) return NAN;
  return std::stod(m[1]);
}

int csvRows(const fs::path& p) {
  std::ifstream in(p);
  std::string line;
  int n = -1;  // header
  while (std::getline(in, line))
    if (!line.empty() && line[0] != '#') ++n;
  return n;
}

fs::path outDir(const std::string& name) { return fs::temp_directory_path() / ("vibrobed_presets_" + std::to_string(::getpid())) / name; }

// `run PRESET --reanalyse` on OUT, a run of PRESET with checkpoints: summary.json (but for
// reanalysed_by) and the analysis FILES come out as the run wrote them (app/headless_run.cpp)
void expectReanalysisMatchesTheRun(const std::string& preset, const fs::path& out, const std::vector<std::string>& files) {
  const std::string summary = readFile(out / "summary.json");
  std::vector<std::string> texts;
  for (const std::string& f : files) {
    texts.push_back(readFile(out / f));
    fs::remove(out / f);
  }
  const std::string log = out.string() + ".reanalyse.log";
  const int status = std::system((std::string(VIBROBED_BINARY) + " run " + preset + " --quiet --threads 1 --out " + out.string() +
                                  " --reanalyse > " + log + " 2>&1").c_str());
  ASSERT_EQ(WEXITSTATUS(status), 0) << readFile(log);
  std::string again = readFile(out / "summary.json");
  const size_t mark = again.find(",\n  \"reanalysed_by\": ");
  ASSERT_NE(mark, std::string::npos) << again;
  again.erase(mark, again.find('\n', mark + 2) - mark);
  std::printf("%s --reanalyse: summary.json %s", preset.c_str(), again == summary ? "identical" : "DIFFERENT");
  EXPECT_EQ(again, summary);
  for (size_t k = 0; k < files.size(); ++k) {
    const std::string text = readFile(out / files[k]);
    std::printf(", %s %s", files[k].c_str(), text == texts[k] && !text.empty() ? "identical" : "DIFFERENT");
    EXPECT_FALSE(text.empty()) << files[k];
    EXPECT_EQ(text, texts[k]) << files[k];
  }
  std::printf("\n");
}

TEST(ScenePresets, ConvectionSmallGivesAConvectionStrength) {
  const fs::path out = outDir("convection");
  fs::create_directories(out.parent_path());
  const std::string s = runPreset("convection-small", out);
  ASSERT_NE(s.find("\"status\": \"completed\""), std::string::npos) << s;
  const double strength = number(s, "convection_strength"), p10 = number(s, "convection_vz_p10"), p90 = number(s, "convection_vz_p90");
  std::printf("convection-small: %g phase-locked fields, v_z 10 %% %.4g m/s, 90 %% %.4g m/s, strength %.4g m/s over %g windows\n",
              number(s, "field_samples"), p10, p90, strength, number(s, "field_windows"));
  const double error = number(s, "convection_strength_error");
  std::printf("convection-small: strength error (delete-half jackknife over 8 groups) %.3g m/s\n", error);
  EXPECT_TRUE(std::isfinite(strength));
  EXPECT_GT(strength, 0.0);
  EXPECT_GT(error, 0.0);
  EXPECT_LT(error, strength);
  EXPECT_LT(strength, 1.0);  // a bed at Gamma = 9.1 does not convect at metres per second
  EXPECT_GE(number(s, "field_samples"), 8);
  EXPECT_GT(number(s, "field_windows"), 4);
  EXPECT_GT(csvRows(out / "velocity_field.csv"), 4);
  EXPECT_GT(csvRows(out / "histogram_vz.csv"), 10);
}

TEST(ScenePresets, GasVibroSmallGivesAnRms) {
  const fs::path out = outDir("gas-vibro");
  fs::create_directories(out.parent_path());
  const std::string s = runPreset("gas-vibro-small", out, "--checkpoint-every 1");
  ASSERT_NE(s.find("\"status\": \"completed\""), std::string::npos) << s;
  const double rms = number(s, "field_rms"), flux = number(s, "flux_rms");
  const double noise = number(s, "field_rms_noise");
  std::printf("gas-vibro-small: %g sampled fields, RMS velocity %.4g m/s (halves %.4g, %.4g; sampling noise %.4g m/s), "
              "RMS flux %.4g m/s\n", number(s, "field_samples"), rms, number(s, "field_rms_first_half"),
              number(s, "field_rms_second_half"), noise, flux);
  EXPECT_TRUE(std::isfinite(rms));
  // ten samples of a bubbling bed: the split-half noise is of the order of the field itself
  EXPECT_GT(noise, 0.0);
  EXPECT_LT(noise, 2 * rms);
  EXPECT_GT(rms, 0.0);
  EXPECT_LT(flux, rms);  // the flux is eps_s v (table 5.3 < table 5.4)
  EXPECT_GE(number(s, "field_samples"), 9);
  EXPECT_GT(csvRows(out / "flux_field.csv"), 4);
  expectReanalysisMatchesTheRun("gas-vibro-small", out, {"velocity_field.csv", "flux_field.csv", "profile.csv"});
}

TEST(ScenePresets, ImpactSmallReportsATrajectory) {
  const fs::path out = outDir("impact");
  fs::create_directories(out.parent_path());
  const std::string s = runPreset("impact-small", out, "--checkpoint-every 1");
  ASSERT_NE(s.find("\"status\": \"completed\""), std::string::npos) << s;
  const int rows = csvRows(out / "trajectory.csv");
  std::printf("impact-small: %d trajectory rows, impact speed %.4g m/s, bed surface %.4g m, void up to %.4g m deep, z_c %.4g m, t_c %.4g s\n",
              rows, number(s, "impact_speed"), number(s, "bed_surface"), number(s, "void_depth_max"), number(s, "z_c"), number(s, "t_c"));
  EXPECT_GE(rows, 45);  // 1 ms rows over the 50 ms after the release
  EXPECT_NEAR(number(s, "impact_speed"), 2.0, 0.05);
  EXPECT_GT(number(s, "bed_surface"), 0.01);
  // the settling brought the deposited bed to rest before the release
  std::printf("impact-small: bed RMS velocity at the release %.3g m/s\n", number(s, "bed_rms_velocity_at_release"));
  EXPECT_NE(s.find("\"bed_at_rest_at_release\": true"), std::string::npos);
  EXPECT_GT(number(s, "void_depth_max"), 0.005);  // the sphere made a void
  // the intruder went into the bed and was slowed by it
  std::ifstream in(out / "trajectory.csv");
  std::string line, last;
  std::getline(in, line);
  while (std::getline(in, line)) last = line;
  double t, x, z, vx, vz;
  ASSERT_EQ(std::sscanf(last.c_str(), "%lf,%lf,%lf,%lf,%lf", &t, &x, &z, &vx, &vz), 5);
  EXPECT_LT(z, number(s, "bed_surface"));
  EXPECT_GT(vz, -2.0);
  expectReanalysisMatchesTheRun("impact-small", out, {"trajectory.csv"});
}

}  // namespace
