// Headless PNG frames and movies of a run (OSMesa + the one renderer, ffmpeg for .mp4).
#include "app/frame_output.h"

#include <cassert>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <limits>

#include "app/commands.h"
#include "render/gl_context.h"
#include "render/image_write.h"
#include "render/renderer.h"

namespace vibrobed::app {

namespace fs = std::filesystem;

struct FrameOutput::Gl {
  render::OsmesaContext context;
  render::Renderer renderer;
  Gl(int w, int h) : context(w, h) {}
};

void addFrameOptions(CLI::App& command, FrameOptions& o) {
  command.add_option("--frames", o.frames, "write N PNG frames spread evenly over the run")
      ->check(nonNegative());
  command.add_option("--fps", o.fps, "write frames at F per simulated second")->check(positive());
  command.add_option_function<std::string>(
      "--size",
      [&o](const std::string& s) {
        int w = 0, h = 0;
        char x = 0, extra = 0;
        if (std::sscanf(s.c_str(), "%d%c%d%c", &w, &x, &h, &extra) != 3 || (x != 'x' && x != 'X') || w < 16 ||
            h < 16 || w > 8192 || h > 8192)
          throw CLI::ValidationError("--size", "expected WxH with 16 <= W, H <= 8192, e.g. 1280x720; got '" + s + "'");
        o.width = w;
        o.height = h;
      },
      "frame size WxH (default 1280x720)");
  command.add_option("--movie", o.movie, "also encode the frames into FILE.mp4 with the system's ffmpeg");
  command.add_option("--movie-fps", o.movieRate, "movie frame rate for --frames / --phase-locked (default 30)")
      ->check(positive());
  command.add_flag("--phase-locked", o.phaseLocked, "one frame per vibration period, at --phase");
  command.add_option("--phase", o.phaseDegrees, "phase of the phase-locked frames [deg], 0 = plate at mid-height going up")
      ->check(CLI::Range(0.0, 360.0));
  command.add_option("--color", o.color, "particle colours")
      ->check(CLI::IsMember({"species", "speed", "vz", "height"}));
  command.add_option("--camera", o.camera, "camera")->check(CLI::IsMember({"front", "orbit"}));
}

void checkFrameOptions(const FrameOptions& o) {
  if (!o.requested() && !o.movie.empty())
    throw UsageError("--movie " + o.movie + " needs frames: add --frames N, --fps F or --phase-locked");
}

FrameOutput::FrameOutput(const FrameOptions& options, const sim::Model& model, double startTime,
                         std::string outputDir)
    : options_(options), start_(startTime), end_(model.endTime) {
  checkFrameOptions(options_);
  if (!enabled()) return;
  tolerance_ = std::max(1e-12, 0.5 * model.particleTimeStep * std::max(1, model.particleStepsPerGasStep));
  if (options_.color == "speed") view_.color = render::ColorMode::Speed;
  else if (options_.color == "vz") view_.color = render::ColorMode::VerticalVelocity;
  else if (options_.color == "height") view_.color = render::ColorMode::Height;
  camera_.mode = options_.camera == "orbit" ? render::CameraMode::Orbit : render::CameraMode::Front;
  const sim::Vibration& v = model.vibration;
  if (options_.phaseLocked) {
    if (v.frequency <= 0) throw std::runtime_error("--phase-locked needs a vibrating box (frequency > 0)");
    period_ = 1 / v.frequency;
    vibrationStart_ = v.startTime;
    // first period start at or after the run start; the phase counts from the vibration start
    const double first = std::ceil((start_ - v.startTime) / period_ - options_.phaseDegrees / 360 - 1e-9);
    index_ = (long long)std::max(first, 0.0);
  } else if (options_.fps > 0) {
    spacing_ = 1 / options_.fps;
  } else {
    spacing_ = options_.frames > 1 ? (end_ - start_) / (options_.frames - 1) : 0;
  }
  next_ = frameTime(index_);
  framesDir_ = (fs::path(outputDir) / "frames").string();
  fs::create_directories(framesDir_);
  gl_ = std::make_unique<Gl>(options_.width, options_.height);  // fail before the run, not in it
  if (!options_.movie.empty() && !haveFfmpeg())
    std::fprintf(stderr, "vibrobed: warning: --movie %s: ffmpeg is not installed; only PNG frames will be written\n",
                 options_.movie.c_str());
}

FrameOutput::~FrameOutput() = default;

double FrameOutput::frameTime(long long k) const {
  if (options_.phaseLocked) return vibrationStart_ + (double(k) + options_.phaseDegrees / 360) * period_;
  return start_ + k * spacing_;
}

bool FrameOutput::done() const {
  if (options_.frames > 0 && written_ >= options_.frames) return true;
  return next_ > end_ + tolerance_;
}

void FrameOutput::resumeAfter(double t, int written) {
  written_ = written;
  if (!enabled()) return;
  if (!options_.phaseLocked && spacing_ <= 0) {  // --frames 1: the one frame is at the run start
    next_ = std::numeric_limits<double>::infinity();
    return;
  }
  // frame times grow linearly with the index: jump close, then step past t
  const double step = options_.phaseLocked ? period_ : spacing_;
  index_ = std::max(index_, (long long)std::floor((t - frameTime(0)) / step) - 1);
  while (frameTime(index_) <= t + tolerance_) ++index_;
  next_ = frameTime(index_);
  if (done()) next_ = std::numeric_limits<double>::infinity();
}

void FrameOutput::capture(const sim::Model& model, const sim::State& state) {
  assert(gl_ && "capture() needs frames requested (check wantsFrameAt first)");
  gl_->context.makeCurrent();
  gl_->renderer.draw(render::buildDrawList(model, state, view_, gasView_.update(model, state)), camera_, options_.width, options_.height);
  char name[32];
  std::snprintf(name, sizeof name, "frame_%05d.png", written_);
  // PNG encoding (~100 ms at 1280x720 with stb) runs on another thread while the run steps on
  if (writing_.valid()) writing_.get();
  writing_ = std::async(std::launch::async, [image = gl_->context.read(), path = (fs::path(framesDir_) / name).string()] {
    render::writePng(path, image);
  });
  ++written_;
  while (next_ <= state.time + tolerance_ && !done()) next_ = frameTime(++index_);
  if (done()) next_ = std::numeric_limits<double>::infinity();
}

bool FrameOutput::finish() {
  if (writing_.valid()) writing_.get();
  if (!enabled() || options_.movie.empty()) return true;
  if (written_ == 0) {
    std::fprintf(stderr, "vibrobed: --movie %s: no frames were written\n", options_.movie.c_str());
    return false;
  }
  if (!haveFfmpeg()) {
    std::fprintf(stderr, "vibrobed: --movie %s: ffmpeg is not installed (apt-get install ffmpeg); the %d frames are in %s\n",
                 options_.movie.c_str(), written_, framesDir_.c_str());
    return false;
  }
  const double rate = options_.fps > 0 && !options_.phaseLocked ? options_.fps : options_.movieRate;
  const std::string error = encodeMovie(framesDir_, rate, options_.movie);
  if (!error.empty()) {
    std::fprintf(stderr, "vibrobed: --movie %s: %s; the %d frames are in %s\n", options_.movie.c_str(),
                 error.c_str(), written_, framesDir_.c_str());
    return false;
  }
  std::printf("movie: %s (%d frames)\n", options_.movie.c_str(), written_);
  return true;
}

bool haveFfmpeg() { return std::system("ffmpeg -version > /dev/null 2>&1") == 0; }

namespace {
std::string quoted(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}
}  // namespace

std::string encodeMovie(const std::string& framesDir, double rate, const std::string& movie) {
  const fs::path target = fs::absolute(movie);
  if (target.has_parent_path()) fs::create_directories(target.parent_path());
  const std::string temporary = target.string() + ".tmp.mp4";
  char rateText[32];
  std::snprintf(rateText, sizeof rateText, "%g", rate);
  const std::string command = "ffmpeg -y -loglevel error -framerate " + std::string(rateText) + " -i " +
                              quoted((fs::path(framesDir) / "frame_%05d.png").string()) +
                              " -c:v libx264 -pix_fmt yuv420p -vf 'pad=ceil(iw/2)*2:ceil(ih/2)*2' " +
                              quoted(temporary);
  if (std::system(command.c_str()) != 0) {
    std::remove(temporary.c_str());
    return "ffmpeg failed (" + command + ")";
  }
  std::error_code ec;
  fs::rename(temporary, target, ec);
  if (ec) return "cannot rename " + temporary + ": " + ec.message();
  return "";
}

}  // namespace vibrobed::app
