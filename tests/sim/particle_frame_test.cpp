// Particles between lab-frame walls that move relative to each other (issue 8 item 2, thesis §2.3,
// eq. 2.10 with the wall velocity): sim/particle_frame.cpp, the wall contacts of sim/dem/contacts.cpp
// and the piston-bed preset.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>

#include "sim/errors.h"
#include "sim/gas/flow_solver.h"
#include "sim/particle_frame.h"
#include "support/fixture.h"

using namespace vibrobed;
using sim::Vec3;

namespace {

// a small bed in vacuum in a tall box, top plate far above it, frictionless walls
std::string equivalenceBed(const std::string& movingWalls) {
  return R"([box]
size = [1.32e-3, 0.65e-3, 12e-3]
[[species]]
name = "glass"
density = 2525
radius = 55e-6
radius_sigma = 7.5e-6
count = 300
[contact]
normal_stiffness = 20.0
restitution_normal = 0.97
restitution_tangential = 0.33
friction = 0.1
wall_friction = 0
[vibration]
frequency = 55.0
amplitude = 0.9e-3
[packing]
settle_time = 0.01
[check]
max_overlap = 0.3
[gas]
pressure = 0
frame = "lab"
moving_walls = ")" + movingWalls + "\"\n";
}

double labVelocityZ(const sim::Model& m, const sim::State& s, int i) { return s.velocity[i].z + sim::particleFrameAt(m, s.time).v; }

}  // namespace

// 1. a piston whose top plate never reaches the bed and whose side walls are frictionless is the
// rigid box: the same trajectory, same seed, same steps
TEST(ParticleFrame, PistonEqualsRigidBoxWhenTheTopIsFarAndSideWallsFrictionless) {
  sim::Compiled rigid = test::compileInline(equivalenceBed("both"));
  sim::Compiled piston = test::compileInline(equivalenceBed("bottom"));
  ASSERT_FALSE(rigid.model.movingPlanes);
  ASSERT_TRUE(piston.model.movingPlanes);
  ASSERT_EQ(rigid.state.nParticles, piston.state.nParticles);
  sim::Workspace wa, wb;
  sim::prepareWorkspace(rigid.model, rigid.state, wa, 1);
  sim::prepareWorkspace(piston.model, piston.state, wb, 1);
  double maxTop = 0;
  while (rigid.state.time < 0.04) {  // two periods after the settling
    sim::step(rigid.model, rigid.state, wa);
    sim::step(piston.model, piston.state, wb);
    for (int i = 0; i < piston.state.nParticles; ++i) maxTop = std::max(maxTop, piston.state.position[i].z);
  }
  ASSERT_EQ(rigid.state.step, piston.state.step);
  double dx = 0, dv = 0;
  for (int i = 0; i < rigid.state.nParticles; ++i) {
    dx = std::max(dx, sim::norm(rigid.state.position[i] - piston.state.position[i]));
    dv = std::max(dv, sim::norm(rigid.state.velocity[i] - piston.state.velocity[i]));
  }
  const double lowestTop = 12e-3 - 0.9e-3;
  std::printf("rigid box vs piston (top far, frictionless side walls) after %lld steps: max |dx| = %.3g m, "
              "max |dv| = %.3g m/s; highest centre %.4g m, lid's lowest position %.4g m; hashes %llx / %llx\n",
              rigid.state.step, dx, dv, maxTop, lowestTop, sim::stateHash(rigid.state), sim::stateHash(piston.state));
  EXPECT_LT(maxTop + 70e-6, lowestTop);  // the top plate was never touched
  EXPECT_EQ(dx, 0.0);
  EXPECT_EQ(dv, 0.0);
}

namespace {
// the lid (moving_walls = "top") at A w onto a bead at rest, or a bead at `speed` onto the fixed lid
// (moving_walls = "none") from `gap`; returns e = -(relative velocity out) / (relative velocity in)
struct LidImpact {
  double ratio = 0, lidSpeed = 0, beadAfter = 0, stepsPerContact = 0, firstOverlap = 0, dt = 0;
};
LidImpact lidImpact(bool lidMoves, const std::string& timeKeys, double gap = 1e-6, double speed = 0) {
  sim::Compiled c = test::compileInline(R"([box]
size = [0.01, 0.01, 0.05]
[[species]]
name = "glass"
density = 2525
radius = 1e-3
count = 0
[contact]
normal_stiffness = 1e4
restitution_normal = 0.97
friction = 0
[physics]
gravity = 0
[vibration]
frequency = 10
amplitude = 5e-3
[gas]
pressure = 0
frame = "lab"
moving_walls = ")" + std::string(lidMoves ? "top" : "none") + "\"\n" + timeKeys);
  const double L = 0.05, R = 1e-3;
  // the lid is at L + A sin(w t) and moves down fastest (-A w, acceleration 0) at w t = pi, where it
  // is at L: the bead's top 1 um below, so the contact is centred on that phase
  const int i = test::addParticle(c, {5e-3, 5e-3, L - R - gap}, {0, 0, speed}, R);
  sim::Workspace work;
  sim::prepareWorkspace(c.model, c.state, work, 1);
  const double period = 0.1, start = lidMoves ? 0.5 * period : 0.0;
  LidImpact r;
  r.stepsPerContact = c.model.stepsPerContact;
  r.dt = c.model.particleTimeStep;
  bool touched = false;
  while (c.state.time < start + 2e-3) {
    sim::step(c.model, c.state, work);
    const double lid = -sim::planeOffsetAt(c.model, c.model.planes.back(), c.state.time);
    if (!touched && c.state.position[i].z + R > lid) {
      touched = true;
      r.firstOverlap = c.state.position[i].z + R - lid;
      r.lidSpeed = lidMoves ? sim::boxMotionAt(c.model.vibration, c.state.time).v : 0.0;
    }
  }
  r.beadAfter = c.state.velocity[i].z;
  r.ratio = -(r.beadAfter - r.lidSpeed) / (speed - r.lidSpeed);
  return r;
}
}  // namespace

// 2. the moving lid is a body of infinite mass (eq. 2.10): a bead at rest hit by the lid moving down
// at w leaves at w (1 + e_n) in the lab, -e_n times the incoming velocity relative to the lid. The
// contact law sees the relative motion only: with the same first overlap the bead thrown at the
// fixed lid at -w rebounds the same (Galilean invariance of the step)
TEST(ParticleFrame, LidMovingDownOntoAParticleAtRestReboundsWithRestitution) {
  const double Aw = 5e-3 * 2 * M_PI * 10;
  const LidImpact moving = lidImpact(true, "");
  const LidImpact fixed = lidImpact(false, "", -moving.lidSpeed * moving.dt - moving.firstOverlap, -moving.lidSpeed);
  const LidImpact fine = lidImpact(true, "[time]\nsteps_per_contact = 50\n");
  std::printf("lid at %.6g m/s onto a bead at rest, K_N = %.3g: bead leaves at %.6g m/s = w (1 + %.6f); bead at %.6g m/s "
              "onto the fixed lid with the same first overlap %.3g m: e = %.6f (|diff| %.2e)\n",
              moving.lidSpeed, moving.stepsPerContact, moving.beadAfter, moving.ratio, -moving.lidSpeed,
              moving.firstOverlap, fixed.ratio, std::fabs(moving.ratio - fixed.ratio));
  std::printf("K_N = %.3g: bead leaves at %.6g m/s = w (1 + %.6f) (e_n = 0.97, C1 tolerance 2e-3)\n", fine.stepsPerContact,
              fine.beadAfter, fine.ratio);
  EXPECT_NEAR(moving.lidSpeed, -Aw, 1e-4 * Aw);
  EXPECT_NEAR(moving.ratio, fixed.ratio, 5e-5);  // the lid's speed changes by ~(w t_contact)^2 / 2 = 2e-5 over the contact
  EXPECT_NEAR(moving.ratio, 0.97, 5e-3);  // K_N = 10: the entry phase of the contact within a step adds up to ~3e-3
  EXPECT_NEAR(fine.ratio, 0.97, 2e-3);
  EXPECT_NEAR(fine.beadAfter, fine.lidSpeed * (1 + 0.97), 2e-3 * Aw);
}

namespace {
// one bead at rest in the lab, thrown sideways at the x- wall while the box vibrates; returns the
// change of its lab vertical velocity over the impact and its normal velocity after it
struct SideImpact {
  double dvLab = 0, wallImpulse = 0, vxBefore = 0, vxAfter = 0, wallSpeed = 0;  // wallImpulse: of the wall along z, per mass
};
SideImpact sideImpact(const std::string& movingWalls) {
  sim::Compiled c = test::compileInline(R"([box]
size = [0.01, 0.01, 0.05]
[[species]]
name = "glass"
density = 2525
radius = 1e-3
count = 0
[contact]
normal_stiffness = 1e4
restitution_normal = 0.97
restitution_tangential = 0.33
friction = 0.1
[physics]
gravity = 0
[vibration]
frequency = 10
amplitude = 5e-3
[gas]
pressure = 0
frame = "lab"
moving_walls = ")" + movingWalls + "\"\n");
  const double R = 1e-3, u = 0.1;
  // at t = 0 the box moves up at A w (phase 0, no acceleration); at rest in the lab = -v_box in the frame
  const double vFrame = sim::particleFrameAt(c.model, 0).v;
  const int i = test::addParticle(c, {R + 1e-6, 5e-3, 0.02}, {-u, 0, -vFrame}, R);
  sim::Workspace work;
  sim::prepareWorkspace(c.model, c.state, work, 1);
  SideImpact r;
  r.vxBefore = c.state.velocity[i].x;
  r.wallSpeed = sim::boxMotionAt(c.model.vibration, 0).v;
  const double before = labVelocityZ(c.model, c.state, i);
  int wall = 0;
  while (c.model.planes[wall].name != "x-") ++wall;
  while (c.state.time < 1.5e-3) {  // the contact lasts ~1e-4 s
    sim::step(c.model, c.state, work);
    r.wallImpulse -= work.planeForce[wall].z * c.model.particleTimeStep * c.state.invMass[i];
  }
  r.dvLab = labVelocityZ(c.model, c.state, i) - before;
  r.vxAfter = c.state.velocity[i].x;
  return r;
}
}  // namespace

// 3. side-wall friction in the piston frame: the lab-fixed wall of a piston has no vertical velocity
// relative to a bead at rest in the lab (no friction along z), the wall of a rigid box moves at
// v_box past it and drags it by the Coulomb impulse mu (1 + e_n) v_n (sliding, VALIDATION.md C2)
TEST(ParticleFrame, LabFixedSideWallDoesNotDragABeadAtRestInTheLab) {
  const SideImpact piston = sideImpact("bottom"), rigid = sideImpact("both");
  const double coulomb = 0.1 * (std::fabs(rigid.vxAfter) + std::fabs(rigid.vxBefore));
  std::printf("bead at rest in the lab, v_n = %.3g m/s onto x- while the box moves at %.4g m/s: wall impulse along z / m "
              "= %.3g m/s, lab dv_z = %.3g m/s (piston, side wall fixed in the lab; analytic 0; dv_z includes the "
              "first-order integration of -a_box) vs %.6g / %.6g m/s (rigid box; Coulomb mu(1+e)v_n = %.6g m/s), "
              "rebound v_x %.5g / %.5g m/s\n",
              piston.vxBefore, piston.wallSpeed, piston.wallImpulse, piston.dvLab, rigid.wallImpulse, rigid.dvLab, coulomb,
              piston.vxAfter, rigid.vxAfter);
  EXPECT_GT(piston.vxAfter, 0.09);  // it did hit the wall
  EXPECT_LT(std::fabs(piston.wallImpulse), 1e-5 * piston.wallSpeed);
  EXPECT_LT(std::fabs(piston.dvLab), 1e-4 * piston.wallSpeed);
  EXPECT_NEAR(rigid.wallImpulse, coulomb, 2e-3 * coulomb);
  EXPECT_NEAR(rigid.dvLab, coulomb, 2e-3 * coulomb);
  EXPECT_NEAR(piston.vxAfter, rigid.vxAfter, 1e-12);  // the normal part is the same
}

namespace {
struct PresetRun {
  double massChange = 0, maxOverlap = 0, minGapToLid = 1e300, meanHeight = 0;
  int particles = 0;
  double gamma = 0;
};
// the piston-bed preset with overrides, run to `seconds`; an Instability fails the test by throwing
PresetRun runPistonBed(const std::vector<std::string>& overrides, double seconds) {
  sim::Scene scene = sim::loadScene((std::filesystem::path(VIBROBED_ASSETS_DIR) / "scenes" / "piston-bed.toml").string());
  for (const std::string& o : overrides) sim::applyOverride(scene, o);
  sim::Compiled c = sim::compileScene(scene);
  sim::Workspace work;
  sim::prepareWorkspace(c.model, c.state, work, 1);
  PresetRun r;
  r.particles = c.state.nParticles;
  r.gamma = c.model.vibration.gamma(9.81);
  long long samples = 0;
  const sim::Plane* lid = nullptr;
  for (const sim::Plane& p : c.model.planes)
    if (p.name == "z+") lid = &p;
  while (c.state.time < seconds) {
    sim::step(c.model, c.state, work);
    if (c.state.time < 0) continue;
    const sim::GasStats st = sim::gasStats(c.model, c.state, work);
    r.massChange = std::max(r.massChange, std::fabs(st.relativeMassChange));
    r.maxOverlap = std::max(r.maxOverlap, work.maxOverlapRatio);
    double z = 0, top = 0;
    for (int i = 0; i < c.state.nParticles; ++i) {
      z += c.state.position[i].z / c.state.nParticles;
      top = std::max(top, c.state.position[i].z + c.state.radius[i]);
    }
    if (lid) r.minGapToLid = std::min(r.minGapToLid, -sim::planeOffsetAt(c.model, *lid, c.state.time) - top);
    r.meanHeight += z;
    ++samples;
  }
  r.meanHeight /= samples;
  return r;
}
// beads may touch the top gauze (an open top blows splashed beads up to it); the gauze never passes
// into them deeper than check.max_overlap of a diameter
constexpr double kNoPassage = 0.3 * 110e-6;
void report(const char* what, const PresetRun& r, double seconds) {
  std::printf("%s: %d beads, Gamma = %.3g, %.2g s: gas mass change %.2e, max overlap %.3g d, mean height %.4g mm, "
              "closest approach of the top gauze %.4g mm (< 0: touching)\n",
              what, r.particles, r.gamma, seconds, r.massChange, r.maxOverlap, 1e3 * r.meanHeight, 1e3 * r.minGapToLid);
}
}  // namespace

// 4. the preset runs stably at Gamma = 11: a closed column conserves its gas mass, the open one stays
// stable; the bed flies between the piston and the lab-fixed top (2 s: ParticleFrameLong)
TEST(ParticleFrame, PistonBedClosedColumnConservesGasMass) {
  const double seconds = 0.25;
  const PresetRun r = runPistonBed({"gas.boundary.top=\"wall\"", "species[0].count=900", "packing.settle_time=0.02"}, seconds);
  report("piston-bed, closed top", r, seconds);
  EXPECT_LT(r.massChange, 1e-11);
  EXPECT_GT(r.gamma, 10.5);
  EXPECT_LT(r.maxOverlap, 0.3);
  EXPECT_GT(r.minGapToLid, -kNoPassage);
  EXPECT_GT(r.meanHeight, 0.3e-3);
}

TEST(ParticleFrame, PistonBedPresetRunsStably) {
  const double seconds = 0.1;
  const PresetRun r = runPistonBed({}, seconds);
  report("piston-bed preset (open top)", r, seconds);
  EXPECT_LT(r.maxOverlap, 0.3);
  EXPECT_GT(r.minGapToLid, -kNoPassage);
}

TEST(ParticleFrameLong, PistonBedTwoSecondsOpenTop) {
  const double seconds = 2.0;
  const PresetRun r = runPistonBed({}, seconds);
  report("piston-bed preset (open top)", r, seconds);
  EXPECT_LT(r.maxOverlap, 0.3);
  EXPECT_GT(r.minGapToLid, -kNoPassage);
}

TEST(ParticleFrameLong, PistonBedTwoSecondsStrokeOfSeveralCells) {
  // A = 2.2 mm = 5.5 cells of 0.40 mm at 25 Hz (Gamma = 5.5), closed column
  const double seconds = 2.0;
  const PresetRun r = runPistonBed({"gas.boundary.top=\"wall\"", "vibration.amplitude=2.2e-3", "vibration.frequency=25",
                                    "gas.cells=[8, 1, 31]"},
                                   seconds);
  report("piston-bed, A = 2.2 mm, closed top", r, seconds);
  EXPECT_LT(r.massChange, 1e-11);
  EXPECT_LT(r.maxOverlap, 0.3);
  EXPECT_GT(r.minGapToLid, -kNoPassage);
}

// 5. the combinations vibrobed does not model are refused before stepping, with key and range
namespace {
void expectRefused(const std::string& extra, const std::string& key, const std::string& movingWalls = "bottom",
                   const std::string& amplitude = "1e-4") {
  const std::string scene = R"([box]
size = [2e-3, 1e-3, 8e-3]
)" + extra + R"(
[[species]]
name = "glass"
radius = 1e-4
count = 10
[vibration]
frequency = 55
amplitude = )" + amplitude + R"(
[gas]
frame = "lab"
moving_walls = ")" + movingWalls + "\"\n";
  try {
    test::compileInline(scene);
    ADD_FAILURE() << "compiled: " << extra;
  } catch (const sim::SceneError& e) {
    std::printf("refused (%s): %s\n", movingWalls.c_str(), e.what());
    EXPECT_EQ(e.key, key);
    EXPECT_FALSE(e.allowed.empty());
    EXPECT_NE(std::string(e.what()).find("allowed"), std::string::npos);
  }
}
}  // namespace

TEST(ParticleFrame, UnmodelledCombinationsAreRefused) {
  expectRefused("[[box.plane]]\npoint = [0, 0, 1e-3]\nnormal = [0.3, 0, 1]\n", "box.plane");
  expectRefused("[box.rough_walls]\nfaces = [\"x-\", \"x+\"]\n", "box.rough_walls.faces");
  expectRefused("[intruder]\nradius = 3e-4\nposition = [1e-3, 5e-4, 6e-3]\n", "intruder");
  // the lid's lowest position (L_z - A) leaves no room for the stroke 2 A over the bed; the same
  // amplitude fits under the lid of a rigid box
  expectRefused("", "vibration.amplitude", "bottom", "2.8e-3");
  expectRefused("", "vibration.amplitude", "top", "2.8e-3");
  EXPECT_NO_THROW(test::compileInline(R"([box]
size = [2e-3, 1e-3, 8e-3]
[[species]]
name = "glass"
radius = 1e-4
count = 10
[vibration]
frequency = 55
amplitude = 2.8e-3
[gas]
frame = "lab"
)"));
  // glued beads on side walls fixed to a fixed bottom are modelled
  EXPECT_NO_THROW(test::compileInline(R"([box]
size = [2e-3, 1e-3, 8e-3]
[box.rough_walls]
faces = ["x-", "x+"]
[[species]]
name = "glass"
radius = 1e-4
count = 10
[vibration]
frequency = 55
amplitude = 1e-4
[gas]
frame = "lab"
moving_walls = "top"
)"));
}
