// OSMesa frame timing for the benchmarks (app/bench_frames.h).
#include "app/bench_frames.h"

#include <chrono>
#include <ctime>

#include "render/draw_list.h"
#include "render/gl_context.h"
#include "render/renderer.h"

namespace vibrobed::app {

struct FrameRecorder::Impl {
  render::OsmesaContext context;
  render::Renderer renderer;  // after the context: built while it is current, destroyed before it
  Impl(int width, int height) : context(width, height) {}
};

FrameRecorder::FrameRecorder(int width, int height) : impl_(std::make_unique<Impl>(width, height)) {}
FrameRecorder::~FrameRecorder() = default;

void FrameRecorder::draw(const sim::Model& model, const sim::State& state) {
  impl_->renderer.draw(render::buildDrawList(model, state, {}), render::Camera{}, impl_->context.width(),
                       impl_->context.height());
  impl_->context.read();
}

double cpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return t.tv_sec + 1e-9 * t.tv_nsec;
}

FrameTiming timeFrames(const sim::Model& model, const sim::State& state, int width, int height, int frames) {
  using Clock = std::chrono::steady_clock;
  FrameRecorder recorder(width, height);
  FrameTiming t;
  Clock::time_point start;
  for (int f = -3; f < frames; ++f) {  // warm-up frames (llvmpipe compiles shader variants lazily)
    if (f == 0) start = Clock::now(), t.cpu = cpuSeconds();
    recorder.draw(model, state);
  }
  t.seconds = std::chrono::duration<double>(Clock::now() - start).count();
  t.cpu = cpuSeconds() - t.cpu;
  t.frames = frames;
  return t;
}

}  // namespace vibrobed::app
