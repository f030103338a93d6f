// The C1/C2 impact set-up of VALIDATION.md (thesis §2.2.4): one glass pair (r = 55 um, k_n = 20 N/m,
// e_n = 0.97) or one sphere against the floor, run through the full step() until the contact ends.
// Shared by tests/sim/contact_law_test.cpp and `vibrobed bench accuracy`.
#pragma once

namespace vibrobed::sim {

struct ImpactSetup {
  double stepsPerContact = 10;      // K_N [-], eq. 2.20
  bool verlet = false;              // velocity Verlet, else the first-order scheme (eqs. 2.15-2.17)
  double normalVelocity = 0.1;      // approach speed v_n [m/s]
  double tangentialVelocity = 0;    // contact-point tangential speed v_t [m/s] (spin for the pair)
  double restitutionTangential = 0.33;  // e_t [-]
  double friction = 0.1;            // mu [-]
  bool wall = false;                // sphere on the floor, else a head-on pair
  double gapFraction = 0.2;         // initial gap / R: sets where inside a step the contact begins
};

struct Impact {
  double en = 0;            // measured normal restitution [-]
  double tangentRatio = 0;  // contact-point tangential velocity after / before [-]
  double contactTime = 0;   // steps in contact x dt [s]
  double dt = 0;            // Delta t [s]
  int steps = 0;            // particle steps run (approach + contact)
  double stepSeconds = 0;   // wall time of those steps [s] (the scene compile not included)
  double normalImpulse = 0, tangentialImpulse = 0;  // on particle a [N s]
  double meff = 0;          // reduced mass [kg]
};

constexpr double kImpactRadius = 55e-6;  // R [m], glass
Impact runImpact(const ImpactSetup& setup);
// sqrt((pi^2 + ln^2 e_n) / (k_n / m_eff)) for k_n = 20 N/m, e_n = 0.97 (eq. 2.18)
double impactContactTime(double meff);

}  // namespace vibrobed::sim
