// Rigid vertical vibration of the box as a pure function of time (thesis eqs. 2.22-2.24).
#pragma once

namespace vibrobed::sim {

struct Vibration {
  double amplitude = 0;   // A_z [m], eq. 2.22
  double frequency = 0;   // f_z [Hz]
  double startTime = 0;   // [s] the box rests at z = A before this time
  double omega() const;   // omega_z = 2 pi f [rad/s]
  double gamma(double g) const;  // Gamma = A omega^2 / g, eq. 2.24
};

struct BoxMotion {
  double z = 0;  // box (bottom plate) position in the lab [m], eq. 2.22
  double v = 0;  // velocity [m/s], eq. 2.23
  double a = 0;  // acceleration [m/s^2]
};

// z = A (1 + sin w t'), v = A w cos w t', a = -A w^2 sin w t' with t' = t - startTime; at rest before.
BoxMotion boxMotionAt(const Vibration& vibration, double t);

}  // namespace vibrobed::sim
