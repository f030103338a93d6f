// The immutable Model compiled from a Scene (STYLE.md §1): species, mixed pair parameters,
// box, vibration, gas, time steps and feature switches. Stages take `const Model&`.
#pragma once
#include <array>
#include <string>
#include <vector>

#include "sim/gas/gas_model.h"
#include "sim/vec3.h"
#include "sim/vibration.h"

namespace vibrobed::sim {

constexpr int kMaxSpecies = 8;

enum class Integrator { FirstOrder, VelocityVerlet };  // eqs. 2.15-2.17 | velocity Verlet

struct Species {
  std::string name;
  double density = 2525;       // rho_s [kg/m^3]
  double radius = 55e-6;       // mean R_p [m]
  double radiusSigma = 0;      // Gaussian sigma of R_p [m]
  double radiusMin = 55e-6;    // truncation of the distribution [m]
  double radiusMax = 55e-6;    // [m]
  int count = 0;               // mobile particles of this species
  std::array<float, 3> color{0.8f, 0.8f, 0.8f};  // sRGB [0, 1]
};

// Contact law parameters of one pair type (species-species or species-wall), derived once.
struct PairParameters {
  double normalStiffness = 0;      // k_n [N/m], eq. 2.2
  double tangentialStiffness = 0;  // k_t [N/m], eq. 2.18
  double negativeTangentialCompliance = 0;  // -1 / k_t [m/N], set with k_t (the sliding spring, no division per contact)
  double normalDamping = 0;        // c_n: eta_n = c_n sqrt(m_eff) [sqrt(kg)/s], eq. 2.7 with k_n folded in
  double tangentialDamping = 0;    // c_t: eta_t = c_t sqrt(m_eff) (m'_eff = 2/7 m_eff folded in), eq. 2.8
  double friction = 0;             // mu [-], eq. 2.5
  double restitutionNormal = 1;    // e_n [-], eq. 2.6 (kept for reports)
  double restitutionTangential = 1;  // e_t [-]
};

// A wall plane: points x with dot(normal, x) >= offset are inside. Walls of eq. 2.10. In a rigid box
// every plane is fixed in the particle frame; with lab-frame walls that move relative to each other
// (gas.moving_walls, thesis §2.3) a plane moves with motion * (z_box(t) - A) along z relative to
// the particle frame (the bottom plate's frame): a z-normal plane shifts its offset, the side walls
// only get the velocity motion * v_box(t) e_z, which enters the tangential part of the contact.
struct Plane {
  Vec3 normal;        // unit, pointing into the domain
  double offset = 0;  // [m] at z_box = A (the rest position)
  std::string name;   // "x-", "x+", ..., or "plane N"
  double motion = 0;  // s in {-1, 0, +1} [-] (0: fixed in the particle frame)
};

// One large sphere among small ones (thesis ch. 6): its own neighbor list through the cell grid,
// not coupled to the gas (void fraction and drag leave it out), released at releaseTime.
struct Intruder {
  bool enabled = false;
  int species = -1;            // its species index (the last one, count 1)
  Vec3 position;               // centre held until the release [m] box frame
  Vec3 velocity;               // velocity given at the release [m/s]
  double surfaceGap = -1;      // >= 0: at the release z = top of the bed + R + gap [m]; < 0: z as held
  double releaseTime = 0;      // [s]; before it the sphere is held still
  bool guided = true;          // frictionless front/back guide walls: y fixed, no contact with y-/y+
  double moveSkin = 0;         // [m] intruder displacement that triggers its own list rebuild
};

// What `vibrobed run` measures besides stats.csv ([analysis] in the scene, docs/scenes.md).
enum class FieldMode { None, PhaseLocked, Sampled };  // off | displacements over 1/f (eqs. 3.4-3.5) | velocities every interval (§5.6)
struct AnalysisSettings {
  FieldMode field = FieldMode::None;
  bool frontLayer = true;      // centres within one diameter of the front wall (PIV's view) | all particles
  double fieldStart = 0;       // [s] averaging starts
  double fieldInterval = 0.04; // [s] Sampled: spacing of the fields (thesis §5.6.2: 25 Hz)
  double fieldWindow = 0.02;   // [m] interrogation area side
  double fieldOverlap = 0.75;  // [-]
  double fieldZMin = 0;        // [m] analysed area: window centres within [zMin, zMax] (zMax 0 = box height)
  double fieldZMax = 0;
  double voidBin = 0;          // [m] bin height of the intruder column (0 = 2 small diameters)
};

struct Box {
  Vec3 size;  // L_x (width), L_y (depth), L_z (height) [m]; box frame origin at the bottom-left-front corner
};

struct Model {
  std::string name;                  // scene name
  std::string description;           // scene.description, shown by the GUI under the scene picker
  std::string sourcePath;            // scene file
  std::vector<Species> species;      // mobile species (glued wall particles use a species too)
  int nSpecies = 0;
  std::vector<PairParameters> pairs;      // (nSpecies x nSpecies), symmetric, eqs. 2.2-2.9
  std::vector<PairParameters> wallPairs;  // (nSpecies), walls: infinite mass and radius, eq. 2.10
  Box box;
  std::vector<Plane> planes;         // the six box faces (those not disabled) + extra planes
  bool movingPlanes = false;         // some plane has motion != 0 (sim/particle_frame.h)
  bool frameFixed = false;           // the particle frame rests in the lab at z = A (bottom plate fixed)
  double sideWallMotion = 0;         // Plane::motion of the side walls x-, x+, y-, y+ [-] (renderer)
  double topWallMotion = 0;          // Plane::motion of the top plate z+ [-]
  Vibration vibration;               // eqs. 2.22-2.24
  Vec3 gravity{0, 0, -9.81};         // g [m/s^2] in the lab
  GasModel gas;
  Intruder intruder;
  AnalysisSettings analysis;

  Integrator integrator = Integrator::FirstOrder;
  double particleTimeStep = 0;       // Delta t [s], eq. 2.20
  double stepsPerContact = 10;       // K_N actually achieved for the reference pair [-], eq. 2.20
  double contactTime = 0;            // t_contact,n of the reference pair [s], eq. 2.18
  double gasTimeStep = 0;            // DT [s]; == particleTimeStep * particleStepsPerGasStep
  int particleStepsPerGasStep = 1;   // Delta t sub-steps inside each DT (fig. 2.13)
  double requestedParticleStep = 0;  // time.particle_step as given [s]; 0 = automatic from K_N (guard.h)

  double neighborSkin = 0;           // Verlet skin [m], eq. 2.21
  int sortEveryRebuilds = 20;        // spatial re-sort of particle memory every N list builds
  double maxOverlapLimit = 0.05;     // checkState: overlap / d above this stops the run [-]
  bool strictOverlap = false;        // guard: refuse (not warn) an expected overlap above 1 % of d
  double bedHeight = 0;              // top of the packed mobile particles at compile time [m] (guard)

  bool tangentialHistory = true;     // false when every mu (pairs and walls) is 0
  double endTime = 0;                // simulated time of a run [s]
  double settleTime = 0;             // settling before the vibration starts (t < 0) [s]
  double outputInterval = 0;         // stats.csv row spacing [s]
  unsigned long long seed = 1;       // packing and radius draws

  const PairParameters& pair(int a, int b) const { return pairs[a * nSpecies + b]; }
  bool isIntruder(int speciesIndex) const { return intruder.enabled && speciesIndex == intruder.species; }
};

}  // namespace vibrobed::sim
