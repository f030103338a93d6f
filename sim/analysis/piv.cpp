// PIV on an image pair (thesis chapter 3 §3.2): window grid, multi-pass symmetric window shifting,
// sub-pixel peak fit and peak ratio, normalised median test, replacement and time averaging.
#include "sim/analysis/piv.h"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "sim/analysis/correlation_kernel.h"

namespace vibrobed::sim {
namespace {

constexpr double kSnrCap = 1000.0;  // peak ratio reported when no second peak exists

struct WindowResult {
  double x = 0, y = 0, dx = 0, dy = 0, snr = 0, peak = 0;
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

// Quintic B-spline interpolation (Unser 1999; accurate sub-pixel image shifts for PIV, Astarita &
// Cardone 2005): coefficients prefiltered once per image, then 6 x 6 weights per sample.
constexpr double kSplinePoles[2] = {-0.43057534709997379, -0.04309628820326465};

void prefilterLine(float* c, int n, int stride) {
  if (n < 2) return;
  for (double z : kSplinePoles) {
    const float gain = float((1 - z) * (1 - 1 / z));
    for (int k = 0; k < n; ++k) c[k * stride] *= gain;
    double sum = c[0], zk = z;
    for (int k = 1; k < std::min(n, 30); ++k, zk *= z) sum += zk * c[k * stride];
    c[0] = float(sum);
    for (int k = 1; k < n; ++k) c[k * stride] += float(z * c[(k - 1) * stride]);
    c[(n - 1) * stride] = float(z / (z * z - 1) * (z * c[(n - 2) * stride] + c[(n - 1) * stride]));
    for (int k = n - 2; k >= 0; --k) c[k * stride] = float(z * (c[(k + 1) * stride] - c[k * stride]));
  }
}

FloatImage splineCoefficients(const FloatImage& img) {
  FloatImage c = img;
  for (int y = 0; y < c.height; ++y) prefilterLine(c.pixels.data() + size_t(y) * c.width, c.width, 1);
  for (int x = 0; x < c.width; ++x) prefilterLine(c.pixels.data() + x, c.height, c.width);
  return c;
}

// weights of coefficients ix-2 .. ix+3 for a sample at ix + t, t in [0, 1)
void splineWeights(double t, double w[6]) {
  for (int q = 0; q < 6; ++q) {
    const double x = std::abs(t + 2 - q);
    double v = 0;
    if (x < 3) v += std::pow(3 - x, 5);
    if (x < 2) v -= 6 * std::pow(2 - x, 5);
    if (x < 1) v += 15 * std::pow(1 - x, 5);
    w[q] = v / 120;
  }
}

// Sample of the spline with coefficients c at (x, y), indices clamped to the image.
float sampleSpline(const FloatImage& c, double x, double y) {
  const int ix = int(std::floor(x)), iy = int(std::floor(y));
  double wx[6], wy[6];
  splineWeights(x - ix, wx);
  splineWeights(y - iy, wy);
  double sum = 0;
  for (int r = 0; r < 6; ++r) {
    const int yy = std::clamp(iy - 2 + r, 0, c.height - 1);
    const float* row = c.pixels.data() + size_t(yy) * c.width;
    double rs = 0;
    for (int q = 0; q < 6; ++q) rs += wx[q] * row[std::clamp(ix - 2 + q, 0, c.width - 1)];
    sum += wy[r] * rs;
  }
  return float(sum);
}

// Displacement predictor u(x, y), bilinear between the window centres of the grid.
void predictAt(const PivField& f, const std::vector<double>& px, const std::vector<double>& py,
               double x, double y, double* u, double* v) {
  const double gx = (x - f.originX - 0.5 * (f.windowSize - 1)) / f.step;
  const double gy = (y - f.originY - 0.5 * (f.windowSize - 1)) / f.step;
  const double cx = std::clamp(gx, 0.0, double(f.nx - 1)), cy = std::clamp(gy, 0.0, double(f.ny - 1));
  const int i0 = std::min(int(cx), std::max(0, f.nx - 2)), j0 = std::min(int(cy), std::max(0, f.ny - 2));
  const int i1 = std::min(i0 + 1, f.nx - 1), j1 = std::min(j0 + 1, f.ny - 1);
  const double tx = cx - i0, ty = cy - j0;
  auto lerp2 = [&](const std::vector<double>& q) {
    const double top = (1 - tx) * q[f.index(i0, j0)] + tx * q[f.index(i1, j0)];
    const double bottom = (1 - tx) * q[f.index(i0, j1)] + tx * q[f.index(i1, j1)];
    return (1 - ty) * top + ty * bottom;
  };
  *u = lerp2(px);
  *v = lerp2(py);
}

// 3 x 3 box filter of the predictor: deforming by a noisy field would add its noise back.
void smoothPredictor(PivField& f) {
  const std::vector<double> px = f.predictX, py = f.predictY;
  for (int j = 0; j < f.ny; ++j)
    for (int i = 0; i < f.nx; ++i) {
      double sx = 0, sy = 0;
      int count = 0;
      for (int jj = std::max(0, j - 1); jj <= std::min(f.ny - 1, j + 1); ++jj)
        for (int ii = std::max(0, i - 1); ii <= std::min(f.nx - 1, i + 1); ++ii) {
          sx += px[f.index(ii, jj)];
          sy += py[f.index(ii, jj)];
          ++count;
        }
      f.predictX[f.index(i, j)] = sx / count;
      f.predictY[f.index(i, j)] = sy / count;
    }
}

// Windows of vector k around centre (cx, cy): A sampled at x - u/2, B at x + u/2 from the spline
// coefficients a, b, with u the predictor of k (or, with deform, interpolated at each pixel x);
// mean subtracted, norms returned.
void loadShiftedWindows(const FloatImage& a, const FloatImage& b, const PivField& f, int k,
                        bool deform, double cx, double cy, float* wa, float* wb, float* normA,
                        float* normB) {
  const int n = f.windowSize;
  const double h = 0.5 * (n - 1);
  double sa = 0, sb = 0;
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) {
      const double px = cx - h + x, py = cy - h + y;
      double u = f.predictX[k], v = f.predictY[k];
      if (deform) predictAt(f, f.predictX, f.predictY, px, py, &u, &v);
      const float va = sampleSpline(a, px - 0.5 * u, py - 0.5 * v);
      const float vb = sampleSpline(b, px + 0.5 * u, py + 0.5 * v);
      wa[y * n + x] = va;
      wb[y * n + x] = vb;
      sa += va;
      sb += vb;
    }
  const float ma = float(sa / (n * n)), mb = float(sb / (n * n));
  double qa = 0, qb = 0;
  for (int k = 0; k < n * n; ++k) {
    wa[k] -= ma;
    wb[k] -= mb;
    qa += double(wa[k]) * wa[k];
    qb += double(wb[k]) * wb[k];
  }
  *normA = float(std::sqrt(qa));
  *normB = float(std::sqrt(qb));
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

// Least-squares fit of ln R = c0 + c1 x + c2 y + c3 x^2 + c4 x y + c5 y^2 to the 3 x 3 values around
// the integer peak (x, y in -1, 0, 1); its maximum, if the quadratic has one within 1 px, in *fx, *fy.
// The normal equations of the 3 x 3 grid decouple into the closed forms below.
bool gaussian2dOffset(const float* plane, int w, int best, double* fx, double* fy) {
  double s = 0, sx = 0, sy = 0, sxy = 0, sxx = 0, syy = 0;
  for (int j = -1; j <= 1; ++j)
    for (int i = -1; i <= 1; ++i) {
      const float v = plane[best + j * w + i];
      if (!(v > 0)) return false;
      const double l = std::log(v);
      s += l, sx += i * l, sy += j * l, sxy += i * j * l, sxx += i * i * l, syy += j * j * l;
    }
  const double c1 = sx / 6, c2 = sy / 6, c4 = sxy / 4, c3 = sxx / 2 - s / 3, c5 = syy / 2 - s / 3;
  const double det = 4 * c3 * c5 - c4 * c4;  // of the Hessian [2c3 c4; c4 2c5]
  if (!(c3 < 0) || !(det > 0)) return false;
  const double x = (c4 * c2 - 2 * c5 * c1) / det, y = (c4 * c1 - 2 * c3 * c2) / det;
  if (!(std::abs(x) <= 1) || !(std::abs(y) <= 1)) return false;
  *fx = x;
  *fy = y;
  return true;
}

// Length of [k - 0.5, k + 0.5] inside [lo, hi] and the centre of that part.
double cellOverlap(int k, double lo, double hi, double* centre) {
  const double a = std::max(k - 0.5, lo), b = std::min(k + 0.5, hi);
  *centre = 0.5 * (a + b);
  return std::max(0.0, b - a);
}

// Self-centred centroid (PeakFit::Centroid): the plane, read as constant over each pixel, is
// averaged over the square [c - h, c + h]^2, and c is moved to that centroid until it stays put.
// A constant added to the plane does not move the fixed point (the square is symmetric about c),
// so the floor subtracted below only keeps the weights positive. Starting from the 3-point
// estimate in *peakX, *peakY; left there if the square leaves the plane.
void centroidPeak(const float* plane, int r, int px, int py, double h, double* peakX, double* peakY) {
  const int w = 2 * r + 1, reach = int(std::ceil(h)) + 2;
  if (px - reach < 0 || py - reach < 0 || px + reach >= w || py + reach >= w) return;
  float floor = plane[py * w + px];
  for (int y = py - reach; y <= py + reach; ++y)
    for (int x = px - reach; x <= px + reach; ++x) floor = std::min(floor, plane[y * w + x]);
  double cx = *peakX + r, cy = *peakY + r;
  double wx[72], xc[72], wy[72], yc[72];  // 2 h + 2 <= N / 2 + 2 cells
  for (int it = 0; it < 50; ++it) {
    if (cx - h < px - reach + 0.5 || cx + h > px + reach - 0.5 || cy - h < py - reach + 0.5 ||
        cy + h > py + reach - 0.5)
      return;  // wandered off the peak
    const int x0 = int(std::floor(cx - h + 0.5)), x1 = int(std::ceil(cx + h - 0.5));
    const int y0 = int(std::floor(cy - h + 0.5)), y1 = int(std::ceil(cy + h - 0.5));
    for (int x = x0; x <= x1; ++x) wx[x - x0] = cellOverlap(x, cx - h, cx + h, &xc[x - x0]);
    for (int y = y0; y <= y1; ++y) wy[y - y0] = cellOverlap(y, cy - h, cy + h, &yc[y - y0]);
    double s = 0, sx = 0, sy = 0;
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) {
        const double q = wx[x - x0] * wy[y - y0] * (plane[y * w + x] - floor);
        s += q;
        sx += q * xc[x - x0];
        sy += q * yc[y - y0];
      }
    if (!(s > 0)) return;
    const double nx = sx / s, ny = sy / s, move = std::abs(nx - cx) + std::abs(ny - cy);
    cx = nx;
    cy = ny;
    if (move < 1e-4) break;  // px, two orders below the estimate's own error
  }
  *peakX = cx - r;  // settled, or the last step of a slow approach to it
  *peakY = cy - r;
}

// Peak, sub-pixel position (3-point fit, the 2-D fit, or the centroid started from the 3-point fit) and peak ratio on a
// (2r+1)^2 plane.
WindowResult findPeak(const float* plane, int r, PeakFit fit, double centroidRadius, double* peakX,
                      double* peakY) {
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
  if (fit == PeakFit::Gaussian2D && px > 0 && px < w - 1 && py > 0 && py < w - 1)
    gaussian2dOffset(plane, w, best, &fx, &fy);  // keeps the 3-point values if it has no maximum
  *peakX = px - r + fx;
  *peakY = py - r + fy;
  if (fit == PeakFit::Centroid) centroidPeak(plane, r, px, py, centroidRadius, peakX, peakY);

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

// Window origins of the pair for integer shift d: A at o - floor(d/2), B at A + d (symmetric);
// a pair that would leave the image is moved inwards as a whole.
void pairOrigins(int origin, int shift, int n, int extent, int* oa, int* ob) {
  *oa = origin - floorHalf(shift);
  *ob = *oa + shift;
  const int lo = std::min(*oa, *ob), hi = std::max(*oa, *ob) + n;
  int move = 0;
  if (hi - lo <= extent) move = lo < 0 ? -lo : hi > extent ? extent - hi : 0;
  *oa += move;
  *ob += move;
}

// Correlates window k of the field with its current shift (or deformation); fills plane.
WindowResult evaluateWindow(const FloatImage& a, const FloatImage& b, const PivField& field,
                            int k, const PivOptions& o, WindowShift shift, CorrelationKernel& kernel,
                            std::vector<float>& wa, std::vector<float>& wb, float* plane) {
  const int n = field.windowSize, i = k % field.nx, j = k / field.nx;
  WindowResult out;
  float na, nb;
  double baseX, baseY;
  if (shift != WindowShift::Integer) {
    out.x = field.originX + i * field.step + 0.5 * (n - 1);
    out.y = field.originY + j * field.step + 0.5 * (n - 1);
    loadShiftedWindows(a, b, field, k, shift == WindowShift::Deform, out.x, out.y, wa.data(),
                       wb.data(), &na, &nb);
    baseX = field.predictX[k];
    baseY = field.predictY[k];
  } else {
    int ax, bx, ay, by;
    pairOrigins(field.originX + i * field.step, field.shiftX[k], n, a.width, &ax, &bx);
    pairOrigins(field.originY + j * field.step, field.shiftY[k], n, a.height, &ay, &by);
    na = loadWindow(a, ax, ay, n, wa.data());
    nb = loadWindow(b, bx, by, n, wb.data());
    out.x = 0.5 * (ax + bx) + 0.5 * (n - 1);
    out.y = 0.5 * (ay + by) + 0.5 * (n - 1);
    baseX = field.shiftX[k];
    baseY = field.shiftY[k];
  }
  kernel.correlate(wa.data(), wb.data(), na, nb, o.overlapCorrection, plane);
  double px, py;
  const WindowResult peak = findPeak(plane, kernel.radius(), o.peakFit, o.centroidRadius, &px, &py);
  out.snr = peak.snr;
  out.peak = peak.peak;
  out.dx = baseX + px;
  out.dy = baseY + py;
  return out;
}

double medianOf(double* v, int count) {
  std::sort(v, v + count);
  return count % 2 ? v[count / 2] : 0.5 * (v[count / 2 - 1] + v[count / 2]);
}

bool usable(const PivField& f, int i, int j, bool requireValid) {
  if (i < 0 || j < 0 || i >= f.nx || j >= f.ny) return false;
  const int k = f.index(i, j);
  return requireValid ? f.valid[k] != 0 : f.peak[k] > 0;
}

// The 3 x 3 neighbours of (i, j). A missing one at q is extrapolated linearly from the two grid
// points inwards of it, 2 u(q + n) - u(q + 2n), so one-sided borders see a linear field exactly.
int gatherNeighbours(const PivField& f, int i, int j, bool requireValid, double* u, double* v) {
  int count = 0;
  for (int dj = -1; dj <= 1; ++dj)
    for (int di = -1; di <= 1; ++di) {
      if (di == 0 && dj == 0) continue;
      const int qi = i + di, qj = j + dj;
      if (usable(f, qi, qj, requireValid)) {
        const int q = f.index(qi, qj);
        u[count] = f.dx[q];
        v[count++] = f.dy[q];
        continue;
      }
      const int ni = qi < 0 ? 1 : qi >= f.nx ? -1 : 0, nj = qj < 0 ? 1 : qj >= f.ny ? -1 : 0;
      if (ni == 0 && nj == 0) continue;
      if (!usable(f, qi + ni, qj + nj, requireValid) || !usable(f, qi + 2 * ni, qj + 2 * nj, requireValid))
        continue;
      const int q1 = f.index(qi + ni, qj + nj), q2 = f.index(qi + 2 * ni, qj + 2 * nj);
      u[count] = 2 * f.dx[q1] - f.dx[q2];
      v[count++] = 2 * f.dy[q1] - f.dy[q2];
    }
  return count;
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
  if (o.peakFit == PeakFit::Centroid && !(o.centroidRadius >= 1 && o.centroidRadius <= n / 4.0)) {
    char m[128];
    std::snprintf(m, sizeof m, "centroid half-width %g px must be in [1, N/4] = [1, %g] for %d px windows",
                  o.centroidRadius, n / 4.0, n);
    fail(m);
  }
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
  FloatImage splineA, splineB;

  for (int pass = 0; pass < o.passes; ++pass) {
    const WindowShift shift = pass > 0 ? o.windowShift : WindowShift::Integer;
    const bool deformed = shift != WindowShift::Integer;
    for (int k = 0; k < count; ++k) {
      f.shiftX[k] = pass == 0 ? 0 : int(std::lround(f.dx[k]));
      f.shiftY[k] = pass == 0 ? 0 : int(std::lround(f.dy[k]));
    }
    if (deformed) {
      f.predictX = f.dx;
      f.predictY = f.dy;
      if (shift == WindowShift::Deform) smoothPredictor(f);
      if (splineA.pixels.empty()) {
        splineA = splineCoefficients(a);
        splineB = splineCoefficients(b);
      }
    }
    const FloatImage& srcA = deformed ? splineA : a;
    const FloatImage& srcB = deformed ? splineB : b;
#pragma omp parallel
    {
      CorrelationKernel kernel(n);
      std::vector<float> wa(size_t(n) * n), wb(size_t(n) * n);
      std::vector<float> plane(size_t(kernel.planeWidth()) * kernel.planeWidth());
#pragma omp for schedule(static)
      for (int k = 0; k < count; ++k) {
        const WindowResult r =
            evaluateWindow(srcA, srcB, f, k, o, shift, kernel, wa, wb,
                           plane.data());
        f.x[k] = r.x;
        f.y[k] = r.y;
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
  if (o.medianThreshold > 0) {
    applyMedianTest(f, o.medianThreshold, o.medianEpsilon);
  } else {
    for (int k = 0; k < count; ++k) f.valid[k] = f.peak[k] > 0;
  }
  if (o.replaceOutliers) replaceInvalid(f);
  return f;
}

std::vector<CorrelationPlane> correlationPlanes(const GreyImage& imageA, const GreyImage& imageB,
                                                const PivField& field, const PivOptions& o,
                                                const std::vector<int>& windows) {
  checkPivInput(imageA, imageB, o);
  for (int k : windows)
    if (k < 0 || size_t(k) >= field.size())
      throw std::invalid_argument("piv: window " + std::to_string(k) + " is outside the " +
                                  std::to_string(field.nx) + "x" + std::to_string(field.ny) +
                                  " window grid");
  const WindowShift shift =
      o.passes > 1 && !field.predictX.empty() ? o.windowShift : WindowShift::Integer;
  const bool shifted = shift != WindowShift::Integer;
  FloatImage a = toFloat(imageA, o.backgroundThreshold), b = toFloat(imageB, o.backgroundThreshold);
  if (shifted) {
    a = splineCoefficients(a);
    b = splineCoefficients(b);
  }
  const int n = field.windowSize;
  std::vector<CorrelationPlane> planes(windows.size());
#pragma omp parallel
  {
    CorrelationKernel kernel(n);
    std::vector<float> wa(size_t(n) * n), wb(size_t(n) * n);
#pragma omp for schedule(static)
    for (int q = 0; q < int(windows.size()); ++q) {
      const int k = windows[q];
      CorrelationPlane& out = planes[q];
      out.radius = kernel.radius();
      out.values = FloatImage(kernel.planeWidth(), kernel.planeWidth());
      const WindowResult r = evaluateWindow(a, b, field, k, o, shift, kernel, wa,
                                            wb, out.values.pixels.data());
      out.shiftX = field.shiftX[k];
      out.shiftY = field.shiftY[k];
      out.peakX = r.dx - (shifted ? field.predictX[k] : out.shiftX);
      out.peakY = r.dy - (shifted ? field.predictY[k] : out.shiftY);
    }
  }
  return planes;
}

int applyMedianTest(PivField& f, double threshold, double epsilon) {
  std::vector<uint8_t> valid(f.size(), 0);
  int flagged = 0;
  for (int j = 0; j < f.ny; ++j)
    for (int i = 0; i < f.nx; ++i) {
      const int k = f.index(i, j);
      if (!usable(f, i, j, false)) {
        ++flagged;
        continue;
      }
      double u[8], v[8];
      const int count = gatherNeighbours(f, i, j, false, u, v);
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
  PivField before = f;
  for (int j = 0; j < f.ny; ++j)
    for (int i = 0; i < f.nx; ++i) {
      const int k = f.index(i, j);
      if (before.valid[k]) continue;
      double u[8], v[8];
      const int count = gatherNeighbours(before, i, j, true, u, v);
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
