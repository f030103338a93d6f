// Headless PNG frames (and an ffmpeg movie) of a run through the OSMesa renderer: the options
// --frames/--fps/--size/--movie/--phase-locked/--phase and the small API the run loop calls.
#pragma once
#include <future>
#include <memory>
#include <string>

#include <CLI/CLI.hpp>

#include "render/camera.h"
#include "render/draw_list.h"
#include "render/gas_view.h"
#include "sim/model.h"
#include "sim/state.h"

namespace vibrobed::app {

struct FrameOptions {
  int frames = 0;             // frames spread evenly over the run (0 = none)
  double fps = 0;             // or: frames per simulated second
  int width = 1280, height = 720;
  std::string movie;          // encode frames into this .mp4 with ffmpeg ("" = frames only)
  double movieRate = 30;      // movie frames per second for --frames and --phase-locked
  bool phaseLocked = false;   // one frame per vibration period, at phaseDegrees
  double phaseDegrees = 0;    // phase of sin(omega t') in [0, 360)
  std::string color = "species";  // species | speed | vz | height
  std::string camera = "front";   // front | orbit
  bool requested() const { return frames > 0 || fps > 0 || phaseLocked; }
};

// Adds the frame options to a command (vibrobed run, the GUI's headless fallback).
void addFrameOptions(CLI::App& command, FrameOptions& options);

// Throws UsageError for frame options that do not go together (--movie without frames); called by
// FrameOutput and, before the scene compiles, by `vibrobed run`.
void checkFrameOptions(const FrameOptions& options);

// Writes <outputDir>/frames/frame_00000.png ...; creates its OSMesa context only when frames are
// asked for, so a run without frames pays nothing. Frame times are fixed up front from the Model.
class FrameOutput {
 public:
  // startTime: the state time the run starts at; frames fall in [startTime, model.endTime].
  FrameOutput(const FrameOptions& options, const sim::Model& model, double startTime, std::string outputDir);
  ~FrameOutput();
  bool enabled() const { return options_.requested(); }
  bool wantsFrameAt(double t) const { return enabled() && !done() && t >= next_ - tolerance_; }
  double nextFrameTime() const { return next_; }  // +inf when no frame is left
  // renders the state, writes the next PNG and moves on to the first frame time after state.time
  void capture(const sim::Model& model, const sim::State& state);
  // waits for the last PNG, encodes the movie if asked; returns false (with a message on stderr) when ffmpeg is missing or fails
  bool finish();
  int framesWritten() const { return written_; }
  // a resumed run (--resume): `written` frames exist already; the next frame is the first after t
  void resumeAfter(double t, int written);
  std::string framesDir() const { return framesDir_; }

 private:
  double frameTime(long long k) const;
  bool done() const;
  FrameOptions options_;
  render::ViewOptions view_;
  render::GasView gasView_;
  render::Camera camera_;
  double start_ = 0, end_ = 0, period_ = 0, vibrationStart_ = 0, spacing_ = 0, next_ = 0;
  double tolerance_ = 1e-12;  // half a gas step DT: a frame time counts as reached within it
  long long index_ = 0;  // frame time index of next_
  int written_ = 0;
  std::string framesDir_;
  struct Gl;
  std::unique_ptr<Gl> gl_;
  std::future<void> writing_;  // the previous frame's PNG encoding, overlapped with the next steps
};

// True when `ffmpeg -version` runs.
bool haveFfmpeg();
// Encodes dir/frame_%05d.png into movie at the given rate (atomic: temp file then rename).
// Returns "" or an error message.
std::string encodeMovie(const std::string& framesDir, double rate, const std::string& movie);

}  // namespace vibrobed::app
