// The first-order integration in AVX-512 lanes (sim/dem/integrate_wide.h). Compiled with
// -mavx512f -mavx512dq -ffp-contract=off (sim/CMakeLists.txt), called only when the CPU has both.
// Eight particles are 24 consecutive doubles of each (x, y, z) array, three vectors: the updates
// run on them as they lie, and only the squared displacements are regrouped per particle.
#include <immintrin.h>

#include "sim/dem/integrate_wide.h"

namespace vibrobed::sim {

namespace {

// the value of particle l (0-7) in each of its three flat slots: vector m holds slots 8m .. 8m+7,
// slot s belongs to particle s / 3 (the maskz forms here and below with all-ones masks avoid the
// undefined source GCC 12 warns about)
inline void spread(__m512d perParticle, __m512d out[3]) {
  out[0] = _mm512_maskz_permutexvar_pd(0xFF, _mm512_setr_epi64(0, 0, 0, 1, 1, 1, 2, 2), perParticle);
  out[1] = _mm512_maskz_permutexvar_pd(0xFF, _mm512_setr_epi64(2, 3, 3, 3, 4, 4, 4, 5), perParticle);
  out[2] = _mm512_maskz_permutexvar_pd(0xFF, _mm512_setr_epi64(5, 5, 6, 6, 6, 7, 7, 7), perParticle);
}

// component c of the eight particles (slots 3l + c) from the three flat vectors
inline __m512d component(const __m512d v[3], int c) {
  const __m512i lo = _mm512_setr_epi64(c, 3 + c, 6 + c, 9 + c, 12 + c, 15 + c, 18 + c, 21 + c);  // into v0|v1
  const __m512d first = _mm512_permutex2var_pd(v[0], lo, v[1]);
  const __m512d last = _mm512_maskz_permutexvar_pd(0xFF, _mm512_sub_epi64(lo, _mm512_set1_epi64(16)), v[2]);
  const __mmask8 fromLast = _mm512_cmpge_epi64_mask(lo, _mm512_set1_epi64(16));
  return _mm512_mask_blend_pd(fromLast, first, last);
}

// |d|^2 per particle, summed as dot(d, d) is: (x x + y y) + z z
inline __m512d norm2(const __m512d d[3]) {
  const __m512d s[3] = {_mm512_mul_pd(d[0], d[0]), _mm512_mul_pd(d[1], d[1]), _mm512_mul_pd(d[2], d[2])};
  return _mm512_add_pd(_mm512_add_pd(component(s, 0), component(s, 1)), component(s, 2));
}

// std::min(a, b) and std::max(a, b) lane by lane, with their choice on ties and NaN
inline __m512d minOf(__m512d a, __m512d b) { return _mm512_mask_blend_pd(_mm512_cmp_pd_mask(b, a, _CMP_LT_OQ), a, b); }
inline __m512d maxOf(__m512d a, __m512d b) { return _mm512_mask_blend_pd(_mm512_cmp_pd_mask(a, b, _CMP_LT_OQ), a, b); }

inline double minD(double a, double b) { return b < a ? b : a; }
inline double maxD(double a, double b) { return a < b ? b : a; }

// one particle as integrateParticles does it
inline void integrateOne(const IntegrateArrays& a, int i, WideBounds& b) {
  const double dtm = a.dt * a.invMass[i], dti = a.dt * a.invInertia[i];
  double d2 = 0, w2 = 0;
  for (int c = 0; c < 3; ++c) {
    const int s = 3 * i + c;
    a.velocity[s] += dtm * a.force[s];            // eq. 2.15
    a.position[s] += a.dt * a.velocity[s];        // eq. 2.16
    a.angularVelocity[s] += dti * a.torque[s];    // eq. 2.17
  }
  if (i == a.skip) return;
  double d[3], dw[3];
  for (int c = 0; c < 3; ++c) {
    d[c] = a.position[3 * i + c] - a.positionAtBuild[3 * i + c];
    dw[c] = a.position[3 * i + c] - a.wallPositionAtBuild[3 * i + c];
  }
  d2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
  w2 = dw[0] * dw[0] + dw[1] * dw[1] + dw[2] * dw[2];
  b.pair2 = maxD(b.pair2, d2);
  for (int c = 0; c < 3; ++c) b.lo[c] = minD(b.lo[c], d[c]), b.hi[c] = maxD(b.hi[c], d[c]);
  b.wall2 = maxD(b.wall2, w2);
}

}  // namespace

__attribute__((flatten)) WideBounds integrateAvx512(const IntegrateArrays& a) {
  const __m512d dt = _mm512_set1_pd(a.dt);
  const __m512d zero = _mm512_setzero_pd();
  __m512d lo[3] = {zero, zero, zero}, hi[3] = {zero, zero, zero};  // per flat slot
  __m512d pair2 = zero, wall2 = zero;                              // per particle lane
  WideBounds b;
  int i = a.begin;
  for (; i + 8 <= a.end; i += 8) {
    if (a.skip >= i && a.skip < i + 8) {  // the intruder's group, one by one
      for (int l = i; l < i + 8; ++l) integrateOne(a, l, b);
      continue;
    }
    const long s0 = 3L * i;
    __m512d dtm[3], dti[3];
    spread(_mm512_mul_pd(dt, _mm512_loadu_pd(a.invMass + i)), dtm);
    spread(_mm512_mul_pd(dt, _mm512_loadu_pd(a.invInertia + i)), dti);
    __m512d d[3], dw[3];
    for (int m = 0; m < 3; ++m) {
      const long s = s0 + 8 * m;
      const __m512d v = _mm512_add_pd(_mm512_loadu_pd(a.velocity + s), _mm512_mul_pd(dtm[m], _mm512_loadu_pd(a.force + s)));  // eq. 2.15
      const __m512d x = _mm512_add_pd(_mm512_loadu_pd(a.position + s), _mm512_mul_pd(dt, v));  // eq. 2.16
      const __m512d w = _mm512_add_pd(_mm512_loadu_pd(a.angularVelocity + s), _mm512_mul_pd(dti[m], _mm512_loadu_pd(a.torque + s)));  // eq. 2.17
      _mm512_storeu_pd(a.velocity + s, v);
      _mm512_storeu_pd(a.position + s, x);
      _mm512_storeu_pd(a.angularVelocity + s, w);
      d[m] = _mm512_sub_pd(x, _mm512_loadu_pd(a.positionAtBuild + s));
      dw[m] = _mm512_sub_pd(x, _mm512_loadu_pd(a.wallPositionAtBuild + s));
      lo[m] = minOf(lo[m], d[m]);
      hi[m] = maxOf(hi[m], d[m]);
    }
    pair2 = maxOf(pair2, norm2(d));
    wall2 = maxOf(wall2, norm2(dw));
  }
  for (; i < a.end; ++i) integrateOne(a, i, b);
  // fold the lanes in: slot s of vector m is component (8m + s) % 3
  alignas(64) double l[3][8], h[3][8], p[8], w[8];
  for (int m = 0; m < 3; ++m) _mm512_store_pd(l[m], lo[m]), _mm512_store_pd(h[m], hi[m]);
  _mm512_store_pd(p, pair2);
  _mm512_store_pd(w, wall2);
  for (int m = 0; m < 3; ++m)
    for (int s = 0; s < 8; ++s) {
      const int c = (8 * m + s) % 3;
      b.lo[c] = minD(b.lo[c], l[m][s]);
      b.hi[c] = maxD(b.hi[c], h[m][s]);
    }
  for (int s = 0; s < 8; ++s) b.pair2 = maxD(b.pair2, p[s]), b.wall2 = maxD(b.wall2, w[s]);
  return b;
}

__attribute__((flatten)) void bodyForcesAvx512(double* force, double* torque, const double* invMass, const double g[3],
                                               int begin, int end) {
  const auto one = [&](int i) {
    const double im = invMass[i];
    const double m = im > 0 ? 1.0 / im : 0.0;
    for (int c = 0; c < 3; ++c) force[3 * i + c] = im > 0 ? m * g[c] : 0.0, torque[3 * i + c] = 0;
  };
  // g in the flat slots: slot s holds component s % 3 (vector m starts at slot 8m)
  const __m512d gSlot[3] = {_mm512_setr_pd(g[0], g[1], g[2], g[0], g[1], g[2], g[0], g[1]),
                            _mm512_setr_pd(g[2], g[0], g[1], g[2], g[0], g[1], g[2], g[0]),
                            _mm512_setr_pd(g[1], g[2], g[0], g[1], g[2], g[0], g[1], g[2])};
  int i = begin;
  for (; i + 8 <= end; i += 8) {
    const __m512d im = _mm512_loadu_pd(invMass + i);
    const __mmask8 massive = _mm512_cmp_pd_mask(im, _mm512_setzero_pd(), _CMP_GT_OQ);
    __m512d m[3];
    spread(_mm512_maskz_div_pd(massive, _mm512_set1_pd(1.0), im), m);  // m = 1 / invMass, 0 where glued
    for (int q = 0; q < 3; ++q) {
      const long s = 3L * i + 8 * q;
      const __mmask8 slotMassive = _mm512_cmp_pd_mask(m[q], _mm512_setzero_pd(), _CMP_GT_OQ);  // +0, as the scalar loop, not 0 g
      _mm512_storeu_pd(force + s, _mm512_maskz_mul_pd(slotMassive, m[q], gSlot[q]));
      _mm512_storeu_pd(torque + s, _mm512_setzero_pd());
    }
  }
  for (; i < end; ++i) one(i);
}

}  // namespace vibrobed::sim
