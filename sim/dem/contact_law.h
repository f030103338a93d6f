// The one contact law (STYLE.md §5), shared by particle-particle and particle-wall contacts:
// linear spring-dashpot normal force, tangential spring with Coulomb cap (eqs. 2.2-2.5).
//
// It is written once, as a template over the number type R: `double` for one contact (walls, the
// intruder) and `lanes::Vd` for two pair contacts at once (sim/dem/contacts.cpp). Both evaluate
// the same IEEE operations in the same order, so a contact gets bit-identical forces either way;
// the law has no branches, only selections, so it runs the same in the lanes.
#pragma once
#include <cmath>

#include <emmintrin.h>  // SSE2: part of every x86-64 target
#ifdef __AVX512F__
#include <immintrin.h>
#endif

#include "sim/model.h"
#include "sim/vec3.h"

namespace vibrobed::sim {

namespace lanes {

// (x, y, z) of D lanes each, for D = two or eight doubles side by side (GCC vector extension:
// + - * / act per lane, scalars broadcast)
template <class D>
struct V3T {
  D x, y, z;
};
template <class D> inline V3T<D> operator+(const V3T<D>& a, const V3T<D>& b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
template <class D> inline V3T<D> operator-(const V3T<D>& a, const V3T<D>& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
template <class D> inline V3T<D> operator*(D s, const V3T<D>& a) { return {s * a.x, s * a.y, s * a.z}; }
template <class D> inline V3T<D> operator*(double s, const V3T<D>& a) { return {s * a.x, s * a.y, s * a.z}; }
template <class D> inline V3T<D>& operator+=(V3T<D>& a, const V3T<D>& b) { return a = a + b; }
template <class D> inline V3T<D>& operator-=(V3T<D>& a, const V3T<D>& b) { return a = a - b; }
template <class D> inline D dot(const V3T<D>& a, const V3T<D>& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
template <class D> inline D norm2(const V3T<D>& a) { return dot(a, a); }
template <class D> inline V3T<D> cross(const V3T<D>& a, const V3T<D>& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}

// two doubles side by side: SSE2, part of every x86-64 target
typedef double Vd __attribute__((vector_size(16)));
typedef decltype(Vd{} > Vd{}) Vm;  // per-lane mask: all ones or all zeros
typedef V3T<Vd> V3;

}  // namespace lanes

#ifdef __AVX512F__
// Eight doubles side by side, for the AVX-512 pair pass (sim/dem/contacts_avx512.cpp, the only
// translation unit compiled with AVX-512; the eight-lane types exist only there).
namespace lanes8 {
typedef double Vd __attribute__((vector_size(64)));
typedef decltype(Vd{} > Vd{}) Vm;
typedef lanes::V3T<Vd> V3;
}  // namespace lanes8
#endif

// the few functions the law needs, for every number type
inline double select(bool m, double a, double b) { return m ? a : b; }
inline Vec3 select(bool m, const Vec3& a, const Vec3& b) { return m ? a : b; }
inline double squareRoot(double a) { return std::sqrt(a); }
inline double magnitude(double a) { return std::fabs(a); }
inline lanes::Vd select(lanes::Vm m, lanes::Vd a, lanes::Vd b) { return m ? a : b; }
inline lanes::Vd squareRoot(lanes::Vd a) { return lanes::Vd(_mm_sqrt_pd(__m128d(a))); }
inline lanes::Vd magnitude(lanes::Vd a) { return lanes::Vd(_mm_andnot_pd(_mm_set1_pd(-0.0), __m128d(a))); }
#ifdef __AVX512F__
inline lanes8::Vd select(lanes8::Vm m, lanes8::Vd a, lanes8::Vd b) { return m ? a : b; }
inline lanes8::Vd squareRoot(lanes8::Vd a) { return lanes8::Vd(_mm512_maskz_sqrt_pd(0xFF, __m512d(a))); }
inline lanes8::Vd magnitude(lanes8::Vd a) { return lanes8::Vd(_mm512_andnot_pd(_mm512_set1_pd(-0.0), __m512d(a))); }
#endif
template <class M, class D>
inline lanes::V3T<D> select(M m, const lanes::V3T<D>& a, const lanes::V3T<D>& b) {
  return {select(m, a.x, b.x), select(m, a.y, b.y), select(m, a.z, b.z)};
}

// The parameters of one pair of species, in the number type of the law.
template <class R>
struct LawParameters {
  R kn, kt, cn, ct, mu, negInvKt;  // k_n, k_t [N/m]; c_n, c_t [sqrt(kg)/s]; mu [-]; -1/k_t (sim/model.h PairParameters)
};
inline LawParameters<double> lawParameters(const PairParameters& p) {
  return {p.normalStiffness, p.tangentialStiffness, p.normalDamping, p.tangentialDamping, p.friction,
          p.negativeTangentialCompliance};
}

// n: unit normal from a to b (eq. 2.3); overlap delta_n > 0; vRel: velocity of a's contact point
// relative to b's; sqrtM: square root of the reduced mass (eq. 2.9; m_a for walls, eq. 2.10),
// looked up from the neighbor list, which computes it once per pair. xi: tangential spring
// (history), updated in place when kHistory. Returns the force on a; the torque on a is
// cross(R_a n, force). V is the vector type of R (Vec3 or lanes::V3).
template <bool kHistory, class R, class V>
inline V contactLawT(const LawParameters<R>& p, const V& n, R overlap, const V& vRel, R sqrtM, V& xi, double dt) {
  const R vn = dot(vRel, n);
  // eq. 2.2: F_n = -k_n delta e_n - eta_n v_n, eta_n = c_n sqrt(m_eff) (eq. 2.7)
  const R fnScalar = -p.kn * overlap - p.cn * sqrtM * vn;
  const V fn = fnScalar * n;
  if (!kHistory) return fn;
  const V vt = vRel - vn * n;
  // keep the spring in the tangent plane (it turns with the contact, length kept to second order in
  // the small turn per step: |xi|/|xi_proj| = 1 + (xi.n)^2 / (2 |xi_proj|^2) + ...), then stretch it.
  // A spring already in the plane (xn = 0) or of zero length comes out unchanged.
  const R xn = dot(xi, n);
  const V proj = xi - xn * n;
  const R proj2 = norm2(proj);
  xi = select(proj2 > R{}, (1.0 + 0.5 * xn * xn / proj2) * proj, proj);
  xi += dt * vt;
  // eq. 2.4: F_t = -k_t xi - eta_t v_t; eq. 2.5: capped at mu |F_n| (sliding)
  const R etaT = p.ct * sqrtM;
  const V ft = -p.kt * xi - etaT * vt;
  const R ft2 = norm2(ft), cap = p.mu * magnitude(fnScalar);
  const auto slide = ft2 > cap * cap;  // then ft2 > 0
  const V ftCapped = select(slide, cap / squareRoot(ft2), R{} + 1.0) * ft;
  xi = select(slide, p.negInvKt * (ftCapped + etaT * vt), xi);  // spring consistent with the sliding force
  return fn + ftCapped;
}

// One contact in doubles (walls, the intruder).
inline Vec3 contactLaw(const PairParameters& p, const Vec3& n, double overlap, const Vec3& vRel, double sqrtM,
                       Vec3& xi, double dt, bool history) {
  const LawParameters<double> q = lawParameters(p);
  return history ? contactLawT<true>(q, n, overlap, vRel, sqrtM, xi, dt)
                 : contactLawT<false>(q, n, overlap, vRel, sqrtM, xi, dt);
}

}  // namespace vibrobed::sim
