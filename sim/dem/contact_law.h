// The one contact law (STYLE.md §5), shared by particle-particle and particle-wall contacts:
// linear spring-dashpot normal force, tangential spring with Coulomb cap (eqs. 2.2-2.5).
#pragma once
#include <cmath>

#include "sim/model.h"
#include "sim/vec3.h"

namespace vibrobed::sim {

struct ContactResult {
  Vec3 force;       // on body a [N]
  double normalForce;  // |F_n| [N]
};

// n: unit normal from a to b (eq. 2.3); overlap delta_n > 0; vRel: velocity of a's contact point
// relative to b's; sqrtMeff: square root of the reduced mass (eq. 2.9; m_a for walls, eq. 2.10),
// looked up from the neighbor list, which computes it once per pair. xi: tangential spring
// (history), updated in place when `history` is true. Torque on a is cross(R_a n, force).
inline ContactResult contactLaw(const PairParameters& p, const Vec3& n, double overlap, const Vec3& vRel,
                                double sqrtM, Vec3& xi, double dt, bool history) {
  const double vn = dot(vRel, n);
  // eq. 2.2: F_n = -k_n delta e_n - eta_n v_n, eta_n = c_n sqrt(m_eff) (eq. 2.7)
  const double fnScalar = -p.normalStiffness * overlap - p.normalDamping * sqrtM * vn;
  const Vec3 fn = fnScalar * n;
  const double fnMag = std::fabs(fnScalar);
  if (!history) return {fn, fnMag};
  const Vec3 vt = vRel - vn * n;
  // keep the spring in the tangent plane (it turns with the contact, length kept to second order in
  // the small turn per step: |xi|/|xi_proj| = 1 + (xi.n)^2 / (2 |xi_proj|^2) + ...), then stretch it
  const double xn = dot(xi, n);
  if (xn != 0) {
    xi -= xn * n;
    const double proj2 = norm2(xi);
    if (proj2 > 0) xi *= 1.0 + 0.5 * xn * xn / proj2;
  }
  xi += dt * vt;
  // eq. 2.4: F_t = -k_t xi - eta_t v_t; eq. 2.5: capped at mu |F_n| (sliding)
  const double etaT = p.tangentialDamping * sqrtM;
  Vec3 ft = -p.tangentialStiffness * xi - etaT * vt;
  const double ft2 = norm2(ft), cap = p.friction * fnMag;
  if (ft2 > cap * cap) {
    ft = ft2 > 0 ? (cap / std::sqrt(ft2)) * ft : Vec3{};
    xi = (-1.0 / p.tangentialStiffness) * (ft + etaT * vt);  // spring consistent with the sliding force
  }
  return {fn + ft, fnMag};
}

}  // namespace vibrobed::sim
