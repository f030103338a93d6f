// Box motion, thesis eqs. 2.22-2.24.
#include "sim/vibration.h"

#include <cmath>

namespace vibrobed::sim {

double Vibration::omega() const { return 2.0 * M_PI * frequency; }
double Vibration::gamma(double g) const { return amplitude * omega() * omega() / g; }

BoxMotion boxMotionAt(const Vibration& vibration, double t) {
  const double A = vibration.amplitude, w = vibration.omega();
  if (A == 0 || w == 0 || t < vibration.startTime) return {A, 0, 0};
  const double phase = w * (t - vibration.startTime);
  const double s = std::sin(phase), c = std::cos(phase);
  return {A * (1 + s), A * w * c, -A * w * w * s};  // eqs. 2.22, 2.23 and their derivative
}

}  // namespace vibrobed::sim
