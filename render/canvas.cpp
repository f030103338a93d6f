// CPU drawing for analysis pictures: lines and arrows (DDA), colormapped fields.
#include "render/canvas.h"

#include <algorithm>
#include <cmath>

namespace vibrobed::render {

Rgb colormap(double t) {
  // piecewise-linear viridis through 6 control colours
  static const double k[6][3] = {{68, 1, 84},   {65, 68, 135},  {42, 120, 142},
                                 {34, 168, 132}, {122, 209, 81}, {253, 231, 37}};
  t = std::clamp(std::isfinite(t) ? t : 0.0, 0.0, 1.0) * 5;
  const int i = std::min(4, int(t));
  const double f = t - i;
  auto mix = [&](int c) { return uint8_t(std::lround(k[i][c] + f * (k[i + 1][c] - k[i][c]))); };
  return {mix(0), mix(1), mix(2)};
}

Canvas::Canvas(int width, int height, Rgb fill) : image_(width, height) {
  for (size_t p = 0; p < size_t(width) * height; ++p) {
    image_.pixels[3 * p] = fill.r;
    image_.pixels[3 * p + 1] = fill.g;
    image_.pixels[3 * p + 2] = fill.b;
  }
}

Canvas::Canvas(const sim::GreyImage& background) : image_(background.width, background.height) {
  for (size_t p = 0; p < background.pixels.size(); ++p)
    for (int c = 0; c < 3; ++c) image_.pixels[3 * p + c] = background.pixels[p];
}

void Canvas::setPixel(int x, int y, Rgb c) {
  if (x < 0 || y < 0 || x >= image_.width || y >= image_.height) return;
  uint8_t* p = image_.pixels.data() + 3 * (size_t(y) * image_.width + x);
  p[0] = c.r;
  p[1] = c.g;
  p[2] = c.b;
}

void Canvas::drawLine(double x0, double y0, double x1, double y1, Rgb c) {
  const int steps = std::max(1, int(std::ceil(std::max(std::abs(x1 - x0), std::abs(y1 - y0)))));
  for (int s = 0; s <= steps; ++s) {
    const double t = double(s) / steps;
    setPixel(int(std::lround(x0 + t * (x1 - x0))), int(std::lround(y0 + t * (y1 - y0))), c);
  }
}

void Canvas::drawArrow(double x0, double y0, double x1, double y1, Rgb c, double headLength) {
  drawLine(x0, y0, x1, y1, c);
  const double dx = x1 - x0, dy = y1 - y0, len = std::hypot(dx, dy);
  if (len < 1e-9) return;
  const double h = std::min(headLength, 0.5 * len), ux = dx / len, uy = dy / len;
  for (double side : {-1.0, 1.0}) {
    const double ax = -ux * 0.866 - side * uy * 0.5, ay = -uy * 0.866 + side * ux * 0.5;
    drawLine(x1, y1, x1 + h * ax, y1 + h * ay, c);
  }
}

void Canvas::drawCross(double x, double y, int halfSize, Rgb c) {
  drawLine(x - halfSize, y, x + halfSize, y, c);
  drawLine(x, y - halfSize, x, y + halfSize, c);
}

void Canvas::drawField(const sim::FloatImage& field, int x0, int y0, float lo, float hi, int zoom) {
  const float range = hi > lo ? hi - lo : 1.f;
  for (int y = 0; y < field.height; ++y)
    for (int x = 0; x < field.width; ++x) {
      const Rgb c = colormap((field.at(x, y) - lo) / range);
      for (int zy = 0; zy < zoom; ++zy)
        for (int zx = 0; zx < zoom; ++zx) setPixel(x0 + x * zoom + zx, y0 + y * zoom + zy, c);
    }
}

}  // namespace vibrobed::render
