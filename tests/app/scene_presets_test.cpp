// The test presets (assets/scenes/*-small.toml, thesis ch. 3-6) through the built binary: each
// loads and runs as it is, and `vibrobed run` writes its analysis (app/run_analysis.cpp,
// app/scene_analysis.cpp), which `run --reanalyse` writes again from the run's checkpoint. S1-small
// against S2-small: the bronze rises in air, not in vacuum (thesis figs. 4.3, 4.7).
#include <gtest/gtest.h>

#include "support/run_binary.h"
#include "support/run_files.h"
#include "support/temp_folders.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <sys/wait.h>
#include <unistd.h>

namespace {

namespace fs = std::filesystem;

using vibrobed::test::readFile;
using vibrobed::test::Series;
using vibrobed::test::statsColumn;
using vibrobed::test::jsonNumber;
using vibrobed::test::jsonText;

// runs `vibrobed run PRESET --out DIR --quiet`, returns summary.json
std::string runPreset(const std::string& preset, const fs::path& out, const std::string& extra = "", int threads = 2) {
  fs::remove_all(out);
  const std::string log = out.string() + ".log";
  const std::string cmd = std::string(VIBROBED_BINARY) + " run " + preset + " --quiet --threads " + std::to_string(threads) +
                          " --out " + out.string() + " " + extra + " > " + log + " 2>&1";
  const int status = std::system(cmd.c_str());
  EXPECT_EQ(WEXITSTATUS(status), 0) << readFile(log);
  std::printf("%s", readFile(log).c_str());
  return readFile(out / "summary.json");
}

int csvRows(const fs::path& p) {
  std::ifstream in(p);
  std::string line;
  int n = -1;  // header
  while (std::getline(in, line))
    if (!line.empty() && line[0] != '#') ++n;
  return n;
}

// one folder per process (ctest runs each test as its own process), removed at exit when the tests passed
fs::path outDir(const std::string& name) {
  const fs::path root = fs::temp_directory_path() / ("vibrobed_presets_" + std::to_string(::getpid()));
  static const bool removedAtExit = (vibrobed::test::tempFolders().paths.push_back(root), true);
  (void)removedAtExit;
  return root / name;
}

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

// S1-small (air) and S2-small (vacuum) as they ship, 0.6 s each, with stats rows every 1/550 s (ten
// per plate cycle). At Gamma = 11 the bed bounces with period doubling: h_rel swings by ~1 mm between
// the two halves of its period, so the series is averaged over each period of the bed (two plate
// cycles, 20 rows). "Rising clearly above its noise": the rise from the first to the last three
// periods (0.11 s each) exceeds 3 times the period-to-period noise, rms(difference) / sqrt(2).
// Thesis fig. 4.3: 0 to ~3 mm within ~1 s in air; fig. 4.7: no segregation in vacuum.
struct Rise {
  double first = NAN, last = NAN, noise = NAN;
  int periods = 0;
};
Rise riseOverPeriods(const std::string& preset) {
  const fs::path out = outDir(preset);
  fs::create_directories(out.parent_path());
  const std::string s = runPreset(preset, out, "--set output.interval=0.0018181818181818", 1);
  EXPECT_EQ(jsonText(s, "status"), "completed") << s;
  EXPECT_EQ(jsonNumber(s, "frequency"), 55);
  const Series h = statsColumn(out, "h_rel");
  EXPECT_EQ(h.t.size(), 331u);  // t = 0 ... 0.6 s
  const int rows = 20;          // two plate cycles
  std::vector<double> periods;
  for (size_t i = 0; i + rows <= h.v.size(); i += rows) {
    double sum = 0;
    for (int k = 0; k < rows; ++k) sum += h.v[i + k];
    periods.push_back(sum / rows);
  }
  Rise r;
  r.periods = int(periods.size());
  if (r.periods < 8) return r;
  r.first = (periods[0] + periods[1] + periods[2]) / 3;
  r.last = (periods[r.periods - 1] + periods[r.periods - 2] + periods[r.periods - 3]) / 3;
  double sum = 0;
  for (int k = 1; k < r.periods; ++k) sum += (periods[k] - periods[k - 1]) * (periods[k] - periods[k - 1]);
  r.noise = std::sqrt(sum / (r.periods - 1) / 2);
  std::printf("%s: h_rel over %d bed periods (2/55 s): %.3f mm (first three) -> %.3f mm (last three): rise %+.3f mm, "
              "period-to-period noise %.3f mm (rise / noise %.1f); classification %s\n", preset.c_str(), r.periods,
              1e3 * r.first, 1e3 * r.last, 1e3 * (r.last - r.first), 1e3 * r.noise, (r.last - r.first) / r.noise,
              jsonText(s, "classification").c_str());
  return r;
}

TEST(ScenePresets, BronzeGlassSmallRisesAboveItsNoise) {
  const Rise r = riseOverPeriods("bronze-glass-small");
  ASSERT_GE(r.periods, 8);
  EXPECT_GT(r.noise, 0.0);
  EXPECT_GT(r.last - r.first, 3 * r.noise) << "in air the bronze rises";
}

TEST(ScenePresets, BronzeGlassVacuumSmallDoesNotRise) {
  const Rise r = riseOverPeriods("bronze-glass-vacuum-small");
  ASSERT_GE(r.periods, 8);
  EXPECT_GT(r.noise, 0.0);
  EXPECT_LT(r.last - r.first, 3 * r.noise) << "in vacuum the bronze does not rise";
}

// the other S1-S4 test presets load, run and write their analysis: S3-small (porous bottom and
// top) and S4-small (the sandwich system), 0.2 s of their 0.6 s (11 plate cycles; the whole 0.6 s
// took 52-61 s each, a fifth of the default suite's time for no other check)
void expectRunWithAnalysis(const std::string& preset) {
  const fs::path out = outDir(preset);
  fs::create_directories(out.parent_path());
  const std::string s = runPreset(preset, out, "--time 0.2", 1);
  ASSERT_EQ(jsonText(s, "status"), "completed") << s;
  const Series h = statsColumn(out, "h_rel"), gap = statsColumn(out, "bed_gap");
  ASSERT_FALSE(gap.v.empty());
  std::printf("%s: final h_rel %.3f mm, classification %s (intensity %.3g), largest gap %.1f um, %d profile rows, "
              "%d cycle rows\n", preset.c_str(), 1e3 * jsonNumber(s, "final_h_rel"), jsonText(s, "classification").c_str(),
              jsonNumber(s, "segregation_intensity"), 1e6 * *std::max_element(gap.v.begin(), gap.v.end()),
              csvRows(out / "profile.csv"), csvRows(out / "cycle.csv"));
  EXPECT_EQ(h.t.size(), 21u);  // the preset's own output interval, 0.01 s
  EXPECT_TRUE(std::isfinite(jsonNumber(s, "final_h_rel")));
  const std::string c = jsonText(s, "classification");
  EXPECT_TRUE(c == "top" || c == "middle" || c == "bottom" || c == "mixed") << c;
  EXPECT_GT(csvRows(out / "profile.csv"), 4);  // concentration against height per species
  EXPECT_GT(csvRows(out / "cycle.csv"), 4);    // packing fraction and gap over a cycle (thesis fig. 4.4)
}

TEST(ScenePresets, BronzeGlassPorousSmallRunsWithItsAnalysis) { expectRunWithAnalysis("bronze-glass-porous-small"); }

TEST(ScenePresets, SandwichSmallRunsWithItsAnalysis) { expectRunWithAnalysis("sandwich-small"); }

TEST(ScenePresets, ConvectionSmallGivesAConvectionStrength) {
  const fs::path out = outDir("convection");
  fs::create_directories(out.parent_path());
  const std::string s = runPreset("convection-small", out);
  ASSERT_NE(s.find("\"status\": \"completed\""), std::string::npos) << s;
  const double strength = jsonNumber(s, "convection_strength"), p10 = jsonNumber(s, "convection_vz_p10"), p90 = jsonNumber(s, "convection_vz_p90");
  std::printf("convection-small: %g phase-locked fields, v_z 10 %% %.4g m/s, 90 %% %.4g m/s, strength %.4g m/s over %g windows\n",
              jsonNumber(s, "field_samples"), p10, p90, strength, jsonNumber(s, "field_windows"));
  const double error = jsonNumber(s, "convection_strength_error");
  std::printf("convection-small: strength error (delete-half jackknife over 8 groups) %.3g m/s\n", error);
  EXPECT_TRUE(std::isfinite(strength));
  EXPECT_GT(strength, 0.0);
  EXPECT_GT(error, 0.0);
  EXPECT_LT(error, strength);
  EXPECT_LT(strength, 1.0);  // a bed at Gamma = 9.1 does not convect at metres per second
  EXPECT_GE(jsonNumber(s, "field_samples"), 8);
  EXPECT_GT(jsonNumber(s, "field_windows"), 4);
  EXPECT_GT(csvRows(out / "velocity_field.csv"), 4);
  EXPECT_GT(csvRows(out / "histogram_vz.csv"), 10);
}

TEST(ScenePresets, GasVibroSmallGivesAnRms) {
  const fs::path out = outDir("gas-vibro");
  fs::create_directories(out.parent_path());
  const std::string s = runPreset("gas-vibro-small", out, "--checkpoint-every 1");
  ASSERT_NE(s.find("\"status\": \"completed\""), std::string::npos) << s;
  const double rms = jsonNumber(s, "field_rms"), flux = jsonNumber(s, "flux_rms");
  const double noise = jsonNumber(s, "field_rms_noise");
  std::printf("gas-vibro-small: %g sampled fields, RMS velocity %.4g m/s (halves %.4g, %.4g; sampling noise %.4g m/s), "
              "RMS flux %.4g m/s\n", jsonNumber(s, "field_samples"), rms, jsonNumber(s, "field_rms_first_half"),
              jsonNumber(s, "field_rms_second_half"), noise, flux);
  EXPECT_TRUE(std::isfinite(rms));
  // ten samples of a bubbling bed: the split-half noise is of the order of the field itself
  EXPECT_GT(noise, 0.0);
  EXPECT_LT(noise, 2 * rms);
  EXPECT_GT(rms, 0.0);
  EXPECT_LT(flux, rms);  // the flux is eps_s v (table 5.3 < table 5.4)
  EXPECT_GE(jsonNumber(s, "field_samples"), 9);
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
              rows, jsonNumber(s, "impact_speed"), jsonNumber(s, "bed_surface"), jsonNumber(s, "void_depth_max"), jsonNumber(s, "z_c"), jsonNumber(s, "t_c"));
  EXPECT_GE(rows, 45);  // 1 ms rows over the 50 ms after the release
  EXPECT_NEAR(jsonNumber(s, "impact_speed"), 2.0, 0.05);
  EXPECT_GT(jsonNumber(s, "bed_surface"), 0.01);
  // the settling brought the deposited bed to rest before the release
  std::printf("impact-small: bed RMS velocity at the release %.3g m/s\n", jsonNumber(s, "bed_rms_velocity_at_release"));
  EXPECT_NE(s.find("\"bed_at_rest_at_release\": true"), std::string::npos);
  EXPECT_GT(jsonNumber(s, "void_depth_max"), 0.005);  // the sphere made a void
  // the intruder went into the bed and was slowed by it
  std::ifstream in(out / "trajectory.csv");
  std::string line, last;
  std::getline(in, line);
  while (std::getline(in, line)) last = line;
  double t, x, z, vx, vz;
  ASSERT_EQ(std::sscanf(last.c_str(), "%lf,%lf,%lf,%lf,%lf", &t, &x, &z, &vx, &vz), 5);
  EXPECT_LT(z, jsonNumber(s, "bed_surface"));
  EXPECT_GT(vz, -2.0);
  expectReanalysisMatchesTheRun("impact-small", out, {"trajectory.csv"});
}

}  // namespace
