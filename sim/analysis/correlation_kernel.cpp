// FFT cross-correlation of interrogation windows (thesis eq. 3.1, §3.2.2). A split-format radix-2
// FFT whose butterflies run along whole rows, so the inner loops vectorise over columns.
#include "sim/analysis/correlation_kernel.h"

#include <cassert>
#include <cmath>

namespace vibrobed::sim {
namespace {

// Design note. Both windows go into one complex plane, z = a + i b, of size M = 2N with the
// windows in the top-left N x N corner (zero padding). The forward transform is decimation in
// frequency (natural order in, bit-reversed out) along rows, a transpose, then along the other
// axis; the inverse is decimation in time (bit-reversed in, natural out), so no permutation is
// ever done: the spectrum product is pointwise and only needs the position of -k, from a table.
// The zero half of each axis makes the first forward stage a plain copy-times-twiddle.

// Decimation-in-frequency FFT along the row index of an m x m plane, for the first `cols` columns.
// halfZero: rows m/2 .. m-1 are known to be zero on input (they need not be initialised).
void forwardAlongRows(float* re, float* im, int m, int cols, const float* twr, const float* twi,
                      bool halfZero) {
  for (int len = m; len >= 2; len >>= 1) {
    const int half = len >> 1, tstep = m / len;
    for (int start = 0; start < m; start += len) {
      for (int k = 0; k < half; ++k) {
        const float wr = twr[k * tstep], wi = twi[k * tstep];
        float* __restrict xr = re + size_t(start + k) * m;
        float* __restrict xi = im + size_t(start + k) * m;
        float* __restrict yr = re + size_t(start + k + half) * m;
        float* __restrict yi = im + size_t(start + k + half) * m;
        if (halfZero && len == m) {
          for (int c = 0; c < cols; ++c) {
            yr[c] = xr[c] * wr - xi[c] * wi;
            yi[c] = xr[c] * wi + xi[c] * wr;
          }
          continue;
        }
        for (int c = 0; c < cols; ++c) {
          const float ar = xr[c], ai = xi[c], br = yr[c], bi = yi[c];
          xr[c] = ar + br;
          xi[c] = ai + bi;
          const float dr = ar - br, di = ai - bi;
          yr[c] = dr * wr - di * wi;
          yi[c] = dr * wi + di * wr;
        }
      }
    }
  }
}

// Decimation-in-time inverse FFT (unnormalised) along the row index, bit-reversed rows in.
void inverseAlongRows(float* re, float* im, int m, int cols, const float* twr, const float* twi) {
  for (int len = 2; len <= m; len <<= 1) {
    const int half = len >> 1, tstep = m / len;
    for (int start = 0; start < m; start += len) {
      for (int k = 0; k < half; ++k) {
        const float wr = twr[k * tstep], wi = -twi[k * tstep];
        float* __restrict xr = re + size_t(start + k) * m;
        float* __restrict xi = im + size_t(start + k) * m;
        float* __restrict yr = re + size_t(start + k + half) * m;
        float* __restrict yi = im + size_t(start + k + half) * m;
        for (int c = 0; c < cols; ++c) {
          const float tr = yr[c] * wr - yi[c] * wi, ti = yr[c] * wi + yi[c] * wr;
          const float ar = xr[c], ai = xi[c];
          yr[c] = ar - tr;
          yi[c] = ai - ti;
          xr[c] = ar + tr;
          xi[c] = ai + ti;
        }
      }
    }
  }
}

int reverseBits(int v, int bits) {
  int r = 0;
  for (int b = 0; b < bits; ++b) r |= ((v >> b) & 1) << (bits - 1 - b);
  return r;
}

}  // namespace

CorrelationKernel::CorrelationKernel(int windowSize) : n_(windowSize), m_(2 * windowSize) {
  assert(n_ >= 4 && (n_ & (n_ - 1)) == 0 && "window size must be a power of two");
  const int m = m_;
  int bits = 0;
  while ((1 << bits) < m) ++bits;
  twRe_.resize(m / 2);
  twIm_.resize(m / 2);
  for (int k = 0; k < m / 2; ++k) {
    const double phi = -2.0 * M_PI * k / m;
    twRe_[k] = float(std::cos(phi));
    twIm_[k] = float(std::sin(phi));
  }
  negative_.resize(m);
  for (int p = 0; p < m; ++p) negative_[p] = reverseBits((m - reverseBits(p, bits)) % m, bits);
  re_.assign(size_t(m) * m, 0.f);
  im_.assign(size_t(m) * m, 0.f);
  re2_.assign(size_t(m) * m, 0.f);
  im2_.assign(size_t(m) * m, 0.f);
  const int r = radius(), w = planeWidth();
  areaFactor_.resize(size_t(w) * w);
  for (int sy = -r; sy <= r; ++sy)
    for (int sx = -r; sx <= r; ++sx)
      areaFactor_[size_t(sy + r) * w + (sx + r)] =
          float(double(n_) * n_ / (double(n_ - std::abs(sx)) * (n_ - std::abs(sy))));
}

void CorrelationKernel::correlate(const float* a, const float* b, float normA, float normB,
                                  bool overlapCorrection, float* plane) {
  const int n = n_, m = m_, r = radius(), w = planeWidth();
  float* re = re_.data();
  float* im = im_.data();
  float* re2 = re2_.data();
  float* im2 = im2_.data();

  // forward transform of z = a + i b, rows then (transposed) columns
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) {
      re[size_t(y) * m + x] = a[y * n + x];
      im[size_t(y) * m + x] = b[y * n + x];
    }
  forwardAlongRows(re, im, m, n, twRe_.data(), twIm_.data(), true);
  for (int y = 0; y < m; ++y)
    for (int x = 0; x < n; ++x) {
      re2[size_t(x) * m + y] = re[size_t(y) * m + x];
      im2[size_t(x) * m + y] = im[size_t(y) * m + x];
    }
  forwardAlongRows(re2, im2, m, m, twRe_.data(), twIm_.data(), true);

  // split the spectra of a and b (Hermitian symmetry) and form conj(A) B (times 4)
  const int* neg = negative_.data();
  for (int p = 0; p < m; ++p) {
    const float* zr = re2 + size_t(p) * m;
    const float* zi = im2 + size_t(p) * m;
    const float* nr = re2 + size_t(neg[p]) * m;
    const float* ni = im2 + size_t(neg[p]) * m;
    float* pr = re + size_t(p) * m;
    float* pi = im + size_t(p) * m;
    for (int q = 0; q < m; ++q) {
      const int qn = neg[q];
      const float ar = zr[q] + nr[qn], ai = zi[q] - ni[qn];
      const float br = zi[q] + ni[qn], bi = nr[qn] - zr[q];
      pr[q] = ar * br + ai * bi;
      pi[q] = ar * bi - ai * br;
    }
  }

  // inverse transform, keeping only the columns |sx| <= N/2 (rotated to 0 .. N) after the transpose
  inverseAlongRows(re, im, m, m, twRe_.data(), twIm_.data());
  for (int sx = -r; sx <= r; ++sx) {
    const float* srcR = re + size_t((sx + m) % m) * m;
    const float* srcI = im + size_t((sx + m) % m) * m;
    for (int y = 0; y < m; ++y) {
      re2[size_t(y) * m + (sx + r)] = srcR[y];
      im2[size_t(y) * m + (sx + r)] = srcI[y];
    }
  }
  inverseAlongRows(re2, im2, m, w, twRe_.data(), twIm_.data());

  // normalise: FFT scale 4 M^2, window norms, optionally the overlap area
  const float norm = normA * normB;
  const float scale = norm > 0 ? 1.f / (4.f * float(m) * float(m) * norm) : 0.f;
  for (int sy = -r; sy <= r; ++sy) {
    const float* src = re2 + size_t((sy + m) % m) * m;
    float* dst = plane + size_t(sy + r) * w;
    const float* area = areaFactor_.data() + size_t(sy + r) * w;
    if (overlapCorrection)
      for (int x = 0; x < w; ++x) dst[x] = src[x] * scale * area[x];
    else
      for (int x = 0; x < w; ++x) dst[x] = src[x] * scale;
  }
}

}  // namespace vibrobed::sim
