// Line plots for benchmark and analysis pictures on a Canvas: axes with ticks, labels, legend,
// linear or log axes, several panels side by side; PNG through the image writer. No GL.
#pragma once
#include <string>
#include <vector>

#include "render/canvas.h"

namespace vibrobed::render {

struct PlotSeries {
  std::string name;            // legend entry ("" = none)
  std::vector<double> x, y;    // points; non-finite ones (and <= 0 on a log axis) are left out
  Rgb color{0, 0, 0};
  bool line = true;            // join consecutive points
  bool markers = true;         // a square at each point
  bool bars = false;           // a bar from the bottom of the frame to each point
};

struct PlotPanel {
  std::string title, xLabel, yLabel;
  bool logX = false, logY = false;
  std::vector<PlotSeries> series;
};

// The i-th colour of a palette that stays readable on white.
Rgb plotColor(int i);

// Tick positions covering [lo, hi]: 1-2-5 steps (linear) or 1-2-5 x 10^k / 10^k (log), about
// `target` of them.
std::vector<double> plotTicks(double lo, double hi, bool log, int target = 6);

// Draws the panels on white in rows of `columns`, each panelWidth x height px.
RgbImage drawPlot(const std::vector<PlotPanel>& panels, int panelWidth = 480, int height = 360, int columns = 3);
// drawPlot, written as PNG (atomically); throws std::runtime_error on failure.
void writePlotPng(const std::string& path, const std::vector<PlotPanel>& panels, int panelWidth = 480,
                  int height = 360, int columns = 3);

}  // namespace vibrobed::render
