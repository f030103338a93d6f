// The AVX-512 pair passes (sim/dem/contacts_wide.h): passes 1 and 2 of sim/dem/contacts.cpp, eight
// entries or contacts at a time. Compiled with -mavx512f -mavx512dq -ffp-contract=off
// (sim/CMakeLists.txt), called only when the CPU has both. Everything they call is inlined into the flattened kernels, and the lane
// types (lanes8 in contact_law.h) exist only here, so no AVX-512 code reaches a shared symbol.
#include <immintrin.h>

#include <algorithm>

#include "sim/dem/contact_law.h"
#include "sim/dem/contacts_wide.h"

namespace vibrobed::sim {

namespace {

using lanes8::V3;
using lanes8::Vd;

constexpr int kLanes = 8;

// the (x, y, z) rows r[0..7] of base as three vectors: eight masked row loads and a transpose,
// cheaper than three hardware gathers (masked loads read only the three doubles of each row)
inline V3 rows3(const double* base, const std::int32_t* r) {
  // rows a and b in the lower and upper halves of one vector (lanes 0-2 and 4-6)
  const auto pair = [&](int a, int b) {
    const __m512d lower = _mm512_maskz_loadu_pd(0x07, base + 3 * static_cast<long>(r[a]));
    return _mm512_mask_loadu_pd(lower, 0x70, base + 3 * static_cast<long>(r[b]) - 4);
  };
  const __m512d z0 = pair(0, 4), z1 = pair(1, 5), z2 = pair(2, 6), z3 = pair(3, 7);
  const __m512d t0 = _mm512_maskz_unpacklo_pd(0xFF, z0, z1), t1 = _mm512_maskz_unpackhi_pd(0xFF, z0, z1);  // x0 x1 z0 z1 | x4 x5 z4 z5 ; y..
  const __m512d t2 = _mm512_maskz_unpacklo_pd(0xFF, z2, z3), t3 = _mm512_maskz_unpackhi_pd(0xFF, z2, z3);
  const __m512i lo = _mm512_setr_epi64(0, 1, 8, 9, 4, 5, 12, 13), hi = _mm512_setr_epi64(2, 3, 10, 11, 6, 7, 14, 15);
  return {Vd(_mm512_permutex2var_pd(t0, lo, t2)), Vd(_mm512_permutex2var_pd(t1, lo, t3)), Vd(_mm512_permutex2var_pd(t0, hi, t2))};
}
// base[idx[l]] in lane l (one hardware gather)
inline Vd gather1(const double* base, __m256i idx) { return Vd(_mm512_mask_i32gather_pd(_mm512_setzero_pd(), 0xFF, idx, base, 8)); }

template <bool kHistory, bool kOnePair>
__attribute__((flatten)) double pass(const PairPassArrays& a) {
  const double* pos = a.position;
  const double* vel = a.velocity;
  const double* omega = a.angularVelocity;
  const double* rad = a.radius;
  double* hist = a.history;
  const int nTouch = a.nTouch;
  const auto broadcast = [](const PairParameters& p) {
    return LawParameters<Vd>{Vd{} + p.normalStiffness,  Vd{} + p.tangentialStiffness, Vd{} + p.normalDamping,
                             Vd{} + p.tangentialDamping, Vd{} + p.friction,
                             Vd{} + p.negativeTangentialCompliance};
  };
  const LawParameters<Vd> onePair = broadcast(a.pairs[0]);
  Vd maxOverlap = Vd{} + 0.0, maxDiameter = Vd{} + 1.0;
  int i = -1;
  double fi[3] = {0, 0, 0}, ti[3] = {0, 0, 0};
  alignas(64) std::int32_t laneI[kLanes], laneJ[kLanes], laneK[kLanes];
  alignas(64) double fx[kLanes], fy[kLanes], fz[kLanes], ax[kLanes], ay[kLanes], az[kLanes];
  alignas(64) double hx[kLanes], hy[kLanes], hz[kLanes], riL[kLanes], rjL[kLanes];
  for (int c = 0; c < nTouch; c += kLanes) {
    const int nLanes = std::min(kLanes, nTouch - c);
    for (int l = 0; l < kLanes; ++l) {  // a short last group repeats its last contact
      const int cl = c + std::min(l, nLanes - 1);
      laneI[l] = a.owner[cl];
      laneK[l] = a.entry[cl];
      laneJ[l] = a.partner[laneK[l]];
    }
    const __m256i iIdx = _mm256_load_si256(reinterpret_cast<const __m256i*>(laneI));
    const __m256i jIdx = _mm256_load_si256(reinterpret_cast<const __m256i*>(laneJ));
    const __m256i kIdx = _mm256_load_si256(reinterpret_cast<const __m256i*>(laneK));
    // the same operations as the two-lane pass, in the same order (a copy: sharing these lines as a
    // template measured 1-5 % slower; Step.WidePairPassMatchesTwoLanePassBitForBit guards the two)
    const V3 d = rows3(pos, laneJ) - rows3(pos, laneI);
    const Vd ri = gather1(rad, iIdx), rj = gather1(rad, jIdx);
    const Vd sum = ri + rj;
    const Vd dist = squareRoot(norm2(d));
    const V3 n = (1.0 / dist) * d;  // eq. 2.3
    const Vd overlap = sum - dist;
    const Vd diameter = 2.0 * select(rj < ri, rj, ri);
    const auto larger = overlap * maxDiameter > maxOverlap * diameter;
    maxOverlap = select(larger, overlap, maxOverlap);
    maxDiameter = select(larger, diameter, maxDiameter);
    const V3 vRel = rows3(vel, laneI) - rows3(vel, laneJ) + cross(ri * rows3(omega, laneI) + rj * rows3(omega, laneJ), n);
    LawParameters<Vd> p = onePair;
    if (!kOnePair) {
      double q[6][kLanes];
      for (int l = 0; l < kLanes; ++l) {
        const PairParameters& pl = a.pairs[a.species[laneI[l]] * a.nSpecies + a.species[laneJ[l]]];
        q[0][l] = pl.normalStiffness, q[1][l] = pl.tangentialStiffness, q[2][l] = pl.normalDamping;
        q[3][l] = pl.tangentialDamping, q[4][l] = pl.friction, q[5][l] = pl.negativeTangentialCompliance;
      }
      Vd* field[6] = {&p.kn, &p.kt, &p.cn, &p.ct, &p.mu, &p.negInvKt};
      for (int f = 0; f < 6; ++f) *field[f] = Vd(_mm512_loadu_pd(q[f]));
    }
    const Vd sqrtM = gather1(a.sqrtReducedMass, kIdx);
    V3 xi{};
    if (kHistory) {
      xi = rows3(hist, laneK);
    }
    const V3 f = contactLawT<kHistory>(p, n, overlap, vRel, sqrtM, xi, a.dt);
    const V3 arm = cross(n, f);
    _mm512_store_pd(fx, __m512d(f.x));
    _mm512_store_pd(fy, __m512d(f.y));
    _mm512_store_pd(fz, __m512d(f.z));
    if (kHistory) {
      _mm512_store_pd(ax, __m512d(arm.x));
      _mm512_store_pd(ay, __m512d(arm.y));
      _mm512_store_pd(az, __m512d(arm.z));
      _mm512_store_pd(hx, __m512d(xi.x));
      _mm512_store_pd(hy, __m512d(xi.y));
      _mm512_store_pd(hz, __m512d(xi.z));
      _mm512_store_pd(riL, __m512d(ri));
      _mm512_store_pd(rjL, __m512d(rj));
    }
    // the forces, contact by contact in list order (as the two-lane pass sums them)
    for (int l = 0; l < nLanes; ++l) {
      const int il = laneI[l], jl = laneJ[l];
      if (il != i) {
        if (i >= 0)
          for (int e = 0; e < 3; ++e) a.force[3 * i + e] += fi[e], a.torque[3 * i + e] += ti[e];
        i = il;
        fi[0] = fi[1] = fi[2] = 0;
        ti[0] = ti[1] = ti[2] = 0;
      }
      fi[0] += fx[l], fi[1] += fy[l], fi[2] += fz[l];
      double* fj = a.force + 3 * jl;
      fj[0] -= fx[l], fj[1] -= fy[l], fj[2] -= fz[l];
      if (kHistory) {
        double* h = hist + 3 * laneK[l];
        h[0] = hx[l], h[1] = hy[l], h[2] = hz[l];
        ti[0] += riL[l] * ax[l], ti[1] += riL[l] * ay[l], ti[2] += riL[l] * az[l];
        double* tj = a.torque + 3 * jl;
        tj[0] += rjL[l] * ax[l], tj[1] += rjL[l] * ay[l], tj[2] += rjL[l] * az[l];
      }
    }
  }
  if (i >= 0)
    for (int e = 0; e < 3; ++e) a.force[3 * i + e] += fi[e], a.torque[3 * i + e] += ti[e];
  double best = 0;
  for (int l = 0; l < kLanes; ++l) best = std::max(best, maxOverlap[l] / maxDiameter[l]);
  return best;
}

}  // namespace

// Pass 1 eight entries at a time. The entries run over all owners in one stream (NeighborList::
// owner), so the lanes stay full although an owner has only ~5 entries in a settled bed.
__attribute__((flatten)) int touchPassAvx512(const TouchPassArrays& a) {
  const double* pos = a.position;
  const bool history = a.touched != nullptr;
  int nTouch = 0;
  int k = a.begin;
  const __m512i step = _mm512_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7, 0, 0, 0, 0, 0, 0, 0, 0);
  for (; k + kLanes <= a.end; k += kLanes) {
    const std::int32_t* j = a.partner + k;
    const std::int32_t* i = a.owner + k;
    const V3 d = rows3(pos, j) - rows3(pos, i);  // x_j - x_i
    const __mmask8 touch = _mm512_cmp_pd_mask(__m512d(norm2(d)), _mm512_loadu_pd(a.touchDistance2 + k), _CMP_LT_OQ);
    // the touching entries and their owners, packed to the front and stored as whole vectors
    // (the arrays have sixteen entries of room past the end; the maskz forms with all-ones masks
    // avoid the undefined upper halves GCC 12 warns about)
    const __m512i kVec = _mm512_add_epi32(_mm512_set1_epi32(k), step);
    const __m512i iVec = _mm512_maskz_loadu_epi32(0x00FF, i);
    _mm512_storeu_si512(a.entry + nTouch, _mm512_maskz_compress_epi32(touch, kVec));
    _mm512_storeu_si512(a.ownerOut + nTouch, _mm512_maskz_compress_epi32(touch, iVec));
    nTouch += __builtin_popcount(touch);
    if (history) {
      const __m512i was = _mm512_maskz_cvtepu8_epi64(0xFF, _mm_loadl_epi64(reinterpret_cast<const __m128i*>(a.touched + k)));
      const unsigned broken = _mm512_test_epi64_mask(was, was) & ~touch;
      _mm_storel_epi64(reinterpret_cast<__m128i*>(a.touched + k), _mm512_mask_cvtepi64_epi8(_mm_setzero_si128(), 0xFF, _mm512_maskz_set1_epi64(touch, 1)));
      for (unsigned b = broken; b; b &= b - 1) {  // contact broken: spring released (rare)
        double* h = a.history + 3 * static_cast<long>(k + __builtin_ctz(b));
        h[0] = h[1] = h[2] = 0;
      }
    }
  }
  for (; k < a.end; ++k) {  // the last few entries, as the scalar pass
    const int i = a.owner[k], j = a.partner[k];
    const double dx = pos[3 * j] - pos[3 * i], dy = pos[3 * j + 1] - pos[3 * i + 1], dz = pos[3 * j + 2] - pos[3 * i + 2];
    const bool touch = dx * dx + dy * dy + dz * dz < a.touchDistance2[k];
    a.entry[nTouch] = k;
    a.ownerOut[nTouch] = i;
    nTouch += touch;
    if (history) {
      const std::uint8_t was = a.touched[k];
      a.touched[k] = touch;
      if (was > touch) {
        double* h = a.history + 3 * static_cast<long>(k);
        h[0] = h[1] = h[2] = 0;
      }
    }
  }
  return nTouch;
}

double pairPassAvx512(const PairPassArrays& a) {
  if (a.history) return a.onePair ? pass<true, true>(a) : pass<true, false>(a);
  return a.onePair ? pass<false, true>(a) : pass<false, false>(a);
}

}  // namespace vibrobed::sim
