// The stability guard (issue 7): before stepping and after every control change, the time steps
// against their limits (eq. 2.20 for Delta t, the explicit gas terms for DT), the overlap a bed
// landing on the plate can produce, and the plate stroke against the headroom under the lid.
#pragma once
#include <string>
#include <vector>

#include "sim/errors.h"
#include "sim/model.h"

namespace vibrobed::sim {

// The limits of a model as it is; SI units. docs/scenes.md#stability-guard explains each one.
struct StabilityLimits {
  double particleStep = 0;        // largest Delta t: 5 steps per contact of the lightest pair, eq. 2.20 [s]
  double gasStep = 0;             // largest DT of the explicit viscous + advection terms [s] (0 without gas)
  double gasViscousStep = 0;      // viscous part alone: 3 rho_min / (8 mu sum_d 1/h_d^2) [s]
  double gasShearModeStep = 0;    // the shear-mode bound rho_min / (2 mu sum 1/h^2) [s]; information
  double gasSpeedEstimate = 0;    // gas speed assumed for the advection part [m/s]
  double acousticCourant = 0;     // c DT / h_min [-]; information only (p is implicit)
  double dragRelaxationTime = 0;  // shortest tau_p = m / c of a particle in a packed bed (eps = 0.4) [s]
  double impactSpeed = 0;         // bed-plate impact speed 2 A w assumed above Gamma = 1 [m/s]
  double expectedOverlap = 0;     // largest expected overlap / d (impact + weight of the column) [-]
  double overlapSafeStiffness = 0;  // the k_n that would keep expectedOverlap at 1 % of d [N/m]
  double headroom = 0;            // lid's lowest position (L_z, or L_z - A when it moves relative to the bottom plate) - bed height [m] (1e300 without a lid)
};

StabilityLimits stabilityLimits(const Model& model);

// A scene whose values are each within their ranges but whose combination the guard refuses (the
// plate stroke under the lid, a given time step above its limit). compileScene throws it; a sweep
// records such a point as refused and goes on with the others (app/sweep.cpp).
struct GuardRefusal : SceneError {
  explicit GuardRefusal(const SceneError& e) : SceneError(e) {}
};

enum class GuardSource { Scene, Controls };

// Checks `model` before stepping. Automatic steps (no time.particle_step / gas.time_step given)
// are shortened with a notice; given ones that are unsafe throw SceneError naming the key, the
// reason and the largest safe value. With GuardSource::Controls the error names the control
// (contact.normal_stiffness, gas.pressure, vibration.amplitude). The expected overlap is a notice,
// a SceneError only with check.strict_overlap. Re-derives Delta t (finalizeTimeStep). Returns
// the notices; on a throw `model` may be partly changed (callers guard a copy).
std::vector<std::string> guardModel(Model& model, GuardSource source);

constexpr double kOverlapTarget = 0.01;       // the thesis' 1 % of d (§2.2.4)
constexpr double kAutomaticGasStepShare = 0.8;  // automatic DT at most this share of its limit

}  // namespace vibrobed::sim
