// compileScene: Scene (parsed TOML) -> immutable Model + initial State (STYLE.md §1).
// Pair parameters (eqs. 2.7-2.9, 2.18) and the time step (eq. 2.20) are derived here once.
#pragma once
#include <string>
#include <vector>

#include "sim/model.h"
#include "sim/scene/scene.h"
#include "sim/state.h"

namespace vibrobed::sim {

struct Compiled {
  Model model;
  State state;
  std::vector<std::string> notices;  // what the stability guard adjusted or warns about (guard.h)
};

// Reads every key (SceneError on unknown / wrong type / out of range / impossible), builds the
// packing. Throws SceneError; never returns a Model that cannot be stepped.
Compiled compileScene(const Scene& scene);

// The same checks of the keys, types and ranges, without the packing or the stability guard: the
// SceneError compileScene would throw for an unknown key, a wrong type or a value out of range;
// quick (no particles deposited; a sweep checks every point before it runs one). Guard refusals
// (GuardRefusal) are not found here.
void checkSceneValues(const Scene& scene);

// Derives k_t (eq. 2.18, or the given value), c_n, c_t (eqs. 2.7-2.9) from k_n, e_n, e_t.
PairParameters derivePair(double normalStiffness, double tangentialStiffness, double restitutionNormal,
                          double restitutionTangential, double friction);

// Contact duration of a linear spring-dashpot with k and e on reduced mass m_eff (eq. 2.18 left side).
double contactDuration(double normalStiffness, double restitution, double reducedMass);

// Shortest normal contact time over all species pairs and species-wall pairs. With `smallest`,
// the truncated smallest radius of each species is used (the stability limit), else the mean.
double shortestContactTime(const Model& model, bool smallest);

// Derives Delta t (eq. 2.20) after a change of k_n / e / mu / species or DT (guardModel).
// `requestedStep` 0 = automatic from K_N, shortened with a notice when the lightest pair would get
// fewer than 5 steps. Throws SceneError(key) if a requested step is unstable.
void finalizeTimeStep(Model& model, double requestedStep, const std::string& key,
                      std::vector<std::string>* notices = nullptr);

// The smallest number of steps per contact any pair can see with the model's Delta t.
double minimumStepsPerContact(const Model& model);

constexpr double kMinStepsPerContact = 5.0;  // van der Hoef et al. (thesis §2.2.4)
constexpr double kMaxStepsPerGasStep = 1e6;  // particle sub-steps per DT beyond which a scene is refused
constexpr double kMaxParticles = 5e6;        // mobile (and, separately, glued) particles of a scene

}  // namespace vibrobed::sim
