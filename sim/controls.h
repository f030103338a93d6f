// Controls: the values the GUI sliders and scripts change on a running simulation, and
// applyControls, the only way a running Model changes (STYLE.md §8); it re-derives and re-checks.
#pragma once
#include <limits>
#include <string>
#include <vector>

#include "sim/model.h"
#include "sim/state.h"

namespace vibrobed::sim {

struct Controls {
  double frequency = 0;        // f_z [Hz], eq. 2.22
  double amplitude = 0;        // A_z [m], eq. 2.22
  double friction = 0;         // mu of every particle-particle pair [-], eq. 2.5
  double wallFriction = 0;     // mu of every particle-wall pair [-]
  double restitution = 1;      // e_n of every pair and wall [-], eq. 2.6
  double normalStiffness = 0;  // k_n of every pair and wall [N/m], eq. 2.2
  double gasPressure = 0;      // ambient gas pressure [Pa], 0 = vacuum (needs the gas solver)
  // [s] when finite: the vibration's start t_0 (eq. 2.22) is set to it instead of being shifted to
  // keep the phase continuous (a saved state's phase); currentControls leaves it NaN
  double startTime = std::numeric_limits<double>::quiet_NaN();
};

// The controls as the model has them now (pair (0, 0) and wall pair 0 stand for all).
Controls currentControls(const Model& model);

// Applies the fields that differ from currentControls(model): the vibration keeps its phase
// (startTime shifts), pair tables are re-derived (eqs. 2.7-2.9, 2.18), and the stability guard
// (guard.h) re-derives Delta t (eq. 2.20) and DT and re-checks stroke and overlap. Throws
// SceneError(key, allowed) and leaves model unchanged when a value is invalid or unsafe; returns
// the guard's notices (automatic steps shortened, expected overlap). The caller rebuilds its
// Workspace (prepareWorkspace) after a successful change.
std::vector<std::string> applyControls(const Controls& controls, Model& model, State& state);

}  // namespace vibrobed::sim
