// Phase diagram PNG of a sweep (thesis fig. 4.1): nice axis ticks, symbols by class, a legend.
#include "app/phase_diagram.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

#include "render/canvas.h"
#include "render/image_io.h"
#include "render/text.h"

namespace vibrobed::app {

namespace {

using render::Canvas;
using render::Rgb;

constexpr int kWidth = 800, kHeight = 480;
constexpr int kLeft = 70, kRight = 560, kTop = 40, kBottom = 420;  // plot area [px]
constexpr int kSymbol = 7;                                         // half size [px]
const Rgb kBlack{0, 0, 0}, kGrey{200, 200, 200};

void fillTriangle(Canvas& c, double x, double y, int h, bool up, Rgb col) {
  for (int dy = -h; dy <= h; ++dy) {
    const double t = double(dy + h) / (2 * h);  // 0 at the apex row
    const int half = int(std::lround((up ? t : 1 - t) * h));
    for (int dx = -half; dx <= half; ++dx) c.setPixel(int(x) + dx, int(y) + dy, col);
  }
}

void fillSquare(Canvas& c, double x, double y, int h, Rgb col) {
  for (int dy = -h + 1; dy < h; ++dy)
    for (int dx = -h + 1; dx < h; ++dx) c.setPixel(int(x) + dx, int(y) + dy, col);
}

void drawAsterisk(Canvas& c, double x, double y, int h, Rgb col) {
  for (int k = 0; k < 4; ++k) {
    const double a = k * M_PI / 4, dx = h * std::cos(a), dy = h * std::sin(a);
    for (double off : {-0.5, 0.0, 0.5}) c.drawLine(x - dx + off, y - dy, x + dx + off, y + dy, col);
  }
}

void drawRing(Canvas& c, double x, double y, int h, Rgb col) {
  const int n = 24;
  for (int k = 0; k < n; ++k) {
    const double a0 = 2 * M_PI * k / n, a1 = 2 * M_PI * (k + 1) / n;
    for (double r : {h - 0.5, h + 0.0})
      c.drawLine(x + r * std::cos(a0), y + r * std::sin(a0), x + r * std::cos(a1), y + r * std::sin(a1), col);
  }
}

void drawSymbol(Canvas& c, double x, double y, const std::string& label) {
  if (label == "top") fillTriangle(c, x, y, kSymbol, true, {214, 120, 30});
  else if (label == "middle") fillSquare(c, x, y, kSymbol, {40, 90, 200});
  else if (label == "bottom") fillTriangle(c, x, y, kSymbol, false, {120, 60, 20});
  else if (label == "mixed") drawAsterisk(c, x, y, kSymbol, {60, 60, 60});
  else if (label == "refused") drawRing(c, x, y, kSymbol, {150, 150, 150});
  else {  // a red cross for a run stopped by an instability check, grey for the rest
    const Rgb col = label == "unstable" ? Rgb{210, 30, 30} : Rgb{150, 150, 150};
    for (double off : {-0.5, 0.0, 0.5}) {
      c.drawLine(x - kSymbol + off, y - kSymbol, x + kSymbol + off, y + kSymbol, col);
      c.drawLine(x - kSymbol + off, y + kSymbol, x + kSymbol + off, y - kSymbol, col);
    }
  }
}

// 1, 2, 5 x 10^k ticks covering [lo, hi], about 6 of them
std::vector<double> niceTicks(double lo, double hi) {
  const double raw = (hi - lo) / 6, mag = std::pow(10, std::floor(std::log10(raw)));
  double step = mag;
  for (double m : {1.0, 2.0, 2.5, 5.0, 10.0})
    if (m * mag >= raw) { step = m * mag; break; }
  std::vector<double> ticks;
  for (double t = std::ceil(lo / step - 1e-9) * step; t <= hi + 1e-9 * step; t += step) ticks.push_back(t);
  return ticks;
}

struct Axis {
  double lo, hi;
  void fit(std::vector<double> v) {
    lo = *std::min_element(v.begin(), v.end()), hi = *std::max_element(v.begin(), v.end());
    const double pad = hi > lo ? 0.08 * (hi - lo) : std::max(1.0, 0.1 * std::abs(lo));
    lo -= pad, hi += pad;
  }
  double map(double v, double p0, double p1) const { return p0 + (v - lo) / (hi - lo) * (p1 - p0); }
};

std::string tickText(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", std::abs(v) < 1e-12 ? 0.0 : v);
  return buf;
}

}  // namespace

void writePhaseDiagram(const std::string& path, const std::vector<DiagramPoint>& points, const std::string& title) {
  Canvas c(kWidth, kHeight, {255, 255, 255});
  std::vector<double> fs{0}, gs{0};
  if (!points.empty()) {
    fs.clear(), gs.clear();
    for (const DiagramPoint& p : points) fs.push_back(p.frequency), gs.push_back(p.gamma);
  }
  Axis x{}, y{};
  x.fit(fs);
  y.fit(gs);

  // grid, ticks and frame
  for (double t : niceTicks(x.lo, x.hi)) {
    const double px = x.map(t, kLeft, kRight);
    c.drawLine(px, kTop, px, kBottom, kGrey);
    const std::string s = tickText(t);
    render::drawText(c, px - render::textWidth(s, 2) / 2.0, kBottom + 8, s, kBlack, 2);
  }
  for (double t : niceTicks(y.lo, y.hi)) {
    const double py = y.map(t, kBottom, kTop);
    c.drawLine(kLeft, py, kRight, py, kGrey);
    const std::string s = tickText(t);
    render::drawText(c, kLeft - 8 - render::textWidth(s, 2), py - 7, s, kBlack, 2);
  }
  c.drawLine(kLeft, kTop, kRight, kTop, kBlack);
  c.drawLine(kLeft, kBottom, kRight, kBottom, kBlack);
  c.drawLine(kLeft, kTop, kLeft, kBottom, kBlack);
  c.drawLine(kRight, kTop, kRight, kBottom, kBlack);
  const std::string xLabel = "frequency f [Hz]";
  render::drawText(c, (kLeft + kRight - render::textWidth(xLabel, 2)) / 2.0, kBottom + 34, xLabel, kBlack, 2);
  render::drawText(c, 8, kTop - 30, "Gamma", kBlack, 2);
  render::drawText(c, kLeft + 30, 10, title, kBlack, 2);

  // points; several at the same (f, Gamma) (a third varied parameter) sit side by side
  std::map<std::pair<long long, long long>, int> seen, total;
  auto cell = [&](const DiagramPoint& p) { return std::make_pair(std::llround(p.frequency * 1e6), std::llround(p.gamma * 1e6)); };
  for (const DiagramPoint& p : points) ++total[cell(p)];
  for (const DiagramPoint& p : points) {
    const auto k = cell(p);
    const int n = total[k], i = seen[k]++;
    const double offset = (i - 0.5 * (n - 1)) * (2 * kSymbol + 3);
    drawSymbol(c, x.map(p.frequency, kLeft, kRight) + offset, y.map(p.gamma, kBottom, kTop), p.label);
  }

  // legend
  const std::pair<const char*, const char*> entries[] = {{"top", "bronze on top"},   {"middle", "sandwich"},
                                                         {"bottom", "bronze bottom"}, {"mixed", "mixed"},
                                                         {"refused", "refused (guard)"}, {"unstable", "unstable"},
                                                         {"failed", "not classified"}};
  int ly = kTop + 10;
  for (const auto& [label, text] : entries) {
    drawSymbol(c, kRight + 22, ly + 7, label);
    render::drawText(c, kRight + 40, ly, text, kBlack, 2);
    ly += 26;
  }
  render::writeRgbPng(path, c.image());
}

}  // namespace vibrobed::app
