// OSMesa frames for `vibrobed bench throughput | skipping`: frames/s of a state, and a recorder
// that draws one frame of a running simulation (kept apart from the plot code: render/canvas.h
// and render/colormap.h both name a type Rgb).
#pragma once
#include <memory>

#include "sim/model.h"
#include "sim/state.h"

namespace vibrobed::app {

struct FrameTiming {
  int frames = 0;
  double seconds = 0;  // wall [s]
  double cpu = 0;      // CPU time of all threads (llvmpipe's too) [s]
};

// `frames` frames of the state at width x height: buildDrawList + draw + read back (after 3 warm-up frames)
FrameTiming timeFrames(const sim::Model& model, const sim::State& state, int width, int height, int frames);

// An OSMesa context and renderer; draw() renders and reads back one front-camera frame.
class FrameRecorder {
 public:
  FrameRecorder(int width, int height);
  ~FrameRecorder();
  void draw(const sim::Model& model, const sim::State& state);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

double cpuSeconds();  // all threads of the process [s]

}  // namespace vibrobed::app
