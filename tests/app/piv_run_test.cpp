// Tests app/piv_run.cpp: the `piv` command on two synthetic PNGs, its outputs and bad input.
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <string>
#include <vector>

#include "app/commands.h"
#include "render/image_io.h"

namespace vibrobed::app {
namespace {

namespace fs = std::filesystem;

// Gaussian particle images (e^-2 diameter 3 px) shifted by (dx, dy) between A and B
void writePair(const fs::path& dir, int w, int h, double dx, double dy) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> uni(0, 1);
  std::vector<double> a(size_t(w) * h, 10), b(size_t(w) * h, 10);
  for (int p = 0; p < int(0.06 * w * h); ++p) {
    const double x = -8 + uni(rng) * (w + 16), y = -8 + uni(rng) * (h + 16), peak = 100 + 100 * uni(rng);
    for (int py = int(y) - 4; py <= int(y) + 5; ++py)
      for (int px = int(x) - 4; px <= int(x) + 5; ++px) {
        if (px < 0 || py < 0 || px >= w || py >= h) continue;
        const double ra = std::pow(px - x, 2) + std::pow(py - y, 2);
        const double rb = std::pow(px - x - dx, 2) + std::pow(py - y - dy, 2);
        a[size_t(py) * w + px] += peak * std::exp(-8 * ra / 9);
        b[size_t(py) * w + px] += peak * std::exp(-8 * rb / 9);
      }
  }
  sim::GreyImage ia(w, h), ib(w, h);
  for (size_t k = 0; k < a.size(); ++k) {
    ia.pixels[k] = uint8_t(std::min(255.0, std::round(a[k])));
    ib.pixels[k] = uint8_t(std::min(255.0, std::round(b[k])));
  }
  render::writeGreyPng((dir / "a.png").string(), ia);
  render::writeGreyPng((dir / "b.png").string(), ib);
}

int runCommand(std::vector<std::string> args) {
  CLI::App root;
  int exitCode = -1;
  registerPivCommand(root, exitCode);
  args.insert(args.begin(), "piv");
  std::vector<std::string> reversed(args.rbegin(), args.rend());  // CLI11 takes them reversed
  root.parse(reversed);
  return exitCode;
}

struct PivRunTest : ::testing::Test {
  fs::path dir;
  void SetUp() override {
    dir = fs::temp_directory_path() / ("vibrobed_piv_run_" + std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
    writePair(dir, 160, 128, 2.4, -1.3);
  }
  void TearDown() override { fs::remove_all(dir); }
  std::string path(const char* name) const { return (dir / name).string(); }
};

TEST_F(PivRunTest, WritesAllOutputs) {
  const std::string out = path("out");
  ASSERT_EQ(runCommand({path("a.png"), path("b.png"), "--window", "32", "--overlap", "0.5", "--out",
                        out, "--show", "1,2", "--show", "0,0", "--dt", "0.05"}),
            0);
  std::ifstream csv(out + "/vectors.csv");
  std::string header;
  std::getline(csv, header);
  EXPECT_EQ(header.rfind("x,y,dx,dy,valid,snr", 0), 0u) << header;
  int rows = 0, good = 0;
  std::string line;
  while (std::getline(csv, line)) {
    double x, y, dx, dy, snr;
    int valid;
    ASSERT_EQ(std::sscanf(line.c_str(), "%lf,%lf,%lf,%lf,%d,%lf", &x, &y, &dx, &dy, &valid, &snr), 6);
    ++rows;
    good += valid && std::abs(dx - 2.4) < 0.1 && std::abs(dy + 1.3) < 0.1;
  }
  EXPECT_EQ(rows, 9 * 7);
  EXPECT_GE(good, rows - 2);
  for (const char* f : {"vectors.png", "correlation_mosaic.png", "correlation/1_2.png", "correlation/0_0.png"}) {
    EXPECT_TRUE(fs::exists(out + "/" + f)) << f;
    EXPECT_GT(render::readGreyImage(out + "/" + f).width, 0) << f;
  }
  EXPECT_FALSE(fs::exists(out + "/vectors.csv.tmp"));
}

TEST_F(PivRunTest, BadInputGivesClearErrors) {
  const std::string out = path("out");
  try {
    runCommand({path("missing.png"), path("b.png"), "--out", out});
    FAIL() << "missing file accepted";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("missing.png"), std::string::npos) << e.what();
  }
  render::writeGreyPng(path("small.png"), sim::GreyImage(64, 48));
  try {
    runCommand({path("a.png"), path("small.png"), "--out", out});
    FAIL() << "different sizes accepted";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("differ in size"), std::string::npos) << e.what();
  }
  try {
    runCommand({path("small.png"), path("small.png"), "--window", "64", "--out", out});
    FAIL() << "window larger than the image accepted";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("larger than the image"), std::string::npos) << e.what();
  }
  EXPECT_THROW(runCommand({path("a.png"), path("b.png"), "--show", "99,0", "--out", out}),
               std::invalid_argument);
}

// every --peak reads the shift (2.4, -1.3) px of the pair; an unknown one is a clear error
TEST_F(PivRunTest, EveryPeakOptionReadsTheShift) {
  for (const char* peak : {"gaussian", "gaussian2d", "centroid"}) {
    const std::string out = path(peak);
    ASSERT_EQ(runCommand({path("a.png"), path("b.png"), "--peak", peak, "--out", out}), 0) << peak;
    std::ifstream csv(out + "/vectors.csv");
    std::string line;
    std::getline(csv, line);
    double sx = 0, sy = 0;
    int n = 0;
    while (std::getline(csv, line)) {
      double x, y, dx, dy, snr;
      int valid;
      ASSERT_EQ(std::sscanf(line.c_str(), "%lf,%lf,%lf,%lf,%d,%lf", &x, &y, &dx, &dy, &valid, &snr), 6);
      if (valid) sx += dx, sy += dy, ++n;
    }
    ASSERT_GT(n, 20) << peak;
    std::printf("--peak %s: mean (%.4f, %.4f) px over %d vectors, true (2.4, -1.3)\n", peak, sx / n, sy / n, n);
    EXPECT_NEAR(sx / n, 2.4, 0.03) << peak;
    EXPECT_NEAR(sy / n, -1.3, 0.03) << peak;
  }
  try {
    runCommand({path("a.png"), path("b.png"), "--peak", "parabola", "--out", path("bad")});
    FAIL() << "unknown peak accepted";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("gaussian2d"), std::string::npos) << e.what();
  }
}

// the built binary: exit codes and the error text on stderr
TEST_F(PivRunTest, BinaryExitCodes) {
  if (!fs::exists(VIBROBED_BINARY)) GTEST_FAIL() << "vibrobed binary not built";
  const std::string out = path("bin_out"), log = path("stderr.txt");
  const std::string ok = std::string(VIBROBED_BINARY) + " piv " + path("a.png") + " " + path("b.png") +
                         " --out " + out + " > /dev/null 2> " + log;
  EXPECT_EQ(std::system(ok.c_str()), 0);
  EXPECT_TRUE(fs::exists(out + "/vectors.csv"));
  const std::string bad = std::string(VIBROBED_BINARY) + " piv " + path("nope.png") + " " +
                          path("b.png") + " --out " + out + " > /dev/null 2> " + log;
  EXPECT_NE(std::system(bad.c_str()), 0);
  std::ifstream err(log);
  std::string message((std::istreambuf_iterator<char>(err)), std::istreambuf_iterator<char>());
  EXPECT_NE(message.find("nope.png"), std::string::npos) << message;
}

}  // namespace
}  // namespace vibrobed::app
