// Label `long` (docs/validation.md): the ch. 4 segregation (S1-S3 and the S4 sandwich at thesis size,
// S4 without friction reduced), the S5 trend of ch. 3 at thesis size and the S6-S7 trends of ch. 5
// and 6 at reduced size (S6 at a third of the thesis's width and beads, S7 in half its width with
// its bed height), every point of a series a child `vibrobed run` (one thread unless the
// point says otherwise), the one-thread points of a series at once and a point of more threads alone.
// Outputs stay in <build>/tests/long_runs/ (frames included) for docs/validation.md.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "support/run_binary.h"
#include "support/run_files.h"

namespace {

namespace fs = std::filesystem;

using vibrobed::test::readFile;
using vibrobed::test::jsonNumber;

struct Point {
  std::string label, args;
  std::string preset = "";  // when set, instead of the series' preset
  int threads = 1;
};

// VIBROBED_LONG_RESUME=1: a series stopped part-way (a ctest timeout, a machine's session ending)
// goes on where it stopped. A point whose folder holds a completed run of the same command line is
// kept, and one with a checkpoint of it resumes from there, which writes bit for bit what the
// never-stopped run writes (tests/app/checkpoint_run_test.cpp); the test says which. Without it
// every point starts over.
bool resumeLongRuns() {
  const char* e = std::getenv("VIBROBED_LONG_RESUME");
  return e && std::string(e) == "1";
}

// runs the points (nice, one thread each unless a point says otherwise): the one-thread points all
// at once, then each point of more threads alone. Beside another run on the 2 cores, the threads of
// one run wait for each other at every parallel step: in session 18 the 2-thread S4 reference ran
// about 4.5 times slower beside the one-thread S4-small run than alone. Every point writes a
// checkpoint each `checkpointEvery` simulated seconds (see resumeLongRuns). Returns their
// summary.json texts.
std::vector<std::string> runSeries(const std::string& series, const std::string& preset, const std::string& common,
                                   const std::vector<Point>& points, double checkpointEvery) {
  const fs::path root = fs::current_path() / "long_runs" / series;
  fs::create_directories(root);
  auto command = [&](const Point& p) -> std::string {
    const fs::path dir = root / p.label, commandFile = root / (p.label + ".command");
    const std::string run = std::string(VIBROBED_BINARY) + " run " + (p.preset.empty() ? preset : p.preset) +
                            " --quiet --threads " + std::to_string(p.threads) + " --out " + dir.string() + " " + common +
                            " " + p.args + " --checkpoint-every " + std::to_string(checkpointEvery);
    const std::string log = (root / (p.label + ".log")).string();
    if (resumeLongRuns() && readFile(commandFile) == run) {
      if (readFile(dir / "summary.json").find("\"status\": \"completed\"") != std::string::npos) {
        std::printf("%s: kept, completed earlier (VIBROBED_LONG_RESUME=1)\n", p.label.c_str());
        return "";
      }
      if (fs::exists(dir / "checkpoint.bin")) {
        std::printf("%s: resumes from its checkpoint (VIBROBED_LONG_RESUME=1)\n", p.label.c_str());
        return " nice " + run + " --resume >> " + log + " 2>&1";
      }
    }
    fs::remove_all(dir);
    std::ofstream(commandFile) << run;
    return " nice " + run + " > " + log + " 2>&1";
  };
  std::string script = "(";
  for (const Point& p : points)
    if (p.threads == 1)
      if (const std::string c = command(p); !c.empty()) script += c + " &";
  script += " wait)";
  for (const Point& p : points)
    if (p.threads > 1)
      if (const std::string c = command(p); !c.empty()) script += ";" + c;
  std::printf("%s\n", script.c_str());
  EXPECT_EQ(std::system(script.c_str()), 0);
  std::vector<std::string> out;
  for (const Point& p : points) {
    out.push_back(readFile(root / p.label / "summary.json"));
    EXPECT_NE(out.back().find("\"status\": \"completed\""), std::string::npos) << p.label << ": " << readFile(root / (p.label + ".log"));
  }
  return out;
}

// mean of column `name` of DIR/stats.csv over rows with t0 <= t <= t1
double statsMean(const fs::path& dir, const std::string& name, double t0, double t1) {
  return vibrobed::test::meanOver(vibrobed::test::statsColumn(dir, name), t0, t1);
}

std::string classification(const std::string& json) {
  const std::string c = vibrobed::test::jsonText(json, "classification");
  return c.empty() ? "none" : c;
}

// S1 (thesis fig. 4.3), S2 (vacuum, fig. 4.7) and S3 (porous bottom and top; porous bottom only,
// §4.6.1) at thesis size: 30,000 particles in the 8.25 mm box, 1.2 s each after the presets' 0.05 s
// settling (each about half an hour on one quiet core; the four at once)
TEST(ScenePresetsLong, BronzeRisesInAirNotInVacuumNorBetweenTwoPorousWalls) {
  const std::vector<Point> runs = {{"s1", "", "bronze-glass"},
                                   {"s2", "", "bronze-glass-vacuum"},
                                   {"s3_both", "", "bronze-glass-porous"},
                                   {"s3_bottom", "--set gas.boundary.top='\"wall\"'", "bronze-glass-porous"}};
  const std::vector<std::string> s = runSeries("segregation", "", "--time 1.2 --frames 4", runs, 0.1);
  const fs::path root = fs::current_path() / "long_runs" / "segregation";
  std::vector<double> h1, hEnd;
  for (size_t k = 0; k < runs.size(); ++k) {
    h1.push_back(statsMean(root / runs[k].label, "h_rel", 0.9, 1.1));
    hEnd.push_back(statsMean(root / runs[k].label, "h_rel", 1.0, 1.2));
    std::printf("%s %s: h_rel %.3g mm (0.9-1.1 s), %.3g mm (1.0-1.2 s), final %.3g mm, classification %s\n",
                runs[k].preset.c_str(), runs[k].args.c_str(), 1e3 * h1[k], 1e3 * hEnd[k],
                1e3 * jsonNumber(s[k], "final_h_rel"), classification(s[k]).c_str());
  }
  // S1: h_rel from 0 to ~3 mm within ~1 s (thesis fig. 4.3)
  EXPECT_GT(h1[0], 2e-3);
  EXPECT_LT(h1[0], 4e-3);
  EXPECT_EQ(classification(s[0]), "top");
  // S2 and S3 with both walls porous: no segregation
  EXPECT_LT(std::abs(hEnd[1]), 0.5e-3);
  EXPECT_EQ(classification(s[1]), "mixed");
  EXPECT_LT(std::abs(hEnd[2]), 0.5e-3);
  EXPECT_EQ(classification(s[2]), "mixed");
  // S3 with the bottom porous only: segregation still occurs
  EXPECT_GT(hEnd[3], 1e-3);
  EXPECT_EQ(classification(s[3]), "top");
}

// S4 (thesis §4.6.2, table 4.2). The reference (mu_pp = mu_pw = 0.1) at thesis size (30,000 particles
// in the 8.25 mm box) to 10.17 s on two threads, about 2 h 10 min on a quiet 2-core machine (then the
// -small point on one thread, ~20 min): the
// sandwich forms by ~10 s (thesis fig. 4.6); the -small size does not get there in 12 s
// (docs/validation.md). Without friction (mu_pp = mu_pw = 0) at the -small size, 12 s: bronze at
// the bottom (thesis fig. 4.9), as also at the full bed height in the narrow box and at thesis size
// (by hand, sessions 15-16: `bottom` at 10.17 s, about 5 h, too long to add here).
TEST(ScenePresetsLong, SandwichFormsAndBronzeSinksWithoutParticleFriction) {
  const std::vector<std::string> s =
      runSeries("sandwich", "", "--frames 4",
                {{"reference", "--time 10.17", "sandwich", 2}, {"mu_pp_0_small", "--time 12 --set contact.friction=0", "sandwich-small"}},
                0.25);
  const fs::path root = fs::current_path() / "long_runs" / "sandwich";
  std::printf("S4 full size, reference: h_rel %.3g mm (9.5-10.17 s)\n", 1e3 * statsMean(root / "reference", "h_rel", 9.5, 10.17));
  std::printf("S4-small, mu = 0: h_rel %.3g mm (11-12 s)\n", 1e3 * statsMean(root / "mu_pp_0_small", "h_rel", 11, 12));
  for (const std::string& j : s)
    std::printf("  classification %s, intensity %.3g, glass share above %.3g, below %.3g\n", classification(j).c_str(),
                jsonNumber(j, "segregation_intensity"), jsonNumber(j, "light_share_above"), jsonNumber(j, "light_share_below"));
  EXPECT_EQ(classification(s[0]), "middle");
  EXPECT_EQ(classification(s[1]), "bottom");
}

// S5 at thesis size (15,000 + 5,000 beads, 145 mm between the glued-bead walls, a bed ~15 cm high),
// 2 s start-up and 100 cycles averaged per frequency (the thesis: 400), one thread each; 15-36 min
// per point by hand, two runs sharing the 2 cores (docs/validation.md)
TEST(ScenePresetsLong, ConvectionStrengthFallsWithFrequency) {
  const std::vector<double> f = {20, 30, 40, 50};
  const char* const end[] = {"7", "5.3333", "4.5", "4"};  // 2 s + 100 / f
  std::vector<Point> points;
  for (size_t k = 0; k < f.size(); ++k)
    points.push_back({"f" + std::to_string(int(f[k])),
                      "--set vibration.frequency=" + std::to_string(int(f[k])) + " --time " + end[k]});
  const std::vector<std::string> s = runSeries("convection", "convection", "--frames 3", points, 0.5);
  const double thesis[] = {80e-3, 26e-3, 15e-3, 4.5e-3};  // table 3.1 (experiments): 90 % - 10 %
  std::vector<double> strength;
  for (size_t k = 0; k < f.size(); ++k) {
    strength.push_back(jsonNumber(s[k], "convection_strength"));
    std::printf("S5 %g Hz, Gamma 9.1: v_z 10 %% %.4g, 90 %% %.4g m/s, range %.4g +- %.2g m/s (thesis table 3.1: %.3g m/s), "
                "%g fields, %g windows\n",
                f[k], jsonNumber(s[k], "convection_vz_p10"), jsonNumber(s[k], "convection_vz_p90"), strength[k],
                jsonNumber(s[k], "convection_strength_error"), thesis[k], jsonNumber(s[k], "field_samples"), jsonNumber(s[k], "field_windows"));
  }
  for (size_t k = 1; k < f.size(); ++k) EXPECT_LT(strength[k], strength[k - 1]) << f[k] << " Hz vs " << f[k - 1] << " Hz";
}

// S6 in 53 mm width with 19,500 beads (a third of the thesis's 150 mm and 156,000 beads; the bed's
// top at 7.1 cm at t = 0), 9 s with the last 8 s averaged at 25 Hz (200 fields; thesis: 16 s, 400
// fields), one thread per point; 59-79 min of wall time per point by hand with two to four runs
// sharing the 2 cores; under ctest (session 19) 2 h 32 min with the four at once (docs/validation.md). The box is 20 cm high: when the gas starts, the
// bed rises as a plug to 13 cm before it breaks up; under a lid at 10.6 cm (twice the bed height,
// as in the thesis) the plug stayed pinned there without vibration, held up by the gas at 1.5 u_mf.
// By hand in this box (session 12): 0.0852 / 0.0967 / 0.0999 / 0.1015 m/s, rising. The jackknife
// errors of session 16 (field_rms_error 0.0088 / - / 0.0054 / 0.0043 m/s) resolve the rise from
// Gamma = 0 only at 1.4-1.7 errors. The steps between the vibrated points are within one error, so
// a rerun may reorder them.
TEST(ScenePresetsLong, GasVibroRmsGrowsWithGamma) {
  const std::string common =
      "--set 'box.size=[0.053,0.00609,0.2]' --set species[0].count=19500 --set 'gas.cells=[18,1,49]' "
      "--set time.end=9 --set analysis.field_start=1 --set analysis.field_z_max=0.067 --frames 3";
  const std::vector<double> gamma = {0, 0.5, 1, 2};
  std::vector<Point> points;
  for (double g : gamma) points.push_back({"gamma" + std::to_string(g).substr(0, 3), "--set vibration.gamma=" + std::to_string(g)});
  const std::vector<std::string> s = runSeries("gas_vibro", "gas-vibro", common, points, 0.5);
  const double thesis[] = {0.160, 0.169, 0.177, 0.220};      // table 5.4, 10 Hz (none, 0.5, 1, 2)
  const double thesisFlux[] = {0.0736, 0.0816, 0.0863, 0.106};  // table 5.3
  std::vector<double> rms;
  for (size_t k = 0; k < gamma.size(); ++k) {
    rms.push_back(jsonNumber(s[k], "field_rms"));
    std::printf("S6 10 Hz, Gamma %g: RMS velocity %.4g +- %.2g m/s, debiased %.4g (thesis table 5.4: %.3g; noise per "
                "window %.3g m/s), RMS flux %.4g m/s (table 5.3: %.3g), %g fields, %g windows\n",
                gamma[k], rms[k], jsonNumber(s[k], "field_rms_error"), jsonNumber(s[k], "field_rms_debiased"), thesis[k],
                jsonNumber(s[k], "field_rms_noise"), jsonNumber(s[k], "flux_rms"), thesisFlux[k], jsonNumber(s[k], "field_samples"),
                jsonNumber(s[k], "field_windows"));
  }
  // the rise against the jackknife errors: a weighted straight line through the four points
  double sw = 0, sx = 0, sy = 0;
  std::vector<double> w;
  for (size_t k = 0; k < gamma.size(); ++k) {
    const double e = jsonNumber(s[k], "field_rms_error");
    w.push_back(e > 0 ? 1 / (e * e) : 0);
    sw += w[k], sx += w[k] * gamma[k], sy += w[k] * rms[k];
  }
  if (sw > 0) {
    double sxx = 0, sxy = 0;
    for (size_t k = 0; k < gamma.size(); ++k) {
      sxx += w[k] * (gamma[k] - sx / sw) * (gamma[k] - sx / sw);
      sxy += w[k] * (gamma[k] - sx / sw) * (rms[k] - sy / sw);
    }
    std::printf("S6 slope dRMS/dGamma %.4g +- %.2g m/s (thesis table 5.4, Gamma 0.5-2: %.3g m/s)\n", sxy / sxx,
                1 / std::sqrt(sxx), (thesis[3] - thesis[1]) / 1.5);
  }
  for (size_t k = 1; k < gamma.size(); ++k) EXPECT_GT(rms[k], rms[k - 1]) << "Gamma " << gamma[k] << " vs " << gamma[k - 1];
}

// S7 in half the thesis's width (120 mm) with a bed as high as the thesis's (~14.7 cm, 79,000 beads
// of r = 0.5 mm instead of 250 um: size ratio 15 instead of 30), settled 0.2 s until it is at rest,
// the 15 mm sphere at 2, 3 and 4 m/s (table 6.2 cases 1, 3, 5), 0.15 s after the release; under
// ctest 1 h 40 min for the three points at once on the 2 cores (session 20, docs/validation.md)
TEST(ScenePresetsLong, CollapseDepthGrowsWithImpactSpeed) {
  const std::string common =
      "--set 'box.size=[0.12,0.004,0.25]' --set species[0].radius=0.5e-3 --set species[0].radius_sigma=0.025e-3 "
      "--set species[0].count=79000 --set 'intruder.position=[0.06,0.002,0.24]' --set 'gas.cells=[80,1,167]' "
      "--set packing.settle_time=0.2 --set time.end=0.15 --fps 250";
  const std::vector<double> v = {2.0, 3.0, 4.0};
  const double thesis[] = {46.7e-3, 63.2e-3, 79.5e-3};  // table 6.2, z_c
  std::vector<Point> points;
  for (double x : v) points.push_back({"v" + std::to_string(x).substr(0, 3), "--set 'intruder.velocity=[0,0,-" + std::to_string(x) + "]'"});
  const std::vector<std::string> s = runSeries("impact", "impact", common, points, 0.025);
  std::vector<double> zc;
  for (size_t k = 0; k < v.size(); ++k) {
    zc.push_back(jsonNumber(s[k], "z_c"));
    std::printf("S7 v0 = %g m/s: void %.4g m deep, z_c = %.4g m (thesis table 6.2: %.3g m), t_c = %.4g s, t_c,close = %.4g s "
                "(thesis ~0.05 s), bed surface %.4g m, bed RMS velocity at the release %.3g m/s\n",
                v[k], jsonNumber(s[k], "void_depth_max"), zc[k], thesis[k], jsonNumber(s[k], "t_c"), jsonNumber(s[k], "t_c_close"),
                jsonNumber(s[k], "bed_surface"), jsonNumber(s[k], "bed_rms_velocity_at_release"));
    EXPECT_NE(s[k].find("\"bed_at_rest_at_release\": true"), std::string::npos) << v[k] << " m/s: the bed was still settling";
  }
  for (size_t k = 0; k < v.size(); ++k) EXPECT_TRUE(std::isfinite(zc[k])) << "no collapse detected at " << v[k] << " m/s";
  for (size_t k = 1; k < v.size(); ++k) EXPECT_GT(zc[k], zc[k - 1]) << v[k] << " m/s vs " << v[k - 1] << " m/s";
}

}  // namespace
