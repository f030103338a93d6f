// compileScene: VALIDATION.md C5 reference time steps, pair parameters, and one test per class of
// bad input (the message names the key, the line and the allowed range).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "support/fixture.h"

using namespace vibrobed;

namespace {

std::string oneSpecies(double density, double radius, double kn) {
  char buf[512];
  std::snprintf(buf, sizeof buf, R"(
[box]
size = [0.1, 0.1, 0.1]
[[species]]
name = "glass"
density = %g
radius = %g
count = 0
[contact]
normal_stiffness = %g
restitution_normal = 0.97
)", density, radius, kn);
  return buf;
}

// the error message of compiling `toml` (fails the test if it compiles)
sim::SceneError errorOf(const std::string& toml) {
  try {
    test::compileInline(toml);
  } catch (const sim::SceneError& e) {
    std::printf("  message: %s\n", e.what());
    return e;
  }
  ADD_FAILURE() << "scene compiled but should not";
  return sim::SceneError("", "", 0, "", "");
}

}  // namespace

TEST(CompileScene, C5ReferenceTimeSteps) {
  struct Case {
    const char* what;
    double density, radius, kn, expected;
  } cases[] = {{"glass r = 55 um, k_n = 20", 2525, 55e-6, 20, 2.08e-6},
               {"glass d = 2.473 mm, k_n = 20000", 2525, 2.473e-3 / 2, 20000, 7.02e-6},
               {"glass d = 1.015 mm, k_n = 2500", 2525, 1.015e-3 / 2, 2500, 5.22e-6}};
  for (const Case& c : cases) {
    const sim::Compiled compiled = test::compileInline(oneSpecies(c.density, c.radius, c.kn));
    // the reference is the particle pair (K_N = 10); the wall pair has m_eff = m and a longer contact
    const double m = c.density * 4.0 / 3 * M_PI * std::pow(c.radius, 3);
    const double pairDt = sim::contactDuration(c.kn, 0.97, m / 2) / 10;
    std::printf("C5 %s: dt = %.4e s (pair %.4e s, target %.3g s)\n", c.what, compiled.model.particleTimeStep, pairDt,
                c.expected);
    EXPECT_NEAR(compiled.model.particleTimeStep, c.expected, 0.005e-6);
    EXPECT_NEAR(pairDt, c.expected, 0.005e-6);
  }
}

TEST(CompileScene, PairParametersAreDerivedOnce) {
  const sim::Compiled c = test::compileInline(R"(
[box]
size = [0.01, 0.01, 0.01]
[[species]]
name = "bronze"
density = 8900
count = 0
[[species]]
name = "glass"
density = 2525
count = 0
[contact]
normal_stiffness = 20
friction = 0.1
[[contact.pair]]
species = ["bronze", "glass"]
friction = 0.3
restitution_normal = 0.9
)");
  EXPECT_EQ(c.model.pair(0, 1).friction, 0.3);
  EXPECT_EQ(c.model.pair(1, 0).friction, 0.3);
  EXPECT_EQ(c.model.pair(0, 0).friction, 0.1);
  EXPECT_EQ(c.model.pair(1, 0).restitutionNormal, 0.9);
  EXPECT_TRUE(c.model.tangentialHistory);
  const double l = std::log(0.9);
  EXPECT_NEAR(c.model.pair(0, 1).normalDamping, -2 * l / std::sqrt(M_PI * M_PI + l * l) * std::sqrt(20.0), 1e-12);
}

TEST(CompileScene, NoHistoryWithoutFriction) {
  const sim::Compiled c = test::compileInline(oneSpecies(2525, 55e-6, 20) + "friction = 0\n");
  EXPECT_FALSE(c.model.tangentialHistory);
}

TEST(CompileScene, ErrorUnknownKey) {
  const sim::SceneError e = errorOf(oneSpecies(2525, 55e-6, 20) + "frction = 0.2\n");
  EXPECT_EQ(e.key, "contact.frction");
  EXPECT_EQ(e.line, 12);
}

TEST(CompileScene, ErrorUnknownKeySuggestsTheNearestKnownKey) {
  const std::string scene = oneSpecies(2525, 55e-6, 20);
  const std::string typo = errorOf(scene + "frction = 0.2\n").what();  // one letter missing
  EXPECT_NE(typo.find("did you mean 'contact.friction'?"), std::string::npos);
  const std::string table = errorOf(scene + "[vibraton]\nfrequency = 50\n").what();  // misspelt table
  EXPECT_NE(table.find("did you mean 'vibration.frequency'?"), std::string::npos) << table;
  const std::string elsewhere = errorOf("[vibration]\nfriction = 0.2\n" + scene).what();  // right name, wrong table
  EXPECT_NE(elsewhere.find("did you mean 'contact.friction'?"), std::string::npos) << elsewhere;
  const std::string unrelated = errorOf(scene + "colour_of_the_sky = 1\n").what();
  EXPECT_EQ(unrelated.find("did you mean"), std::string::npos) << unrelated;
}

TEST(CompileScene, ErrorWrongType) {
  const sim::SceneError e = errorOf("[vibration]\nfrequency = \"fast\"\n" + oneSpecies(2525, 55e-6, 20));
  EXPECT_EQ(e.key, "vibration.frequency");
  EXPECT_EQ(e.line, 2);
  EXPECT_NE(std::string(e.what()).find("expected a number"), std::string::npos);
}

TEST(CompileScene, ErrorOutOfRange) {
  const sim::SceneError e = errorOf(oneSpecies(2525, 55e-6, 20) + "restitution_tangential = 1.5\n");
  EXPECT_EQ(e.key, "contact.restitution_tangential");
  EXPECT_EQ(e.line, 12);
  EXPECT_EQ(e.allowed, "[0, 1]");
}

TEST(CompileScene, ErrorSyntax) {
  const sim::SceneError e = errorOf("[box]\nsize = [1, 2\n");
  EXPECT_EQ(e.line, 2);
}

TEST(CompileScene, ErrorParticlesDoNotFit) {
  const sim::SceneError e = errorOf(R"(
[box]
size = [1e-3, 1e-3, 1e-3]
[[species]]
name = "glass"
radius = 55e-6
count = 5000
)");
  EXPECT_EQ(e.key, "species");
  EXPECT_GT(e.line, 0);
  EXPECT_NE(std::string(e.what()).find("do not fit"), std::string::npos);
}

TEST(CompileScene, ErrorTimeStepAboveStabilityLimit) {
  const sim::SceneError e = errorOf(oneSpecies(2525, 55e-6, 20) + "[time]\nparticle_step = 1e-5\n");
  EXPECT_EQ(e.key, "time.particle_step");
  EXPECT_EQ(e.line, 13);
  EXPECT_NE(e.allowed.find("<="), std::string::npos);
}

TEST(CompileScene, ErrorUnknownSpeciesInPair) {
  const sim::SceneError e = errorOf(oneSpecies(2525, 55e-6, 20) + "[[contact.pair]]\nspecies = [\"glass\", \"lead\"]\n");
  EXPECT_EQ(e.key, "contact.pair[0].species");
  EXPECT_EQ(e.allowed, "glass");
}

TEST(CompileScene, ErrorAmplitudeAndGammaTogether) {
  const sim::SceneError e = errorOf(oneSpecies(2525, 55e-6, 20) + "[vibration]\nfrequency = 50\namplitude = 1e-3\ngamma = 3\n");
  EXPECT_EQ(e.key, "vibration.gamma");
}

TEST(CompileScene, OverrideFromCommandLine) {
  sim::Scene scene = sim::parseScene(oneSpecies(2525, 55e-6, 20), "x.toml");
  sim::applyOverride(scene, "vibration.frequency=30");
  sim::applyOverride(scene, "vibration.gamma=2");
  sim::applyOverride(scene, "contact.friction=0.25");
  const sim::Compiled c = sim::compileScene(scene);
  EXPECT_EQ(c.model.vibration.frequency, 30);
  EXPECT_NEAR(c.model.vibration.gamma(9.81), 2, 1e-12);
  EXPECT_EQ(c.model.pair(0, 0).friction, 0.25);
  sim::applyOverride(scene, "contact.friction=-1");
  try {
    sim::compileScene(scene);
    FAIL();
  } catch (const sim::SceneError& e) {
    std::printf("  message: %s\n", e.what());
    EXPECT_EQ(e.file, "--set");
    EXPECT_EQ(e.key, "contact.friction");
  }
}

TEST(CompileScene, PackingIsReproducibleAndNonOverlapping) {
  const std::string toml = R"(
[box]
size = [1.65e-3, 0.65e-3, 4e-3]
[[species]]
name = "bronze"
density = 8900
radius = 55e-6
radius_sigma = 7.5e-6
count = 300
[[species]]
name = "glass"
density = 2525
radius = 55e-6
radius_sigma = 7.5e-6
count = 900
)";
  const sim::Compiled a = test::compileInline(toml), b = test::compileInline(toml);
  EXPECT_EQ(sim::stateHash(a.state), sim::stateHash(b.state));
  double worst = 0;
  for (int i = 0; i < a.state.nParticles; ++i) {
    EXPECT_GE(a.state.radius[i], 55e-6 - 2.5 * 7.5e-6);
    for (int j = i + 1; j < a.state.nParticles; ++j)
      worst = std::max(worst, a.state.radius[i] + a.state.radius[j] - sim::norm(a.state.position[i] - a.state.position[j]));
  }
  EXPECT_LE(worst, 0.0);
}
