// applyControls: validated changes of vibration, friction, restitution and stiffness on a running model.
#include "sim/controls.h"

#include <cmath>
#include <sstream>

#include "sim/errors.h"
#include "sim/coupling/drag.h"
#include "sim/gas/compile_gas.h"
#include "sim/guard.h"
#include "sim/scene/compile_scene.h"

namespace vibrobed::sim {

namespace {

void check(bool ok, const std::string& key, const std::string& allowed, const std::string& message) {
  if (!ok) throw SceneError("", key, 0, allowed, message);
}

// re-derive one pair with new k_n / e_n / mu, keeping e_t and a k_t that the scene gave explicitly
PairParameters rederive(const PairParameters& p, double kn, double en, double mu) {
  const double automaticKt =
      derivePair(p.normalStiffness, 0, p.restitutionNormal, p.restitutionTangential, p.friction).tangentialStiffness;
  const bool givenKt = std::abs(p.tangentialStiffness - automaticKt) > 1e-9 * automaticKt;
  return derivePair(kn, givenKt ? p.tangentialStiffness : 0, en, p.restitutionTangential, mu);
}

}  // namespace

Controls currentControls(const Model& m) {
  Controls c;
  c.frequency = m.vibration.frequency;
  c.amplitude = m.vibration.amplitude;
  if (!m.pairs.empty()) {
    c.friction = m.pairs[0].friction;
    c.restitution = m.pairs[0].restitutionNormal;
    c.normalStiffness = m.pairs[0].normalStiffness;
  }
  if (!m.wallPairs.empty()) c.wallFriction = m.wallPairs[0].friction;
  c.gasPressure = m.gas.enabled ? m.gas.initialPressure : 0;
  return c;
}

std::vector<std::string> applyControls(const Controls& c, Model& model, State& state) {
  const Controls now = currentControls(model);
  check(std::isfinite(c.frequency) && c.frequency >= 0 && c.frequency <= 1e4, "vibration.frequency", "[0, 1e4] Hz",
        "frequency out of range");
  check(std::isfinite(c.amplitude) && c.amplitude >= 0 && c.amplitude <= 0.1, "vibration.amplitude", "[0, 0.1] m",
        "amplitude out of range");
  check(c.friction >= 0 && c.friction <= 1000, "contact.friction", "[0, 1000]", "friction out of range");
  check(c.wallFriction >= 0 && c.wallFriction <= 1000, "contact.wall_friction", "[0, 1000]", "friction out of range");
  check(c.restitution > 0 && c.restitution <= 1, "contact.restitution_normal", "(0, 1]", "restitution out of range");
  check(c.normalStiffness >= 1e-6 && c.normalStiffness <= 1e9, "contact.normal_stiffness", "[1e-6, 1e9] N/m",
        "stiffness out of range");
  check(std::isfinite(c.gasPressure) && (c.gasPressure == 0 || (c.gasPressure >= kMinGasPressure && c.gasPressure <= 1e8)),
        "gas.pressure", "0 (vacuum) or [1, 1e8] Pa", "gas pressure out of range");

  if (model.gas.enabled && model.gas.labFrame()) {
    // lab frame (§2.3): the grid was laid over the plate stroke of the scene's amplitude, and a
    // plate may move at most half a cell per gas step (compileGas)
    check(c.amplitude == now.amplitude, "vibration.amplitude", formatNumber(now.amplitude) + " m (the scene's) in the lab frame",
          "the lab-frame gas grid spans the plate stroke 2A of the scene; a new amplitude needs a new scene");
    const double stroke = c.amplitude * 2 * M_PI * c.frequency * model.gas.timeStep;
    check(stroke < 0.5 * model.gas.cellSize[2], "vibration.frequency",
          "< " + formatNumber(0.5 * model.gas.cellSize[2] / (2 * M_PI * c.amplitude * model.gas.timeStep)) + " Hz",
          "a lab-frame plate may move at most half a cell height per gas step");
  }

  Model next = model;
  Vibration& v = next.vibration;
  if (std::isfinite(c.startTime)) {
    v.startTime = c.startTime;  // a saved state's phase (GuiSession::loadState)
  } else if (c.frequency != now.frequency && c.frequency > 0 && now.frequency > 0 && state.time > v.startTime) {
    // keep the phase omega (t - t0) continuous: the plate does not jump in its cycle
    v.startTime = state.time - (state.time - v.startTime) * now.frequency / c.frequency;
  }
  v.frequency = c.frequency;
  v.amplitude = c.amplitude;

  const bool pairsChange = c.friction != now.friction || c.restitution != now.restitution ||
                           c.normalStiffness != now.normalStiffness;
  const bool wallsChange = c.wallFriction != now.wallFriction || c.restitution != now.restitution ||
                           c.normalStiffness != now.normalStiffness;
  if (pairsChange)
    for (PairParameters& p : next.pairs)
      p = rederive(p, c.normalStiffness, c.restitution != now.restitution ? c.restitution : p.restitutionNormal,
                   c.friction != now.friction ? c.friction : p.friction);
  if (wallsChange)
    for (PairParameters& p : next.wallPairs)
      p = rederive(p, c.normalStiffness, c.restitution != now.restitution ? c.restitution : p.restitutionNormal,
                   c.wallFriction != now.wallFriction ? c.wallFriction : p.friction);
  const bool gasChange = c.gasPressure != now.gasPressure;
  if (gasChange) {
    if (c.gasPressure == 0) {
      next.gas.enabled = false;  // vacuum: the gas stages stop, the grid is kept for a later change
    } else if (!state.gas.pressure.empty()) {
      next.gas.enabled = true;   // the scene's own grid and boundaries at the new pressure
      next.gas.initialPressure = c.gasPressure;
    } else {
      // a vacuum scene gets the default grid of a [gas] table (docs/scenes.md)
      const Scene air = parseScene("[gas]\npressure = " + formatNumber(c.gasPressure) + "\n", "controls");
      SceneReader reader(air);
      compileGas(reader, next);
    }
    next.gasTimeStep = next.gas.enabled ? next.gas.timeStep : 0;
  }
  // the stability guard re-derives Delta t and DT and re-checks stroke and overlap (guard.h)
  std::vector<std::string> notices = guardModel(next, GuardSource::Controls);
  // the gas restarts at rest relative to the box, hydrostatic at the new pressure
  if (gasChange && next.gas.enabled) initGasState(next, state);
  model = std::move(next);
  return notices;
}

}  // namespace vibrobed::sim
