// Vector and correlation-mosaic pictures of a PIV field (render/canvas, no GL).
#include "app/piv_pictures.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "render/canvas.h"
#include "render/image_io.h"

namespace vibrobed::app {

double drawVectors(const std::string& path, const sim::GreyImage& a, const sim::PivField& f) {
  render::Canvas canvas(a);
  double longest = 0;
  for (size_t k = 0; k < f.size(); ++k)
    if (f.valid[k]) longest = std::max(longest, std::hypot(f.dx[k], f.dy[k]));
  const double gain = longest > 0 ? std::max(1.0, 1.5 * f.step / longest) : 1.0;
  for (size_t k = 0; k < f.size(); ++k) {
    const render::Rgb colour = f.valid[k] ? render::Rgb{40, 230, 60} : render::Rgb{240, 40, 40};
    canvas.drawArrow(f.x[k], f.y[k], f.x[k] + gain * f.dx[k], f.y[k] + gain * f.dy[k], colour);
  }
  render::writeRgbPng(path, canvas.image());
  return gain;
}

void drawMosaic(const std::string& path, const sim::GreyImage& a, const sim::GreyImage& b,
                const sim::PivField& f, const sim::PivOptions& o) {
  const int plane = f.windowSize + 1;
  const int tile = std::min(plane, std::max(9, 4096 / std::max(f.nx, f.ny)));
  render::Canvas canvas(f.nx * (tile + 1) + 1, f.ny * (tile + 1) + 1, render::Rgb{255, 255, 255});
  for (int j = 0; j < f.ny; ++j) {
    std::vector<int> row(f.nx);
    for (int i = 0; i < f.nx; ++i) row[i] = f.index(i, j);
    const std::vector<sim::CorrelationPlane> planes = sim::correlationPlanes(a, b, f, o, row);
    for (int i = 0; i < f.nx; ++i) {
      const sim::FloatImage& v = planes[i].values;
      float peak = 0;
      for (float x : v.pixels) peak = std::max(peak, x);
      sim::FloatImage small(tile, tile);
      for (int y = 0; y < tile; ++y)
        for (int x = 0; x < tile; ++x) small.at(x, y) = v.at(x * plane / tile, y * plane / tile);
      canvas.drawField(small, 1 + i * (tile + 1), 1 + j * (tile + 1), 0.f, peak);
    }
  }
  render::writeRgbPng(path, canvas.image());
}

}  // namespace vibrobed::app
