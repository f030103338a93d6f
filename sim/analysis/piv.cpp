// PIV on an image pair (thesis chapter 3 §3.2): window grid, multi-pass symmetric window shifting,
// sub-pixel peak fit and peak ratio, normalised median test, replacement and time averaging.
#include "sim/analysis/piv.h"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "sim/analysis/correlation_kernel.h"

namespace vibrobed::sim {
namespace {

constexpr double kSnrCap = 1000.0;  // peak ratio reported when no second peak exists

struct WindowResult {
  double dx = 0, dy = 0, snr = 0, peak = 0;
};

// Image as floats with the background threshold applied (§3.4.1: pixels below it set to 0).
FloatImage toFloat(const GreyImage& image, int threshold) {
  FloatImage out(image.width, image.height);
  for (size_t k = 0; k < image.pixels.size(); ++k) {
    const int v = image.pixels[k];
    out.pixels[k] = v < threshold ? 0.f : float(v);
  }
  return out;
}

// Copies the N x N window at (ox, oy), subtracts its mean and returns its Euclidean norm.
// Pixels outside the image are excluded from the mean and set to 0.
float loadWindow(const FloatImage& image, int ox, int oy, int n, float* dst) {
  const bool inside = ox >= 0 && oy >= 0 && ox + n <= image.width && oy + n <= image.height;
  double sum = 0;
  int count = 0;
  for (int y = 0; y < n; ++y) {
    const int iy = oy + y;
    for (int x = 0; x < n; ++x) {
      const int ix = ox + x;
      float v = 0;
      if (inside || (ix >= 0 && iy >= 0 && ix < image.width && iy < image.height)) {
        v = image.pixels[size_t(iy) * image.width + ix];
        ++count;
      }
      dst[y * n + x] = v;
      sum += v;
    }
  }
  const float mean = count > 0 ? float(sum / count) : 0.f;
  double sq = 0;
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) {
      const int ix = ox + x, iy = oy + y;
      const bool in = inside || (ix >= 0 && iy >= 0 && ix < image.width && iy < image.height);
      float& v = dst[y * n + x];
      v = in ? v - mean : 0.f;
      sq += double(v) * v;
    }
  return float(std::sqrt(sq));
}

// 3-point sub-pixel offset from values at -1, 0, +1: Gaussian fit, else parabola, else 0.
double subpixelOffset(float minus, float centre, float plus) {
  if (minus > 0 && centre > 0 && plus > 0) {
    const double lm = std::log(minus), lc = std::log(centre), lp = std::log(plus);
    const double den = lm - 2 * lc + lp;
    if (den < 0) return std::clamp(0.5 * (lm - lp) / den, -1.0, 1.0);
  }
  const double den = double(minus) - 2.0 * centre + plus;
  if (den < 0) return std::clamp(0.5 * (minus - plus) / den, -1.0, 1.0);
  return 0;
}

// Peak, sub-pixel position and peak ratio on a (2r+1)^2 plane.
WindowResult findPeak(const float* plane, int r, double* peakX, double* peakY) {
  const int w = 2 * r + 1;
  int best = 0;
  for (int k = 1; k < w * w; ++k)
    if (plane[k] > plane[best]) best = k;
  const int px = best % w, py = best / w;
  WindowResult out;
  out.peak = plane[best];
  double fx = 0, fy = 0;
  if (px > 0 && px < w - 1) fx = subpixelOffset(plane[best - 1], plane[best], plane[best + 1]);
  if (py > 0 && py < w - 1) fy = subpixelOffset(plane[best - w], plane[best], plane[best + w]);
  *peakX = px - r + fx;
  *peakY = py - r + fy;

  // second peak: highest local maximum more than 2 px from the first
  float second = -1e30f;
  for (int y = 1; y < w - 1; ++y)
    for (int x = 1; x < w - 1; ++x) {
      if (std::abs(x - px) <= 2 && std::abs(y - py) <= 2) continue;
      const float* c = plane + y * w + x;
      const float v = *c;
      if (v <= second) continue;
      if (v >= c[-1] && v >= c[1] && v >= c[-w] && v >= c[w] && v >= c[-w - 1] && v >= c[-w + 1] &&
          v >= c[w - 1] && v >= c[w + 1])
        second = v;
    }
  if (out.peak <= 0)
    out.snr = 0;
  else
    out.snr = second > 0 ? std::min(kSnrCap, out.peak / double(second)) : kSnrCap;
  return out;
}

int floorHalf(int d) { return d >= 0 ? d / 2 : -((-d + 1) / 2); }

// Window origins of the pair for integer shift d: A at o - floor(d/2), B at A + d (symmetric).
void pairOrigins(int origin, int shift, int* oa, int* ob) {
  *oa = origin - floorHalf(shift);
  *ob = *oa + shift;
}

// Correlates window k of the field with its current integer shift; fills plane.
WindowResult evaluateWindow(const FloatImage& a, const FloatImage& b, const PivField& field,
                            int k, bool overlapCorrection, CorrelationKernel& kernel,
                            std::vector<float>& wa, std::vector<float>& wb, float* plane) {
  const int n = field.windowSize, i = k % field.nx, j = k / field.nx;
  int ax, bx, ay, by;
  pairOrigins(field.originX + i * field.step, field.shiftX[k], &ax, &bx);
  pairOrigins(field.originY + j * field.step, field.shiftY[k], &ay, &by);
  const float na = loadWindow(a, ax, ay, n, wa.data());
  const float nb = loadWindow(b, bx, by, n, wb.data());
  kernel.correlate(wa.data(), wb.data(), na, nb, overlapCorrection, plane);
  double px, py;
  WindowResult out = findPeak(plane, kernel.radius(), &px, &py);
  out.dx = field.shiftX[k] + px;
  out.dy = field.shiftY[k] + py;
  return out;
}

double medianOf(double* v, int count) {
  std::sort(v, v + count);
  return count % 2 ? v[count / 2] : 0.5 * (v[count / 2 - 1] + v[count / 2]);
}

bool usable(const PivField& f, int i, int j) {
  return i >= 0 && j >= 0 && i < f.nx && j < f.ny && f.peak[f.index(i, j)] > 0;
}

}  // namespace

void PivField::resize(int nx_, int ny_) {
  nx = nx_;
  ny = ny_;
  const size_t n = size_t(nx) * ny;
  for (auto* v : {&x, &y, &dx, &dy, &snr, &peak}) v->assign(n, 0.0);
  valid.assign(n, 0);
  shiftX.assign(n, 0);
  shiftY.assign(n, 0);
}

void checkPivInput(const GreyImage& a, const GreyImage& b, const PivOptions& o) {
  auto fail = [](const std::string& m) { throw std::invalid_argument("piv: " + m); };
  const int n = o.windowSize;
  if (n < 16 || n > 128 || (n & (n - 1)) != 0)
    fail("window size " + std::to_string(n) + " must be a power of two in [16, 128]");
  if (!(o.overlap >= 0 && o.overlap < 1)) fail("overlap must be in [0, 1)");
  if (o.passes < 1) fail("passes must be at least 1");
  if (a.width <= 0 || a.height <= 0 || a.pixels.size() != size_t(a.width) * a.height)
    fail("image A is empty or malformed");
  if (a.width != b.width || a.height != b.height)
    fail("images differ in size: " + std::to_string(a.width) + "x" + std::to_string(a.height) +
         " and " + std::to_string(b.width) + "x" + std::to_string(b.height));
  if (b.pixels.size() != size_t(b.width) * b.height) fail("image B is malformed");
  if (n > a.width || n > a.height)
    fail("window " + std::to_string(n) + " px is larger than the image " + std::to_string(a.width) +
         "x" + std::to_string(a.height));
}

PivField computePiv(const GreyImage& imageA, const GreyImage& imageB, const PivOptions& o) {
  checkPivInput(imageA, imageB, o);
  const FloatImage a = toFloat(imageA, o.backgroundThreshold);
  const FloatImage b = toFloat(imageB, o.backgroundThreshold);
  const int n = o.windowSize;
  PivField f;
  f.windowSize = n;
  f.step = std::max(1, int(std::lround(n * (1.0 - o.overlap))));
  const int nx = (a.width - n) / f.step + 1, ny = (a.height - n) / f.step + 1;
  f.resize(nx, ny);
  f.originX = (a.width - n - (nx - 1) * f.step) / 2;
  f.originY = (a.height - n - (ny - 1) * f.step) / 2;
  const int count = nx * ny;

  for (int pass = 0; pass < o.passes; ++pass) {
    for (int k = 0; k < count; ++k) {
      f.shiftX[k] = pass == 0 ? 0 : int(std::lround(f.dx[k]));
      f.shiftY[k] = pass == 0 ? 0 : int(std::lround(f.dy[k]));
    }
#pragma omp parallel
    {
      CorrelationKernel kernel(n);
      std::vector<float> wa(size_t(n) * n), wb(size_t(n) * n);
      std::vector<float> plane(size_t(kernel.planeWidth()) * kernel.planeWidth());
#pragma omp for schedule(static)
      for (int k = 0; k < count; ++k) {
        const WindowResult r =
            evaluateWindow(a, b, f, k, o.overlapCorrection, kernel, wa, wb, plane.data());
        f.dx[k] = r.dx;
        f.dy[k] = r.dy;
        f.snr[k] = r.snr;
        f.peak[k] = r.peak;
      }
    }
    const bool last = pass == o.passes - 1;
    if (!last) {
      // the predictor for the next pass: validated, outliers replaced
      applyMedianTest(f, o.medianThreshold > 0 ? o.medianThreshold : 2.0, o.medianEpsilon);
      replaceInvalid(f);
    }
  }
  for (int k = 0; k < count; ++k) {
    const int i = k % nx, j = k / nx;
    const double midX = 0.5 * (double(f.shiftX[k] - floorHalf(f.shiftX[k])) - floorHalf(f.shiftX[k]));
    const double midY = 0.5 * (double(f.shiftY[k] - floorHalf(f.shiftY[k])) - floorHalf(f.shiftY[k]));
    f.x[k] = f.originX + i * f.step + 0.5 * (n - 1) + midX;
    f.y[k] = f.originY + j * f.step + 0.5 * (n - 1) + midY;
  }
  if (o.medianThreshold > 0) {
    applyMedianTest(f, o.medianThreshold, o.medianEpsilon);
  } else {
    for (int k = 0; k < count; ++k) f.valid[k] = f.peak[k] > 0;
  }
  if (o.replaceOutliers) replaceInvalid(f);
  return f;
}

CorrelationPlane correlationPlane(const GreyImage& imageA, const GreyImage& imageB,
                                  const PivField& field, int i, int j, const PivOptions& o) {
  checkPivInput(imageA, imageB, o);
  if (i < 0 || j < 0 || i >= field.nx || j >= field.ny)
    throw std::invalid_argument("piv: window (" + std::to_string(i) + "," + std::to_string(j) +
                                ") is outside the " + std::to_string(field.nx) + "x" +
                                std::to_string(field.ny) + " window grid");
  const FloatImage a = toFloat(imageA, o.backgroundThreshold);
  const FloatImage b = toFloat(imageB, o.backgroundThreshold);
  const int n = field.windowSize;
  CorrelationKernel kernel(n);
  std::vector<float> wa(size_t(n) * n), wb(size_t(n) * n);
  CorrelationPlane out;
  out.radius = kernel.radius();
  out.values = FloatImage(kernel.planeWidth(), kernel.planeWidth());
  const int k = field.index(i, j);
  const WindowResult r = evaluateWindow(a, b, field, k, o.overlapCorrection, kernel, wa, wb,
                                        out.values.pixels.data());
  out.shiftX = field.shiftX[k];
  out.shiftY = field.shiftY[k];
  out.peakX = r.dx - out.shiftX;
  out.peakY = r.dy - out.shiftY;
  return out;
}

int applyMedianTest(PivField& f, double threshold, double epsilon) {
  std::vector<uint8_t> valid(f.size(), 0);
  int flagged = 0;
  for (int j = 0; j < f.ny; ++j)
    for (int i = 0; i < f.nx; ++i) {
      const int k = f.index(i, j);
      if (!usable(f, i, j)) {
        ++flagged;
        continue;
      }
      // neighbours, mirrored through (i, j) where missing
      double u[8], v[8];
      int count = 0;
      for (int dj = -1; dj <= 1; ++dj)
        for (int di = -1; di <= 1; ++di) {
          if (di == 0 && dj == 0) continue;
          if (usable(f, i + di, j + dj)) {
            const int q = f.index(i + di, j + dj);
            u[count] = f.dx[q];
            v[count++] = f.dy[q];
          } else if (usable(f, i - di, j - dj)) {
            const int q = f.index(i - di, j - dj);
            u[count] = 2 * f.dx[k] - f.dx[q];
            v[count++] = 2 * f.dy[k] - f.dy[q];
          }
        }
      if (count < 2) {
        valid[k] = 1;
        continue;
      }
      double ru[8], rv[8];
      const double mu = medianOf(u, count), mv = medianOf(v, count);
      for (int c = 0; c < count; ++c) {
        ru[c] = std::abs(u[c] - mu);
        rv[c] = std::abs(v[c] - mv);
      }
      const double residualU = std::abs(f.dx[k] - mu) / (medianOf(ru, count) + epsilon);
      const double residualV = std::abs(f.dy[k] - mv) / (medianOf(rv, count) + epsilon);
      if (residualU > threshold || residualV > threshold)
        ++flagged;
      else
        valid[k] = 1;
    }
  f.valid = valid;
  return flagged;
}

void replaceInvalid(PivField& f) {
  const std::vector<double> dx = f.dx, dy = f.dy;
  for (int j = 0; j < f.ny; ++j)
    for (int i = 0; i < f.nx; ++i) {
      const int k = f.index(i, j);
      if (f.valid[k]) continue;
      double u[8], v[8];
      int count = 0;
      for (int dj = -1; dj <= 1; ++dj)
        for (int di = -1; di <= 1; ++di) {
          const int ii = i + di, jj = j + dj;
          if ((di == 0 && dj == 0) || ii < 0 || jj < 0 || ii >= f.nx || jj >= f.ny) continue;
          const int q = f.index(ii, jj);
          if (!f.valid[q]) continue;
          u[count] = dx[q];
          v[count++] = dy[q];
        }
      if (count == 0) continue;
      f.dx[k] = medianOf(u, count);
      f.dy[k] = medianOf(v, count);
    }
}

PivField averageFields(const std::vector<PivField>& fields) {
  if (fields.empty()) return {};
  PivField out;
  const PivField& first = fields.front();
  out.windowSize = first.windowSize;
  out.step = first.step;
  out.originX = first.originX;
  out.originY = first.originY;
  out.resize(first.nx, first.ny);
  for (const PivField& f : fields) {
    if (f.nx != first.nx || f.ny != first.ny)
      throw std::invalid_argument("piv: fields to average have different window grids");
    for (size_t k = 0; k < f.size(); ++k) {
      if (!f.valid[k]) continue;
      out.x[k] += f.x[k];
      out.y[k] += f.y[k];
      out.dx[k] += f.dx[k];
      out.dy[k] += f.dy[k];
      out.peak[k] += f.peak[k];
      out.snr[k] += 1;
    }
  }
  for (size_t k = 0; k < out.size(); ++k) {
    const double c = out.snr[k];
    out.valid[k] = c > 0;
    const int i = int(k) % out.nx, j = int(k) / out.nx;
    if (c > 0) {
      for (auto* v : {&out.x, &out.y, &out.dx, &out.dy, &out.peak}) (*v)[k] /= c;
    } else {
      out.x[k] = out.originX + i * out.step + 0.5 * (out.windowSize - 1);
      out.y[k] = out.originY + j * out.step + 0.5 * (out.windowSize - 1);
    }
  }
  return out;
}

}  // namespace vibrobed::sim
