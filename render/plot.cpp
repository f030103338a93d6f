// Line plots on a Canvas: data range, 1-2-5 ticks, axes, series, legend (render/plot.h).
#include "render/plot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "render/text.h"

namespace vibrobed::render {

namespace {

const Rgb kAxis{60, 60, 60}, kGrid{225, 225, 225}, kText{20, 20, 20};

std::string tickLabel(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

bool usable(double v, bool log) { return std::isfinite(v) && (!log || v > 0); }

// the data range along one axis, padded (linear) or widened to at least a factor 2 (log)
void dataRange(const PlotPanel& p, bool xAxis, double& lo, double& hi) {
  const bool log = xAxis ? p.logX : p.logY;
  lo = 1e300, hi = -1e300;
  for (const PlotSeries& s : p.series)
    for (size_t k = 0; k < s.x.size() && k < s.y.size(); ++k) {
      if (!usable(s.x[k], p.logX) || !usable(s.y[k], p.logY)) continue;
      const double v = xAxis ? s.x[k] : s.y[k];
      lo = std::min(lo, v), hi = std::max(hi, v);
    }
  if (lo > hi) lo = log ? 1 : 0, hi = log ? 10 : 1;
  bool bars = false;
  for (const PlotSeries& s : p.series) bars = bars || s.bars;
  if (bars && !xAxis && !log) lo = std::min(lo, 0.0);  // bars start at zero
  if (log) {
    if (hi < 2 * lo) lo /= 1.5, hi *= 1.5;
    lo /= 1.1, hi *= 1.1;
  } else {
    if (hi - lo < 1e-12 * std::max(1.0, std::fabs(hi))) lo -= 0.5 * std::max(1e-12, std::fabs(lo)), hi += 0.5 * std::max(1e-12, std::fabs(hi));
    const double pad = 0.05 * (hi - lo);
    lo -= pad, hi += pad;
  }
}

void drawPanel(Canvas& c, const PlotPanel& p, int x0, int y0, int width, int height) {
  const int left = x0 + 62, right = x0 + width - 14, top = y0 + 34, bottom = y0 + height - 40;
  double xlo, xhi, ylo, yhi;
  dataRange(p, true, xlo, xhi);
  dataRange(p, false, ylo, yhi);
  auto map = [](double v, double lo, double hi, bool log, double a, double b) {
    const double t = log ? std::log(v / lo) / std::log(hi / lo) : (v - lo) / (hi - lo);
    return a + t * (b - a);
  };
  auto X = [&](double v) { return map(v, xlo, xhi, p.logX, left, right); };
  auto Y = [&](double v) { return map(v, ylo, yhi, p.logY, bottom, top); };
  // grid and ticks
  for (double t : plotTicks(xlo, xhi, p.logX)) {
    const double px = X(t);
    c.drawLine(px, top, px, bottom, kGrid);
    c.drawLine(px, bottom, px, bottom + 4, kAxis);
    const std::string s = tickLabel(t);
    drawText(c, px - textWidth(s) / 2.0, bottom + 7, s, kText);
  }
  for (double t : plotTicks(ylo, yhi, p.logY)) {
    const double py = Y(t);
    c.drawLine(left, py, right, py, kGrid);
    c.drawLine(left - 4, py, left, py, kAxis);
    const std::string s = tickLabel(t);
    drawText(c, left - 7 - textWidth(s), py - 3, s, kText);
  }
  c.drawLine(left, top, left, bottom, kAxis);
  c.drawLine(left, bottom, right, bottom, kAxis);
  c.drawLine(left, top, right, top, kAxis);
  c.drawLine(right, top, right, bottom, kAxis);
  // labels: title above, y label over the axis, x label below the ticks
  drawText(c, x0 + (width - textWidth(p.title, 2)) / 2.0, y0 + 4, p.title, kText, 2);
  drawText(c, x0 + 6, top - 12, p.yLabel, kText);
  drawText(c, (left + right - textWidth(p.xLabel)) / 2.0, bottom + 22, p.xLabel, kText);
  // series, clipped to the frame
  auto inside = [&](double px, double py) { return px >= left && px <= right && py >= top && py <= bottom; };
  for (const PlotSeries& s : p.series) {
    bool havePrevious = false;
    double qx = 0, qy = 0;
    for (size_t k = 0; k < s.x.size() && k < s.y.size(); ++k) {
      if (!usable(s.x[k], p.logX) || !usable(s.y[k], p.logY)) {
        havePrevious = false;
        continue;
      }
      const double px = X(s.x[k]), py = Y(s.y[k]);
      if (s.line && havePrevious && inside(px, py) && inside(qx, qy)) {
        c.drawLine(qx, qy, px, py, s.color);
        c.drawLine(qx, qy + 1, px, py + 1, s.color);
      }
      if (s.bars && inside(px, py))
        for (int dx = -9; dx <= 9; ++dx) c.drawLine(px + dx, py, px + dx, bottom, s.color);
      if (s.markers && inside(px, py))
        for (int dy = -2; dy <= 2; ++dy) c.drawLine(px - 2, py + dy, px + 2, py + dy, s.color);
      qx = px, qy = py, havePrevious = true;
    }
  }
  // legend, top right inside the frame
  int row = 0, legendWidth = 0;
  for (const PlotSeries& s : p.series) legendWidth = std::max(legendWidth, textWidth(s.name));
  for (const PlotSeries& s : p.series) {
    if (s.name.empty()) continue;
    const int ly = top + 8 + 12 * row++, lx = right - legendWidth - 30;
    for (int w = 0; w < 2; ++w) c.drawLine(lx, ly + 3 + w, lx + 18, ly + 3 + w, s.color);
    drawText(c, lx + 23, ly, s.name, kText);
  }
}

}  // namespace

Rgb plotColor(int i) {
  static const Rgb palette[] = {{31, 119, 180}, {214, 39, 40},  {44, 160, 44},  {255, 127, 14},
                                {148, 103, 189}, {140, 86, 75}, {227, 119, 194}, {90, 90, 90}};
  return palette[((i % 8) + 8) % 8];
}

std::vector<double> plotTicks(double lo, double hi, bool log, int target) {
  std::vector<double> ticks;
  if (!(hi > lo)) return ticks;
  if (log) {
    if (!(lo > 0)) return ticks;
    const double decades = std::log10(hi / lo);
    const std::vector<double> mantissas = decades > 0.6 * target ? std::vector<double>{1}
                                          : decades > 0.3 * target ? std::vector<double>{1, 3}
                                                                   : std::vector<double>{1, 2, 5};
    const int stride = std::max(1, int(std::ceil(decades / target)));
    for (int e = int(std::floor(std::log10(lo))); e <= int(std::ceil(std::log10(hi))); ++e) {
      if (mantissas.size() == 1 && e % stride != 0) continue;
      for (double m : mantissas) {
        const double v = m * std::pow(10.0, e);
        if (v >= lo && v <= hi) ticks.push_back(v);
      }
    }
    if (ticks.size() < 2) return plotTicks(lo, hi, false, target);
    return ticks;
  }
  const double raw = (hi - lo) / std::max(1, target), mag = std::pow(10.0, std::floor(std::log10(raw)));
  const double step = raw / mag < 1.5 ? mag : raw / mag < 3 ? 2 * mag : raw / mag < 7 ? 5 * mag : 10 * mag;
  for (double v = std::ceil(lo / step) * step; v <= hi + 1e-9 * step; v += step)
    ticks.push_back(std::fabs(v) < 1e-9 * step ? 0.0 : v);
  return ticks;
}

RgbImage drawPlot(const std::vector<PlotPanel>& panels, int panelWidth, int height, int columns) {
  const int n = std::max<int>(1, int(panels.size())), across = std::clamp(columns, 1, n);
  const int down = (n + across - 1) / across;
  Canvas canvas(panelWidth * across, height * down, {255, 255, 255});
  for (int k = 0; k < int(panels.size()); ++k)
    drawPanel(canvas, panels[k], (k % across) * panelWidth, (k / across) * height, panelWidth, height);
  return canvas.image();
}

void writePlotPng(const std::string& path, const std::vector<PlotPanel>& panels, int panelWidth, int height,
                  int columns) {
  writeRgbPng(path, drawPlot(panels, panelWidth, height, columns));
}

}  // namespace vibrobed::render
