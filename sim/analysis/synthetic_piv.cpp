// Synthetic PIV image pairs and their error statistics (VALIDATION.md §5).
#include "sim/analysis/synthetic_piv.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

namespace vibrobed::sim {

namespace {

// pixel-integrated Gaussian particle image, e^-2 diameter d: accumulate into img
void addParticle(std::vector<float>& img, int w, int h, double x0, double y0, double d, double peak) {
  const double s = d / 4, k = 1 / (std::sqrt(2.0) * s);
  const double norm = 1 / std::pow(std::erf(0.5 * k), 2);
  const int r = int(std::ceil(3 * s)) + 1;
  const int cx = int(std::lround(x0)), cy = int(std::lround(y0));
  double ex[64], ey[64];
  for (int t = -r; t <= r; ++t) {
    ex[t + r] = 0.5 * (std::erf((cx + t + 0.5 - x0) * k) - std::erf((cx + t - 0.5 - x0) * k));
    ey[t + r] = 0.5 * (std::erf((cy + t + 0.5 - y0) * k) - std::erf((cy + t - 0.5 - y0) * k));
  }
  for (int ty = -r; ty <= r; ++ty) {
    const int y = cy + ty;
    if (y < 0 || y >= h) continue;
    for (int tx = -r; tx <= r; ++tx) {
      const int x = cx + tx;
      if (x < 0 || x >= w) continue;
      img[size_t(y) * w + x] += float(peak * norm * ex[tx + r] * ey[ty + r]);
    }
  }
}

// a bead of diameter d, shaded like a lit glass sphere, by 4 x 4 supersampling
void addBead(std::vector<float>& img, int w, int h, double x0, double y0, double d, double grey) {
  const double R = d / 2;
  for (int y = int(std::floor(y0 - R)); y <= int(std::ceil(y0 + R)); ++y) {
    if (y < 0 || y >= h) continue;
    for (int x = int(std::floor(x0 - R)); x <= int(std::ceil(x0 + R)); ++x) {
      if (x < 0 || x >= w) continue;
      double sum = 0;
      for (int sy = 0; sy < 4; ++sy)
        for (int sx = 0; sx < 4; ++sx) {
          const double px = x - 0.375 + 0.25 * sx - x0, py = y - 0.375 + 0.25 * sy - y0;
          const double q = (px * px + py * py) / (R * R);
          if (q < 1) sum += grey * (0.55 + 0.45 * std::sqrt(1 - q)) - 20;
        }
      img[size_t(y) * w + x] += float(sum / 16);
    }
  }
}

GreyImage quantise(const std::vector<float>& img, int w, int h, double background, double noise,
                   std::mt19937& rng) {
  std::normal_distribution<double> gauss(0, 1);
  GreyImage out(w, h);
  for (size_t k = 0; k < img.size(); ++k) {
    const double v = background + img[k] + (noise > 0 ? noise * gauss(rng) : 0);
    out.pixels[k] = uint8_t(std::clamp(std::lround(v), 0L, 255L));
  }
  return out;
}

}  // namespace

const char* seedingName(Seeding s) {
  return s == Seeding::Small ? "2-3 px" : s == Seeding::Large ? "8 px" : "beads";
}

// image A has each tracer at p - u(p)/2, image B at p + u(p)/2
SyntheticPair makeSyntheticPair(Seeding seeding, int w, int h, const Displacement& u, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> uni(0, 1);
  std::vector<float> ia(size_t(w) * h, 0.f), ib(size_t(w) * h, 0.f);
  const int margin = 16;
  if (seeding == Seeding::Beads) {
    const double spacing = 8.4, d = 8.0, rowStep = spacing * std::sqrt(3.0) / 2;
    for (int row = 0; row * rowStep < h + 2 * margin; ++row)
      for (int col = 0; col * spacing < w + 2 * margin; ++col) {
        const double px = -margin + col * spacing + (row % 2) * spacing / 2 + 0.4 * (uni(rng) - 0.5);
        const double py = -margin + row * rowStep + 0.4 * (uni(rng) - 0.5);
        const double grey = uni(rng) < 0.25 ? 70 : 200 + 20 * uni(rng);
        double du, dv;
        u(px, py, &du, &dv);
        addBead(ia, w, h, px - du / 2, py - dv / 2, d, grey);
        addBead(ib, w, h, px + du / 2, py + dv / 2, d, grey);
      }
    return {quantise(ia, w, h, 20, 1.5, rng), quantise(ib, w, h, 20, 1.5, rng)};
  }
  const double ppp = seeding == Seeding::Small ? 0.07 : 0.02;
  const int count = int(ppp * (w + 2 * margin) * (h + 2 * margin));
  for (int p = 0; p < count; ++p) {
    const double px = -margin + uni(rng) * (w + 2 * margin), py = -margin + uni(rng) * (h + 2 * margin);
    const double d = seeding == Seeding::Small ? 2 + uni(rng) : 8;
    const double peak = seeding == Seeding::Small ? 100 + 80 * uni(rng) : 40 + 40 * uni(rng);
    double du, dv;
    u(px, py, &du, &dv);
    addParticle(ia, w, h, px - du / 2, py - dv / 2, d, peak);
    addParticle(ib, w, h, px + du / 2, py + dv / 2, d, peak);
  }
  return {quantise(ia, w, h, 10, 1.0, rng), quantise(ib, w, h, 10, 1.0, rng)};
}

void accumulatePivErrors(const PivField& f, const Displacement& u, PivErrorStats& s, double& sq) {
  for (size_t k = 0; k < f.size(); ++k) {
    double tu, tv;
    u(f.x[k], f.y[k], &tu, &tv);
    const double ex = f.dx[k] - tu, ey = f.dy[k] - tv;
    ++s.vectors;
    if (std::hypot(ex, ey) > 0.5) {
      ++s.outliers;
      continue;
    }
    sq += ex * ex + ey * ey;
    s.biasX += ex;
    s.biasY += ey;
  }
}

void finishPivErrors(PivErrorStats& s, double sq) {
  const int inliers = s.vectors - s.outliers;
  if (inliers == 0) return;
  s.rms = std::sqrt(sq / inliers);
  s.biasX /= inliers;
  s.biasY /= inliers;
}

Displacement uniformDisplacement(double dx, double dy) {
  return [dx, dy](double, double, double* u, double* v) { *u = dx, *v = dy; };
}

}  // namespace vibrobed::sim
