// Tests the split-half sampling noise of app/scene_analysis.cpp (FieldAnalysis): particles with a
// known mean velocity plus independent Gaussian noise in every sample. The noise of the
// time-averaged field is known (sigma / sqrt(particles per window x samples) per component), and
// field_rms_noise must find it, with the blocks merged several times over 200 samples.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <random>
#include <string>

#include <unistd.h>

#include "app/run_output.h"
#include "app/scene_analysis.h"
#include "support/fixture.h"

namespace vibrobed::app {
namespace {

const char* kScene = R"([scene]
name = "field-noise"
[box]
size = [0.028, 0.006, 0.028]
[[species]]
name = "glass"
density = 2525
radius = 0.5e-3
count = 3000
[contact]
normal_stiffness = 2500
[analysis]
velocity_field = "sampled"
field_layer = "all"
field_start = 0
field_interval = 0.01
field_window = 0.007
field_overlap = 0
)";

double number(const std::string& json, const std::string& key) {
  const size_t at = json.find("\"" + key + "\":");
  return at == std::string::npos ? NAN : std::atof(json.c_str() + at + key.size() + 3);
}

TEST(FieldNoise, SplitHalvesFindTheSamplingNoiseOfTheAverage) {
  sim::Compiled c = test::compileInline(kScene);
  FieldAnalysis field(c.model);
  ASSERT_TRUE(field.enabled());
  const double u = 0.1, sigma = 0.5;  // [m/s] mean v_x, noise per component and particle
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0, sigma);
  const int samples = 200;
  for (int k = 0; k < samples; ++k) {
    c.state.time = 0.01 * k;
    for (int i = 0; i < c.state.nParticles; ++i) c.state.velocity[i] = {u + noise(rng), 0, noise(rng)};
    field.afterStep(c.model, c.state);
  }
  JsonObject json;
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / ("vibrobed_field_noise_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  field.write(c.model, dir.string(), json);
  std::filesystem::remove_all(dir);
  const std::string s = json.str();
  // expected: per window, |noise of the mean|^2 = 2 sigma^2 / (n samples), n its particle count
  const std::vector<uint8_t> mask = field.analysedWindows(c.model);
  const std::vector<double> n = field.velocity().meanWeight();
  double sum = 0;
  int windows = 0;
  for (size_t k = 0; k < mask.size(); ++k)
    if (mask[k]) sum += 2 * sigma * sigma / (n[k] * samples), ++windows;
  const double expected = std::sqrt(sum / windows);
  const double measured = number(s, "field_rms_noise"), rms = number(s, "field_rms");
  std::printf("split-half noise over %d samples, %d windows: %.4g m/s (expected %.4g); field RMS %.4g m/s "
              "(mean field %.3g, sqrt(u^2 + noise^2) = %.4g); halves %.4g / %.4g\n",
              samples, windows, measured, expected, rms, u, std::sqrt(u * u + expected * expected),
              number(s, "field_rms_first_half"), number(s, "field_rms_second_half"));
  // field_rms_error: with s_k^2 = sigma^2 / (n_k samples) per component, var(RMS^2) =
  // 4 sum_k s_k^2 (u^2 + s_k^2) / W^2 and SE = sqrt(var) / (2 RMS); one realization, 8 groups
  double var = 0;
  for (size_t k = 0; k < mask.size(); ++k)
    if (mask[k]) {
      const double s2 = sigma * sigma / (n[k] * samples);
      var += 4 * s2 * (u * u + s2);
    }
  const double analytic = std::sqrt(var) / windows / (2 * u);
  const double error = number(s, "field_rms_error"), debiased = number(s, "field_rms_debiased");
  std::printf("field RMS error %.3g m/s (analytic %.3g), debiased RMS %.5g m/s (mean field %.3g)\n", error, analytic,
              debiased, u);
  EXPECT_NEAR(error, analytic, 0.6 * analytic);  // a single jackknife over 8 groups scatters by ~27 %
  EXPECT_NEAR(debiased, u, 3 * analytic);
  EXPECT_EQ(number(s, "field_rms_error_groups"), 8);
  // the blocking figures of both errors: 4 and 8 groups of the 25 blocks (and 16 for the RMS), 8 as
  // the error itself
  for (const char* key : {"field_rms_error", "convection_strength_error"}) {
    const size_t at = s.find("\"" + std::string(key) + "_blocking\": {");
    ASSERT_NE(at, std::string::npos) << key << "\n" << s;
    const std::string blocking = s.substr(at, s.find('}', at) - at);
    std::printf("%s: %.4g m/s; %s}\n", key, number(s, key), blocking.c_str());
    EXPECT_NE(blocking.find("\"4\": "), std::string::npos) << blocking;
    EXPECT_EQ(blocking.find("\"16\": ") != std::string::npos, std::string(key) == "field_rms_error") << blocking;
    EXPECT_NEAR(number(blocking, "8"), number(s, key), 1e-5 * number(s, key)) << blocking;  // 6 digits
  }
  ASSERT_GT(windows, 8);
  EXPECT_EQ(number(s, "field_samples"), samples);
  EXPECT_NEAR(measured, expected, 0.2 * expected);
  EXPECT_NEAR(rms, std::sqrt(u * u + expected * expected), 0.1 * u);
}

}  // namespace
}  // namespace vibrobed::app
