// Tests render/plot.cpp: 1-2-5 tick choice on linear and log axes, and that a series, its legend
// and the axes land on the picture (bars from zero, points off a log axis left out).
#include "render/plot.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace vibrobed::render {
namespace {

int countColour(const RgbImage& image, Rgb c) {
  int n = 0;
  for (size_t p = 0; p < image.pixels.size(); p += 3)
    n += image.pixels[p] == c.r && image.pixels[p + 1] == c.g && image.pixels[p + 2] == c.b;
  return n;
}

TEST(Plot, LinearTicksAreOneTwoFiveSteps) {
  const std::vector<double> t = plotTicks(0.03, 0.97, false, 5);
  ASSERT_GE(t.size(), 4u);
  for (size_t k = 1; k < t.size(); ++k) EXPECT_NEAR(t[k] - t[k - 1], 0.2, 1e-12);
  EXPECT_NEAR(t.front(), 0.2, 1e-12);
  const std::vector<double> z = plotTicks(-3, 3, false, 6);
  EXPECT_NE(std::find(z.begin(), z.end(), 0.0), z.end());  // zero exactly, not 1e-17
}

TEST(Plot, LogTicksAreDecadesOrMantissas) {
  const std::vector<double> wide = plotTicks(1e-6, 1e2, true, 6);  // 8 decades: every other decade
  for (double v : wide) EXPECT_NEAR(std::log10(v), std::round(std::log10(v)), 1e-9);
  EXPECT_GE(wide.size(), 3u);
  const std::vector<double> narrow = plotTicks(4, 120, true, 6);  // 1.5 decades: 1-2-5
  EXPECT_NE(std::find(narrow.begin(), narrow.end(), 5.0), narrow.end());
  EXPECT_NE(std::find(narrow.begin(), narrow.end(), 20.0), narrow.end());
  EXPECT_NE(std::find(narrow.begin(), narrow.end(), 100.0), narrow.end());
}

TEST(Plot, SeriesLegendAndBarsAreDrawn) {
  PlotPanel lines{"title", "x", "y", true, true, {}};
  PlotSeries s{"a", {1, 10, 100, -1}, {1, 0.1, 0.01, 5}, {200, 0, 0}};  // x = -1 cannot go on a log axis
  lines.series.push_back(s);
  PlotPanel bars{"bars", "case", "value", false, false, {}};
  PlotSeries b{"b", {1}, {2.0}, {0, 0, 200}, false, false, true};
  bars.series.push_back(b);
  const RgbImage image = drawPlot({lines, bars}, 300, 200, 2);
  EXPECT_EQ(image.width, 600);
  EXPECT_EQ(image.height, 200);
  EXPECT_GT(countColour(image, {200, 0, 0}), 200);  // the line, markers and legend sample
  // the bar reaches from the frame bottom (zero) up to its value: a filled column ~19 px wide
  EXPECT_GT(countColour(image, {0, 0, 200}), 19 * 100);
  const std::vector<PlotPanel> one{lines};
  EXPECT_EQ(drawPlot(one, 300, 200).width, 300);
}

}  // namespace
}  // namespace vibrobed::render
