// Frame rate of render/renderer.cpp through OSMesa: 30,000 particles at 1280 x 720 (docs/benchmarks.md).
#include <gtest/gtest.h>

#include <sys/resource.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "render/gl_context.h"
#include "render/renderer.h"

namespace vibrobed::render {
namespace {

// a 40 x 4 x 40 mm box with 30,000 particles (d = 0.5 mm) on a jittered lattice, lower half
void thirtyThousand(sim::Model& model, sim::State& state) {
  model.box.size = {40e-3, 4e-3, 40e-3};
  model.vibration = {1e-3, 50, 0};
  model.species.resize(2);
  model.species[0].color = {0.80f, 0.50f, 0.20f};
  model.species[1].color = {0.55f, 0.75f, 0.90f};
  model.nSpecies = 2;
  model.planes = {{{0, 0, 1}, 0, "z-"}};
  const int nx = 78, ny = 8;
  state.nParticles = 30000;
  unsigned seed = 12345;
  const auto jitter = [&] { return ((seed = seed * 1664525u + 1013904223u) >> 8) / double(1 << 24) - 0.5; };
  for (int i = 0; i < state.nParticles; ++i) {
    const int ix = i % nx, iy = (i / nx) % ny, iz = i / (nx * ny);
    state.position.push_back({(ix + 0.75 + 0.2 * jitter()) * 0.5e-3, (iy + 0.5) * 0.5e-3, (iz + 0.5) * 0.5e-3});
    state.velocity.push_back({0.1 * jitter(), 0, 0.1 * jitter()});
    state.radius.push_back(0.24e-3);
    state.species.push_back(iz < 20 ? 0 : 1);
    state.invMass.push_back(1);
  }
}

double cpuSeconds() {  // all threads of the process (llvmpipe's too)
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_utime.tv_sec + u.ru_stime.tv_sec + 1e-6 * (u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

void benchmark(int width, int height, CameraMode mode) {
  sim::Model model;
  sim::State state;
  thirtyThousand(model, state);
  OsmesaContext context(width, height);
  Renderer renderer;
  Camera camera;
  camera.mode = mode;
  const int frames = 30;
  double build = 0, draw = 0;
  RgbaImage image;
  double cpu = 0;
  for (int f = -5; f < frames; ++f) {  // warm-up frames (llvmpipe compiles shader variants lazily)
    if (f == 0) cpu = cpuSeconds();
    state.time = f * 1e-3;
    const auto t0 = std::chrono::steady_clock::now();
    const DrawList list = buildDrawList(model, state, {});
    const auto t1 = std::chrono::steady_clock::now();
    renderer.draw(list, camera, width, height);
    image = context.read();
    const auto t2 = std::chrono::steady_clock::now();
    if (f >= 0) {
      build += std::chrono::duration<double>(t1 - t0).count();
      draw += std::chrono::duration<double>(t2 - t1).count();
    }
  }
  cpu = cpuSeconds() - cpu;
  // on a shared machine the wall clock depends on the load; CPU time per frame does not
  std::printf("30000 particles %dx%d %s: %.1f frames/s (buildDrawList %.2f ms, draw + read back %.2f ms), "
              "%.1f CPU ms/frame\n", width, height, mode == CameraMode::Front ? "front" : "orbit",
              frames / (build + draw), 1e3 * build / frames, 1e3 * draw / frames, 1e3 * cpu / frames);
  if (const char* dir = std::getenv("VIBROBED_RENDER_TEST_DIR"); dir && mode == CameraMode::Front)
    writePng(std::string(dir) + "/thirty_thousand.png", image);
}

TEST(RendererStress, ThirtyThousandParticles1280x720) {
  benchmark(1280, 720, CameraMode::Front);
  benchmark(1280, 720, CameraMode::Orbit);
}

}  // namespace
}  // namespace vibrobed::render
