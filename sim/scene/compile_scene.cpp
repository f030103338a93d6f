// Scene -> Model + State (STYLE.md §1). Every scene key is read here (docs/scenes.md lists them);
// pair parameters follow thesis eqs. 2.7-2.9 and 2.18, the time step eq. 2.20.
#include "sim/scene/compile_scene.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "sim/coupling/drag.h"
#include "sim/dem/packing.h"
#include "sim/gas/compile_gas.h"
#include "sim/guard.h"
#include "sim/particle_frame.h"

namespace vibrobed::sim {

namespace {

// -2 ln e / sqrt(pi^2 + ln^2 e), the damping factor of eqs. 2.7-2.8 (-> 2 for e -> 0)
double dampingFactor(double e) {
  if (e <= 0) return 2.0;
  const double l = std::log(e);
  return -2.0 * l / std::sqrt(M_PI * M_PI + l * l);
}

double particleMass(double density, double radius) { return density * 4.0 / 3.0 * M_PI * radius * radius * radius; }

struct ContactInput {
  double en, et, mu;
};

void readSpecies(SceneReader& r, Model& m) {
  const size_t n = r.arraySize("species");
  if (n == 0) throw r.error("species", "1 to " + std::to_string(kMaxSpecies) + " [[species]] tables", "a scene needs at least one species");
  if (n > static_cast<size_t>(kMaxSpecies)) throw r.error("species", "at most " + std::to_string(kMaxSpecies), "too many species");
  for (size_t s = 0; s < n; ++s) {
    const std::string k = "species[" + std::to_string(s) + "].";
    Species sp;
    sp.name = r.text(k + "name", "species" + std::to_string(s));
    for (const Species& other : m.species)
      if (other.name == sp.name) throw r.error(k + "name", "unique names", "duplicate species name \"" + sp.name + "\"");
    sp.density = r.number(k + "density", 2525, Range::closed(1, 1e5, "kg/m^3"));
    sp.radius = r.number(k + "radius", 55e-6, Range::closed(1e-7, 1.0, "m"));
    sp.radiusSigma = r.number(k + "radius_sigma", 0, Range::closed(0, 0.3 * sp.radius, "m (<= 0.3 radius)"));
    const double cut = r.number(k + "radius_truncation", 2.5, Range::closed(0.5, 4, "sigmas"));
    sp.radiusMin = sp.radius - cut * sp.radiusSigma;
    sp.radiusMax = sp.radius + cut * sp.radiusSigma;
    sp.count = r.integer(k + "count", 0, Range::closed(0, 5e6));
    const auto c = r.numbers(k + "color", {0.8, 0.8, 0.8}, 3, Range::closed(0, 1));
    sp.color = {static_cast<float>(c[0]), static_cast<float>(c[1]), static_cast<float>(c[2])};
    m.species.push_back(sp);
  }
  m.nSpecies = static_cast<int>(n);
}

int speciesIndex(SceneReader& r, const Model& m, const std::string& key, const std::string& name) {
  std::string names;
  for (int s = 0; s < m.nSpecies; ++s) {
    if (m.species[s].name == name) return s;
    names += (names.empty() ? "" : " | ") + m.species[s].name;
  }
  throw r.error(key, names, "unknown species \"" + name + "\"");
}

void readContacts(SceneReader& r, Model& m) {
  const double kn = r.number("contact.normal_stiffness", 20.0, Range::closed(1e-6, 1e9, "N/m"));
  const double ktGiven = r.number("contact.tangential_stiffness", 0, Range::nonNegative(1e9, "N/m (0 = eq. 2.18)"));
  const Range unit = Range::closed(0, 1);
  ContactInput pp{r.number("contact.restitution_normal", 0.97, unit), r.number("contact.restitution_tangential", 0.33, unit),
                  r.number("contact.friction", 0.1, Range::nonNegative(1000))};
  ContactInput pw{r.number("contact.wall_restitution_normal", pp.en, unit),
                  r.number("contact.wall_restitution_tangential", pp.et, unit),
                  r.number("contact.wall_friction", pp.mu, Range::nonNegative(1000))};
  std::vector<ContactInput> table(m.nSpecies * m.nSpecies, pp);
  const size_t nOverride = r.arraySize("contact.pair");
  for (size_t i = 0; i < nOverride; ++i) {
    const std::string k = "contact.pair[" + std::to_string(i) + "].";
    const auto names = r.texts(k + "species", {});
    if (names.size() != 2) throw r.error(k + "species", "two species names", "a pair override names exactly two species");
    const int a = speciesIndex(r, m, k + "species", names[0]), b = speciesIndex(r, m, k + "species", names[1]);
    ContactInput c = table[a * m.nSpecies + b];
    c.en = r.number(k + "restitution_normal", c.en, unit);
    c.et = r.number(k + "restitution_tangential", c.et, unit);
    c.mu = r.number(k + "friction", c.mu, Range::nonNegative(1000));
    table[a * m.nSpecies + b] = table[b * m.nSpecies + a] = c;
  }
  m.pairs.clear();
  for (const ContactInput& c : table) m.pairs.push_back(derivePair(kn, ktGiven, c.en, c.et, c.mu));
  m.wallPairs.assign(m.nSpecies, derivePair(kn, ktGiven, pw.en, pw.et, pw.mu));
  const size_t nWall = r.arraySize("contact.wall");
  for (size_t i = 0; i < nWall; ++i) {
    const std::string k = "contact.wall[" + std::to_string(i) + "].";
    const int s = speciesIndex(r, m, k + "species", r.text(k + "species", ""));
    ContactInput c = pw;
    c.en = r.number(k + "restitution_normal", c.en, unit);
    c.et = r.number(k + "restitution_tangential", c.et, unit);
    c.mu = r.number(k + "friction", c.mu, Range::nonNegative(1000));
    m.wallPairs[s] = derivePair(kn, ktGiven, c.en, c.et, c.mu);
  }
}

void readBox(SceneReader& r, Model& m) {
  const auto size = r.numbers("box.size", {8.25e-3, 0.65e-3, 10e-3}, 3, Range::positive(100, "m"));
  m.box.size = {size[0], size[1], size[2]};
  const std::vector<std::string> faces = {"x-", "x+", "y-", "y+", "z-", "z+"};
  std::vector<std::string> walls = r.has("box.walls") ? r.texts("box.walls", faces) : faces;
  const Vec3 L = m.box.size;
  const Plane all[6] = {{{1, 0, 0}, 0, "x-"},  {{-1, 0, 0}, -L.x, "x+"}, {{0, 1, 0}, 0, "y-"},
                        {{0, -1, 0}, -L.y, "y+"}, {{0, 0, 1}, 0, "z-"},  {{0, 0, -1}, -L.z, "z+"}};
  m.planes.clear();
  for (const Plane& p : all)
    if (std::find(walls.begin(), walls.end(), p.name) != walls.end()) m.planes.push_back(p);
  const size_t nExtra = r.arraySize("box.plane");
  for (size_t i = 0; i < nExtra; ++i) {
    const std::string k = "box.plane[" + std::to_string(i) + "].";
    const auto point = r.numbers(k + "point", {0, 0, 0}, 3, Range::closed(-100, 100, "m"));
    const auto normal = r.numbers(k + "normal", {0, 0, 1}, 3, Range::closed(-1, 1));
    const Vec3 n{normal[0], normal[1], normal[2]};
    const double len = norm(n);
    if (len < 1e-9) throw r.error(k + "normal", "a non-zero vector", "the plane normal is zero");
    Plane p{(1.0 / len) * n, 0, "plane " + std::to_string(i)};
    p.offset = dot(p.normal, Vec3{point[0], point[1], point[2]});
    m.planes.push_back(p);
  }
}

void readVibration(SceneReader& r, Model& m) {
  const double g = r.number("physics.gravity", 9.81, Range::nonNegative(1000, "m/s^2"));
  m.gravity = {0, 0, -g};
  m.vibration.frequency = r.number("vibration.frequency", 0, Range::nonNegative(1e4, "Hz"));
  const bool hasA = r.has("vibration.amplitude"), hasG = r.has("vibration.gamma");
  if (hasA && hasG) throw r.error("vibration.gamma", "either amplitude or gamma", "give the amplitude or Gamma, not both");
  if (hasG) {
    const double gamma = r.number("vibration.gamma", 0, Range::nonNegative(100));
    const double w = m.vibration.omega();
    if (gamma > 0 && w == 0) throw r.error("vibration.frequency", "(0, 1e4] Hz", "Gamma > 0 needs a frequency");
    if (g == 0 && gamma > 0) throw r.error("vibration.gamma", "amplitude instead", "Gamma is undefined without gravity");
    m.vibration.amplitude = w > 0 ? gamma * g / (w * w) : 0;  // eq. 2.24
  } else {
    m.vibration.amplitude = r.number("vibration.amplitude", 0, Range::nonNegative(0.1, "m"));
  }
  m.vibration.startTime = 0;
}

void readGluedWalls(SceneReader& r, Model& m, State& st, PackingOptions& pack) {
  pack.regionLo = {0, 0, 0};
  pack.regionHi = m.box.size;
  if (!r.has("box.rough_walls")) return;
  const std::vector<std::string> faces = r.texts("box.rough_walls.faces", {"x-", "x+", "y-", "y+"});
  const int s = speciesIndex(r, m, "box.rough_walls.species", r.text("box.rough_walls.species", m.species[0].name));
  const double radius = r.number("box.rough_walls.radius", m.species[s].radius, Range::closed(1e-7, 1.0, "m"));
  const double spacing = r.number("box.rough_walls.spacing", 2 * radius, Range::closed(2 * radius, 1.0, "m (>= 2 radius)"));
  const double height = r.number("box.rough_walls.height", m.box.size.z, Range::positive(m.box.size.z, "m"));
  const Vec3 L = m.box.size;
  double beads = 0;
  for (const std::string& f : faces)
    beads += std::max(1.0, std::floor((f[0] == 'x' ? L.y : L.x) / spacing + 1e-9)) * (std::floor((height - radius) / spacing + 1e-9) + 1);
  if (beads > kMaxParticles)
    throw r.error("box.rough_walls.spacing", "a spacing giving at most " + formatNumber(kMaxParticles) + " glued beads",
                  formatNumber(beads) + " glued beads");
  for (const std::string& f : faces) {
    const bool isX = f[0] == 'x';
    const double across = isX ? L.y : L.x;  // the wall's horizontal extent
    const int nColumns = std::max(1, static_cast<int>(std::floor(across / spacing + 1e-9)));
    const double margin = (across - (nColumns - 1) * spacing) / 2;  // centred columns
    const int nRows = static_cast<int>(std::floor((height - radius) / spacing + 1e-9)) + 1;
    // cubic stacking: centres one radius off the face (beads touch the wall), thesis ch. 3
    const double normalPos = f[1] == '-' ? radius : (isX ? L.x : L.y) - radius;
    for (int c = 0; c < nColumns; ++c)
      for (int k = 0; k < nRows; ++k) {
        const double t = margin + c * spacing, z = radius + k * spacing;
        const Vec3 p = isX ? Vec3{normalPos, t, z} : Vec3{t, normalPos, z};
        appendParticle(st, p, radius, m.species[s].density, s, true);
      }
    const double layer = 2 * radius;
    if (f == "x-") pack.regionLo.x = layer;
    if (f == "x+") pack.regionHi.x = L.x - layer;
    if (f == "y-") pack.regionLo.y = layer;
    if (f == "y+") pack.regionHi.y = L.y - layer;
  }
}

// lab-frame walls that move relative to each other (gas.moving_walls other than "both", thesis
// §2.3): the particles stay in the frame of the bottom plate (sim/particle_frame.h); with a
// vibrating bottom (a piston) the side walls and the top are fixed in the lab and move with
// -v_box(t) in that frame, with a fixed bottom the particle frame is the lab frame and only a
// moving top plate moves (+v_box(t)). Also in vacuum (gas.pressure = 0): the walls still move.
void setWallMotion(Model& m) {
  const GasModel& gas = m.gas;
  if (!gas.labFrame() || (gas.bottomMoves && gas.topMoves) || m.vibration.amplitude == 0) return;
  m.frameFixed = !gas.bottomMoves;
  const double frame = gas.bottomMoves ? 1.0 : 0.0;  // the particle frame's motion in the lab, in units of z_box - A
  m.sideWallMotion = 0.0 - frame;
  m.topWallMotion = (gas.topMoves ? 1.0 : 0.0) - frame;
  for (Plane& p : m.planes) {
    if (p.name == "z-") continue;
    p.motion = p.name == "z+" ? m.topWallMotion : m.sideWallMotion;
    m.movingPlanes = m.movingPlanes || p.motion != 0;
  }
}

// the combinations with moving walls that vibrobed does not model, refused before stepping
void checkWallMotion(SceneReader& r, const Model& m) {
  if (!m.movingPlanes) return;
  int mobile = 0;
  for (const Species& sp : m.species) mobile += sp.count;
  const std::string mode = m.gas.bottomMoves ? "\"bottom\"" : "\"top\"";
  for (const Plane& p : m.planes)
    if (mobile > 0 && p.name.rfind("plane", 0) == 0)
      throw r.error("box.plane", "no extra planes with gas.moving_walls = " + mode + " (or gas.moving_walls = \"both\")",
                    "an extra plane would have to move with one of the walls; vibrobed does not model it");
  if (r.has("box.rough_walls"))
    for (const std::string& f : r.texts("box.rough_walls.faces", {"x-", "x+", "y-", "y+"}))
      for (const Plane& p : m.planes)
        if (p.name == f && p.motion != 0)
          throw r.error("box.rough_walls.faces", "faces fixed to the bottom plate (here: z-" +
                            std::string(m.sideWallMotion == 0 ? ", x-, x+, y-, y+" : "") + ") with gas.moving_walls = " + mode,
                        "glued beads on wall " + f + " would move relative to the particles' frame; vibrobed does not model it");
  if (m.intruder.enabled)
    throw r.error("intruder", "no intruder with gas.moving_walls = " + mode + " (or gas.moving_walls = \"both\")",
                  "the intruder's wall contacts are fixed to the box");
}

// [intruder]: one large sphere as an extra species (thesis ch. 6); its particle is added after the deposit
void readIntruderSpecies(SceneReader& r, Model& m) {
  if (!r.has("intruder")) return;
  if (m.nSpecies >= kMaxSpecies) throw r.error("intruder", "at most " + std::to_string(kMaxSpecies - 1) + " species with an intruder", "too many species");
  Intruder& in = m.intruder;
  Species sp;
  sp.name = r.text("intruder.name", "intruder");
  for (const Species& other : m.species)
    if (other.name == sp.name) throw r.error("intruder.name", "a name no species has", "duplicate species name \"" + sp.name + "\"");
  sp.radius = sp.radiusMin = sp.radiusMax = r.number("intruder.radius", 7.5e-3, Range::positive(1.0, "m"));
  sp.density = r.number("intruder.density", 1400, Range::positive(1e5, "kg/m^3"));
  const auto c = r.numbers("intruder.color", {0.85, 0.25, 0.2}, 3, Range::closed(0, 1));
  sp.color = {static_cast<float>(c[0]), static_cast<float>(c[1]), static_cast<float>(c[2])};
  const Vec3 L = m.box.size;
  const auto p = r.numbers("intruder.position", {0.5 * L.x, 0.5 * L.y, L.z - sp.radius}, 3, Range::closed(-100, 100, "m"));
  const auto v = r.numbers("intruder.velocity", {0, 0, 0}, 3, Range::closed(-1000, 1000, "m/s"));
  in.position = {p[0], p[1], p[2]};
  in.velocity = {v[0], v[1], v[2]};
  in.surfaceGap = r.number("intruder.surface_gap", -1, Range::closed(-1, 100, "m (< 0 = keep position.z)"));
  in.releaseTime = r.number("intruder.release_time", 0, Range::nonNegative(1e6, "s"));
  in.guided = r.boolean("intruder.guided", true);
  in.moveSkin = r.number("intruder.move_skin", 0, Range::nonNegative(1.0, "m (0 = 2 neighbor skins)"));
  if (in.position.x < sp.radius || in.position.x > L.x - sp.radius || in.position.z < sp.radius || in.position.z > L.z - sp.radius)
    throw r.error("intruder.position", "inside the box by one radius in x and z", "the intruder does not fit at this position");
  in.enabled = true;
  in.species = m.nSpecies;
  m.species.push_back(sp);
  ++m.nSpecies;
}

void readAnalysis(SceneReader& r, Model& m) {
  AnalysisSettings& a = m.analysis;
  const std::string mode = r.choice("analysis.velocity_field", "none", {"none", "phase-locked", "sampled"});
  a.field = mode == "phase-locked" ? FieldMode::PhaseLocked : mode == "sampled" ? FieldMode::Sampled : FieldMode::None;
  a.frontLayer = r.choice("analysis.field_layer", "front", {"front", "all"}) == "front";
  a.fieldStart = r.number("analysis.field_start", 0, Range::nonNegative(1e6, "s"));
  a.fieldInterval = r.number("analysis.field_interval", 0.04, Range::positive(1e6, "s"));
  a.fieldWindow = r.number("analysis.field_window", 0.02, Range::positive(100, "m"));
  a.fieldOverlap = r.number("analysis.field_overlap", 0.75, Range::closed(0, 0.9));
  a.fieldZMin = r.number("analysis.field_z_min", 0, Range::nonNegative(m.box.size.z, "m"));
  a.fieldZMax = r.number("analysis.field_z_max", 0, Range::nonNegative(m.box.size.z, "m (0 = box height)"));
  a.voidBin = r.number("analysis.void_bin", 0, Range::nonNegative(m.box.size.z, "m (0 = 2 small diameters)"));
  const double fit = std::min(m.box.size.x, m.box.size.z);
  if (a.field != FieldMode::None && a.fieldWindow > fit)
    throw r.error("analysis.field_window", "(0, " + formatNumber(fit) + "] m", "the window is larger than the box width or height");
  if (a.field == FieldMode::PhaseLocked && m.vibration.frequency <= 0)
    throw r.error("analysis.velocity_field", "\"sampled\" or \"none\" without vibration", "a phase-locked field needs a vibration frequency");
}

void addIntruderParticle(SceneReader& r, Model& m, State& st) {
  if (!m.intruder.enabled) return;
  const Species& sp = m.species[m.intruder.species];
  for (int i = 0; i < st.nParticles; ++i)
    if (norm(st.position[i] - m.intruder.position) < sp.radius + st.radius[i])
      throw r.error("intruder.position", "a position above the bed", "the intruder overlaps particle " + std::to_string(st.id[i]) + " of the initial packing");
  appendParticle(st, m.intruder.position, sp.radius, sp.density, m.intruder.species, false);
  m.species[m.intruder.species].count = 1;
}

}  // namespace

PairParameters derivePair(double kn, double ktGiven, double en, double et, double mu) {
  PairParameters p;
  p.normalStiffness = kn;
  // eq. 2.18: equal normal and tangential contact times; m_eff / m'_eff = 7/2 (eq. 2.9)
  const double ln = en > 0 ? std::log(en) : 0, lt = et > 0 ? std::log(et) : 0;
  p.tangentialStiffness = ktGiven > 0 ? ktGiven : kn * (2.0 / 7.0) * (M_PI * M_PI + lt * lt) / (M_PI * M_PI + ln * ln);
  p.normalDamping = dampingFactor(en) * std::sqrt(kn);                               // eq. 2.7
  p.tangentialDamping = dampingFactor(et) * std::sqrt(p.tangentialStiffness * 2.0 / 7.0);  // eq. 2.8 with m'_eff
  p.negativeTangentialCompliance = -1.0 / p.tangentialStiffness;
  p.friction = mu;
  p.restitutionNormal = en;
  p.restitutionTangential = et;
  return p;
}

double contactDuration(double kn, double e, double meff) {
  const double l = e > 0 ? std::log(e) : 0;
  return std::sqrt((M_PI * M_PI + l * l) / (kn / meff));  // eq. 2.18
}

double shortestContactTime(const Model& m, bool smallest) {
  double t = 1e300;
  for (int a = 0; a < m.nSpecies; ++a) {
    const Species& A = m.species[a];
    const double ma = particleMass(A.density, smallest ? A.radiusMin : A.radius);
    for (int b = a; b < m.nSpecies; ++b) {
      const Species& B = m.species[b];
      const double mb = particleMass(B.density, smallest ? B.radiusMin : B.radius);
      const PairParameters& p = m.pair(a, b);
      t = std::min(t, contactDuration(p.normalStiffness, p.restitutionNormal, ma * mb / (ma + mb)));
    }
    const PairParameters& w = m.wallPairs[a];
    t = std::min(t, contactDuration(w.normalStiffness, w.restitutionNormal, ma));  // eq. 2.10
  }
  return t;
}

double minimumStepsPerContact(const Model& m) { return shortestContactTime(m, true) / m.particleTimeStep; }

void finalizeTimeStep(Model& m, double requested, const std::string& key, std::vector<std::string>* notices) {
  m.contactTime = shortestContactTime(m, false);
  double dt = requested > 0 ? requested : m.contactTime / m.stepsPerContact;  // eq. 2.20
  const double limit = shortestContactTime(m, true) / kMinStepsPerContact;
  if (dt > limit) {
    if (requested > 0)
      throw SceneError("", key, 0, "<= " + formatNumber(limit) + " s",
                       "time step " + formatNumber(dt) + " s gives fewer than 5 steps per contact for the lightest pair");
    if (notices)
      notices->push_back("time.steps_per_contact: automatic dt shortened from " + formatNumber(dt) + " s to " +
                         formatNumber(limit) + " s so that the lightest pair (smallest radius) gets 5 steps per contact");
    dt = limit;
  }
  if (!(dt > 0) || !std::isfinite(dt))
    throw SceneError("", key, 0, "particles with a finite, non-zero contact time", "the particle step is " + formatNumber(dt) + " s");
  // fit a whole number of particle steps into each gas step DT (fig. 2.13)
  if (m.gasTimeStep > 0) {
    if (m.gasTimeStep / dt > kMaxStepsPerGasStep)
      throw SceneError("", "gas.time_step", 0, "<= " + formatNumber(kMaxStepsPerGasStep * dt) + " s",
                       "more than " + formatNumber(kMaxStepsPerGasStep) + " particle steps of " + formatNumber(dt) +
                           " s in one gas step");
    m.particleStepsPerGasStep = std::max(1, static_cast<int>(std::ceil(m.gasTimeStep / dt - 1e-9)));
    dt = m.gasTimeStep / m.particleStepsPerGasStep;
  } else {
    m.particleStepsPerGasStep = 1;
  }
  m.particleTimeStep = dt;
  m.stepsPerContact = m.contactTime / dt;
  bool anyFriction = false;
  for (const PairParameters& p : m.pairs) anyFriction = anyFriction || p.friction > 0;
  for (const PairParameters& p : m.wallPairs) anyFriction = anyFriction || p.friction > 0;
  m.tangentialHistory = anyFriction;
}

namespace {

// the whole compile, or (keysOnly) up to the check that every key was read: every key, type and
// range checked, no packing, no guard
Compiled compileUpTo(const Scene& scene, bool keysOnly) {
  SceneReader r(scene);
  Compiled c;
  Model& m = c.model;
  State& st = c.state;
  m.sourcePath = scene.path;
  m.name = r.text("scene.name", scene.path.empty() ? "inline" : scene.path);
  m.description = r.text("scene.description", "");
  m.seed = static_cast<unsigned long long>(r.integer("scene.seed", 1, Range::closed(0, 2147483647)));

  readSpecies(r, m);
  readBox(r, m);
  readIntruderSpecies(r, m);
  readContacts(r, m);
  readVibration(r, m);

  const std::string scheme = r.choice("time.integrator", "first-order", {"first-order", "verlet"});
  m.integrator = scheme == "verlet" ? Integrator::VelocityVerlet : Integrator::FirstOrder;
  m.stepsPerContact = r.number("time.steps_per_contact", 10, Range::closed(kMinStepsPerContact, 1000));
  const double requestedDt = r.number("time.particle_step", 0, Range::nonNegative(1, "s (0 = from steps_per_contact)"));
  m.endTime = r.number("time.end", 1.0, Range::nonNegative(1e6, "s"));
  m.outputInterval = r.number("output.interval", 0.01, Range::positive(1e6, "s"));
  compileGas(r, m);  // [gas], docs/scenes.md
  m.gasTimeStep = m.gas.enabled ? m.gas.timeStep : 0;

  double rMaxAll = 0, rMinAll = 1e300;
  for (int k = 0; k < m.nSpecies; ++k)  // the skin follows the small particles, not the intruder
    if (!m.isIntruder(k)) rMaxAll = std::max(rMaxAll, m.species[k].radiusMax), rMinAll = std::min(rMinAll, m.species[k].radiusMin);
  const double skin = r.number("neighbor.skin", 0, Range::nonNegative(10 * rMaxAll, "m (0 = automatic)"));
  m.sortEveryRebuilds = r.integer("neighbor.sort_every", 20, Range::closed(0, 1e6));
  m.maxOverlapLimit = r.number("check.max_overlap", 0.05, Range::closed(1e-4, 0.5, "fraction of d"));
  m.strictOverlap = r.boolean("check.strict_overlap", false);

  // the particles the arrays can hold (the neighbor and packing grids coarsen themselves)
  double total = 0;
  for (const Species& s : m.species) total += s.count;
  if (total > kMaxParticles)
    throw r.error("species", "at most " + formatNumber(kMaxParticles) + " particles in all", formatNumber(total) + " particles");

  setWallMotion(m);
  checkWallMotion(r, m);
  PackingOptions pack;
  readGluedWalls(r, m, st, pack);
  // a moving lid: deposit below its lowest position over the stroke (sim/particle_frame.h)
  for (const Plane& p : m.planes)
    if (p.name == "z+") pack.regionHi.z = std::min(pack.regionHi.z, -p.offset - planeReach(m, p));
  pack.layered = r.choice("packing.mode", "mixed", {"mixed", "layered"}) == "layered";
  pack.candidates = r.integer("packing.candidates", 32, Range::closed(1, 256));
  m.settleTime = r.number("packing.settle_time", 0.0, Range::nonNegative(100, "s"));
  const double vibStart = r.number("vibration.start_time", 0.0, Range::nonNegative(1e6, "s"));
  readAnalysis(r, m);
  r.checkAllKeysUsed();
  if (keysOnly) return c;

  m.requestedParticleStep = requestedDt;

  const int failed = depositParticles(m, pack, st);
  if (failed > 0) {
    int total = 0;
    for (const Species& s : m.species) total += s.count;
    throw r.error("species", "fewer particles or a taller box",
                  std::to_string(failed) + " of " + std::to_string(total) + " particles do not fit in the box (" +
                      formatNumber(m.box.size.x) + " x " + formatNumber(m.box.size.y) + " x " + formatNumber(m.box.size.z) + " m)");
  }
  // bed height for the guard: the deposited top, or the solids settled at a packing fraction of
  // 0.6 over the free floor if lower (the deposition is looser than a settled bed)
  double top = 0, solids = 0;
  for (int i = 0; i < st.nParticles; ++i)
    if (st.invMass[i] > 0) {
      top = std::max(top, st.position[i].z + st.radius[i]);
      solids += 4.0 / 3.0 * M_PI * std::pow(st.radius[i], 3);
    }
  const double floor = (pack.regionHi.x - pack.regionLo.x) * (pack.regionHi.y - pack.regionLo.y);
  m.bedHeight = floor > 0 ? std::min(top, solids / (0.6 * floor)) : top;

  // the stability guard: time steps, plate stroke, expected overlap (sim/guard.h)
  try {
    c.notices = guardModel(m, GuardSource::Scene);
  } catch (const SceneError& e) {
    throw GuardRefusal(r.error(e.key, e.allowed, e.detail));
  }

  // automatic skin (eq. 2.21): 0.2 R_max, or what the plate speed covers in ~25 steps if more, so
  // that a fast vibrated bed of small particles does not rebuild its lists every few steps
  m.neighborSkin = skin > 0 ? skin
                            : std::max(0.2 * rMaxAll, 50.0 * m.vibration.amplitude * m.vibration.omega() * m.particleTimeStep);
  if (m.intruder.enabled && m.intruder.moveSkin == 0) m.intruder.moveSkin = 2 * m.neighborSkin;
  addIntruderParticle(r, m, st);
  // the run starts settling at t = -settle_time; the vibration starts at vibration.start_time >= 0
  m.vibration.startTime = vibStart;
  st.time = -m.settleTime;
  initGasState(m, st);  // eps from the packing, hydrostatic p, drag coefficients
  return c;
}

}  // namespace

Compiled compileScene(const Scene& scene) { return compileUpTo(scene, false); }

void checkSceneValues(const Scene& scene) { compileUpTo(scene, true); }

}  // namespace vibrobed::sim
