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
// the inverse of rows3: lane l of v written to row r[l] of base, for the lanes in `lanes` (two
// rows per vector, as rows3 reads them, then masked stores of three doubles each)
inline void storeRows3(double* base, const std::int32_t* r, const V3& v, __mmask8 lanes) {
  const __m512d x = __m512d(v.x), y = __m512d(v.y), z = __m512d(v.z);
  for (int q = 0; q < 4; ++q) {  // rows q and q + 4: (x y z . x y z .)
    const __m512d xy = _mm512_permutex2var_pd(x, _mm512_setr_epi64(q, 8 + q, 0, 0, q + 4, 12 + q, 0, 0), y);
    const __m512d row = _mm512_mask_permutexvar_pd(xy, 0x44, _mm512_setr_epi64(0, 0, q, 0, 0, 0, q + 4, 0), z);
    if (lanes >> q & 1) _mm512_mask_storeu_pd(base + 3 * static_cast<long>(r[q]), 0x07, row);
    if (lanes >> (q + 4) & 1) _mm512_mask_storeu_pd(base + 3 * static_cast<long>(r[q + 4]) - 4, 0x70, row);
  }
}
// base[idx[l]] in lane l (one hardware gather)
inline Vd gather1(const double* base, __m256i idx) { return Vd(_mm512_mask_i32gather_pd(_mm512_setzero_pd(), 0xFF, idx, base, 8)); }

// the touching flags of entry k (one, or eight from k) after a touching test, and the springs of
// the contacts that broke released, as the scalar passes do (breaking is rare)
inline void markTouched(std::uint8_t* touched, double* history, int k, bool touch) {
  const std::uint8_t was = touched[k];
  touched[k] = touch;
  if (was > touch) {
    double* h = history + 3 * static_cast<long>(k);
    h[0] = h[1] = h[2] = 0;
  }
}
inline void markTouched8(std::uint8_t* touched, double* history, int k, __mmask8 touch) {
  const __m512i was = _mm512_maskz_cvtepu8_epi64(0xFF, _mm_loadl_epi64(reinterpret_cast<const __m128i*>(touched + k)));
  const unsigned broken = _mm512_test_epi64_mask(was, was) & ~touch;
  _mm_storel_epi64(reinterpret_cast<__m128i*>(touched + k), _mm512_mask_cvtepi64_epi8(_mm_setzero_si128(), 0xFF, _mm512_maskz_set1_epi64(touch, 1)));
  for (unsigned b = broken; b; b &= b - 1) {
    double* h = history + 3 * static_cast<long>(k + __builtin_ctz(b));
    h[0] = h[1] = h[2] = 0;
  }
}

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
  alignas(64) double riL[kLanes], rjL[kLanes];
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
      _mm512_store_pd(riL, __m512d(ri));
      _mm512_store_pd(rjL, __m512d(rj));
    }
    // the forces, contact by contact in list order (as the two-lane pass sums them); the springs
    // go back as whole rows
    const __mmask8 valid = static_cast<__mmask8>((1u << nLanes) - 1);
    if (kHistory) storeRows3(hist, laneK, xi, valid);
    for (int l = 0; l < nLanes; ++l) {
      const int il = laneI[l];
      if (il != i) {
        if (i >= 0)
          for (int e = 0; e < 3; ++e) a.force[3 * i + e] += fi[e], a.torque[3 * i + e] += ti[e];
        i = il;
        fi[0] = fi[1] = fi[2] = 0;
        ti[0] = ti[1] = ti[2] = 0;
      }
      fi[0] += fx[l], fi[1] += fy[l], fi[2] += fz[l];
      double* fj = a.force + 3 * laneJ[l];
      fj[0] -= fx[l], fj[1] -= fy[l], fj[2] -= fz[l];
      if (kHistory) {
        ti[0] += riL[l] * ax[l], ti[1] += riL[l] * ay[l], ti[2] += riL[l] * az[l];
        double* tj = a.torque + 3 * laneJ[l];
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
    if (history) markTouched8(a.touched, a.history, k, touch);
  }
  for (; k < a.end; ++k) {  // the last few entries, as the scalar pass
    const int i = a.owner[k], j = a.partner[k];
    const double dx = pos[3 * j] - pos[3 * i], dy = pos[3 * j + 1] - pos[3 * i + 1], dz = pos[3 * j + 2] - pos[3 * i + 2];
    const bool touch = dx * dx + dy * dy + dz * dz < a.touchDistance2[k];
    a.entry[nTouch] = k;
    a.ownerOut[nTouch] = i;
    nTouch += touch;
    if (history) markTouched(a.touched, a.history, k, touch);
  }
  return nTouch;
}

// The wall passes eight entries at a time. Pass 1 packs the touching entries with a masked store
// (not a whole vector: the threads' scratch ranges adjoin); pass 2 applies the law in lanes and adds
// the forces entry by entry in list order, as the scalar wallLoop.
namespace {

template <bool kHistory, bool kMoving, bool kOnePair>
__attribute__((flatten)) double wallPass(const WallPassArrays& a) {
  const double* pos = a.position;
  const double* planes = a.planes;
  const __m512i step = _mm512_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7, 0, 0, 0, 0, 0, 0, 0, 0);
  const auto planeField = [&](__m256i p8, int field) {  // planes[8 p + field] per lane
    return Vd(_mm512_mask_i32gather_pd(_mm512_setzero_pd(), 0xFF, p8, planes + field, 8));
  };
  const auto gapOf = [&](const V3& x, __m256i p8) {  // dot(normal, x) - offset
    return planeField(p8, 0) * x.x + planeField(p8, 1) * x.y + planeField(p8, 2) * x.z - planeField(p8, 3);
  };
  std::int32_t* touching = a.touching;
  int nTouch = 0;
  int k = a.begin;
  for (; k + kLanes <= a.end; k += kLanes) {
    const std::int32_t* i = a.particle + k;
    const __m256i iIdx = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(i));
    const __m256i p8 = _mm256_slli_epi32(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(a.plane + k)), 3);
    const __mmask8 touch = _mm512_cmp_pd_mask(__m512d(gapOf(rows3(pos, i), p8)), __m512d(gather1(a.radius, iIdx)), _CMP_LT_OQ);
    const __m512i packed = _mm512_maskz_compress_epi32(touch, _mm512_add_epi32(_mm512_set1_epi32(k), step));
    const int nNew = __builtin_popcount(touch);
    _mm512_mask_storeu_epi32(touching + nTouch, static_cast<__mmask16>((1u << nNew) - 1), packed);
    nTouch += nNew;
    if (kHistory) markTouched8(a.touched, a.history, k, touch);
  }
  for (; k < a.end; ++k) {  // the last few entries, as the scalar pass
    const int i = a.particle[k];
    const double* n = planes + kWallPlaneStride * a.plane[k];
    const double gap = n[0] * pos[3 * i] + n[1] * pos[3 * i + 1] + n[2] * pos[3 * i + 2] - n[3];
    const bool touch = gap < a.radius[i];
    touching[nTouch] = k;
    nTouch += touch;
    if (kHistory) markTouched(a.touched, a.history, k, touch);
  }

  const auto broadcast = [](const PairParameters& p) {
    return LawParameters<Vd>{Vd{} + p.normalStiffness,  Vd{} + p.tangentialStiffness, Vd{} + p.normalDamping,
                             Vd{} + p.tangentialDamping, Vd{} + p.friction,
                             Vd{} + p.negativeTangentialCompliance};
  };
  const LawParameters<Vd> onePair = broadcast(a.wallPairs[0]);
  Vd maxRatio = Vd{} + 0.0;
  alignas(64) std::int32_t laneI[kLanes], laneK[kLanes], laneP[kLanes];
  alignas(64) double fx[kLanes], fy[kLanes], fz[kLanes], ax[kLanes], ay[kLanes], az[kLanes];
  alignas(64) double riL[kLanes];
  for (int c = 0; c < nTouch; c += kLanes) {
    const int nLanes = std::min(kLanes, nTouch - c);
    for (int l = 0; l < kLanes; ++l) {  // a short last group repeats its last contact
      laneK[l] = touching[c + std::min(l, nLanes - 1)];
      laneI[l] = a.particle[laneK[l]];
      laneP[l] = a.plane[laneK[l]];
    }
    const __m256i iIdx = _mm256_load_si256(reinterpret_cast<const __m256i*>(laneI));
    const __m256i kIdx = _mm256_load_si256(reinterpret_cast<const __m256i*>(laneK));
    const __m256i p8 = _mm256_slli_epi32(_mm256_load_si256(reinterpret_cast<const __m256i*>(laneP)), 3);
    // the wall is body b: infinite radius and mass (eq. 2.10)
    const Vd ri = gather1(a.radius, iIdx);
    const V3 n = {-planeField(p8, 0), -planeField(p8, 1), -planeField(p8, 2)};
    const Vd overlap = ri - gapOf(rows3(pos, laneI), p8);
    const Vd ratio = overlap / (2.0 * ri);
    maxRatio = select(maxRatio < ratio, ratio, maxRatio);  // std::max(maxRatio, ratio)
    V3 vRel = rows3(a.velocity, laneI) + cross(ri * rows3(a.angularVelocity, laneI), n);
    if (kMoving) vRel -= V3{planeField(p8, 4), planeField(p8, 5), planeField(p8, 6)};
    LawParameters<Vd> p = onePair;
    if (!kOnePair) {
      double q[6][kLanes];
      for (int l = 0; l < kLanes; ++l) {
        const PairParameters& pl = a.wallPairs[a.species[laneI[l]]];
        q[0][l] = pl.normalStiffness, q[1][l] = pl.tangentialStiffness, q[2][l] = pl.normalDamping;
        q[3][l] = pl.tangentialDamping, q[4][l] = pl.friction, q[5][l] = pl.negativeTangentialCompliance;
      }
      Vd* field[6] = {&p.kn, &p.kt, &p.cn, &p.ct, &p.mu, &p.negInvKt};
      for (int f = 0; f < 6; ++f) *field[f] = Vd(_mm512_loadu_pd(q[f]));
    }
    V3 xi{};
    if (kHistory) xi = rows3(a.history, laneK);
    const V3 f = contactLawT<kHistory>(p, n, overlap, vRel, gather1(a.sqrtMass, kIdx), xi, a.dt);
    _mm512_store_pd(fx, __m512d(f.x));
    _mm512_store_pd(fy, __m512d(f.y));
    _mm512_store_pd(fz, __m512d(f.z));
    if (kHistory) {
      const V3 arm = cross(n, f);
      _mm512_store_pd(ax, __m512d(arm.x));
      _mm512_store_pd(ay, __m512d(arm.y));
      _mm512_store_pd(az, __m512d(arm.z));
      _mm512_store_pd(riL, __m512d(ri));
      storeRows3(a.history, laneK, xi, static_cast<__mmask8>((1u << nLanes) - 1));  // the springs as whole rows
    }
    for (int l = 0; l < nLanes; ++l) {  // entry by entry in list order
      double* fi = a.force + 3 * laneI[l];
      double* fp = a.planeForce + 3 * laneP[l];
      fi[0] += fx[l], fi[1] += fy[l], fi[2] += fz[l];
      fp[0] -= fx[l], fp[1] -= fy[l], fp[2] -= fz[l];
      if (kHistory) {
        double* ti = a.torque + 3 * laneI[l];
        ti[0] += riL[l] * ax[l], ti[1] += riL[l] * ay[l], ti[2] += riL[l] * az[l];
      }
    }
  }
  double best = 0;
  for (int l = 0; l < kLanes; ++l) best = best < maxRatio[l] ? maxRatio[l] : best;
  return best;
}

}  // namespace

double pairPassAvx512(const PairPassArrays& a) {
  if (a.history) return a.onePair ? pass<true, true>(a) : pass<true, false>(a);
  return a.onePair ? pass<false, true>(a) : pass<false, false>(a);
}

double wallPassAvx512(const WallPassArrays& a) {
  const bool h = a.history != nullptr;
  if (a.moving) {
    if (h) return a.onePair ? wallPass<true, true, true>(a) : wallPass<true, true, false>(a);
    return a.onePair ? wallPass<false, true, true>(a) : wallPass<false, true, false>(a);
  }
  if (h) return a.onePair ? wallPass<true, false, true>(a) : wallPass<true, false, false>(a);
  return a.onePair ? wallPass<false, false, true>(a) : wallPass<false, false, false>(a);
}

}  // namespace vibrobed::sim
