// Viridis (sampled at 9 points from matplotlib's table) and a cool-warm diverging map.
#include "render/colormap.h"

#include <algorithm>
#include <cmath>

namespace vibrobed::render {

namespace {

constexpr Rgb kViridis[] = {{0.267f, 0.005f, 0.329f}, {0.283f, 0.141f, 0.458f}, {0.254f, 0.265f, 0.530f},
                            {0.207f, 0.372f, 0.553f}, {0.164f, 0.471f, 0.558f}, {0.128f, 0.567f, 0.551f},
                            {0.135f, 0.659f, 0.518f}, {0.478f, 0.821f, 0.318f}, {0.993f, 0.906f, 0.144f}};
constexpr Rgb kCoolWarm[] = {{0.230f, 0.299f, 0.754f}, {0.552f, 0.690f, 0.996f}, {0.865f, 0.865f, 0.865f},
                             {0.958f, 0.604f, 0.483f}, {0.706f, 0.016f, 0.150f}};

template <size_t N>
Rgb interpolate(const Rgb (&points)[N], double t) {
  const double x = std::clamp(std::isfinite(t) ? t : 0.0, 0.0, 1.0) * (N - 1);
  const size_t i = std::min(size_t(x), N - 2);
  const float f = float(x - double(i));
  Rgb c;
  for (int k = 0; k < 3; ++k) c[k] = points[i][k] + f * (points[i + 1][k] - points[i][k]);
  return c;
}

}  // namespace

Rgb colormap(Colormap map, double t) {
  return map == Colormap::CoolWarm ? interpolate(kCoolWarm, t) : interpolate(kViridis, t);
}

}  // namespace vibrobed::render
