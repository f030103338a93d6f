// Drag closures of thesis §2.2.3: eqs. 2.12 and 2.13, in the normalization of eq. 2.11.
#include "sim/coupling/drag_closures.h"

#include <cmath>

namespace vibrobed::sim {

double ergunWenYu(double Re, double eps) {
  // eq. 2.12: Wen & Yu above eps = 0.8, Ergun below
  if (eps > 0.8) return std::pow(eps, -2.65) * (1 + 0.15 * std::pow(Re, 0.687));
  return 150.0 / 18.0 * (1 - eps) / eps + 1.75 / 18.0 * Re / eps;
}

double beetstra(double Re, double eps) {
  // eq. 2.13; the Re term vanishes as Re -> 0 (Re^0.657 and faster)
  const double phi = 1 - eps;
  const double stokes = 10 * phi / eps + eps * eps * eps * (1 + 1.5 * std::sqrt(phi));
  if (Re <= 0) return stokes;
  const double numerator = 1 / eps + 3 * eps * phi + 8.4 * std::pow(Re, -0.343);
  const double denominator = 1 + std::pow(10.0, 3 * phi) * std::pow(Re, -(1 + 4 * phi) / 2);
  return stokes + 0.413 * Re / (24 * eps) * numerator / denominator;
}

double dragFactor(DragClosure closure, double Re, double eps) {
  return closure == DragClosure::Beetstra ? beetstra(Re, eps) : ergunWenYu(Re, eps);
}

}  // namespace vibrobed::sim
