// `vibrobed run --piv`: phase-locked PIV camera images, PIV per cycle, particle-average fields of
// the same cycles (eqs. 3.4-3.5), their time averages, difference, histograms, RMS (eq. 5.2).
#include "app/piv_output.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include "app/piv_pictures.h"
#include "app/run_output.h"
#include "render/image_io.h"
#include "sim/analysis/velocity_field.h"
#include "sim/particle_frame.h"

namespace vibrobed::app {

namespace fs = std::filesystem;

namespace {

double seconds(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

void writeHistograms(const std::string& dir, const std::string& name, const sim::VelocityGrid& f, JsonObject& json) {
  const sim::CumulativeHistogram hx = sim::cumulativeHistogram(f.vx, 40, &f.valid);
  const sim::CumulativeHistogram hz = sim::cumulativeHistogram(f.vz, 40, &f.valid);
  sim::writeHistogramCsv(dir + "/histogram_vx_" + name + ".csv", hx);
  sim::writeHistogramCsv(dir + "/histogram_vz_" + name + ".csv", hz);
  json.add(name + "_vx_p10", hx.p10);
  json.add(name + "_vx_p90", hx.p90);
  json.add(name + "_vz_p10", hz.p10);
  json.add(name + "_vz_p90", hz.p90);
}

}  // namespace

void addPivRunOptions(CLI::App& c, PivRunOptions& o) {
  c.add_flag("--piv", o.enabled, "PIV of phase-locked front camera images vs the particle-average field (piv/)");
  c.add_option("--piv-cycles", o.cycles, "image pairs, one per vibration cycle, ending at time.end")
      ->check(CLI::Range(1, 100000))->capture_default_str();
  c.add_option("--piv-window", o.window, "interrogation window [px], 16..128")->capture_default_str();
  c.add_option("--piv-overlap", o.overlap, "window overlap fraction")->capture_default_str();
  c.add_option("--piv-passes", o.passes, "correlation passes")->check(CLI::Range(1, 8))->capture_default_str();
  c.add_option("--piv-shift", o.shift, "window placement in passes > 1")
      ->check(CLI::IsMember({"integer", "subpixel", "deform"}))->capture_default_str();
  c.add_option("--piv-peak", o.peak, "sub-pixel peak: gaussian (3-point fits), gaussian2d (9-point 2-D fit) or centroid (self-centred)")
      ->check(CLI::IsMember({"gaussian", "gaussian2d", "centroid"}))->capture_default_str();
  c.add_option("--piv-centroid-radius", o.centroidRadius, "half-width of the centroid square [px]")
      ->capture_default_str();
  c.add_option("--piv-px-per-d", o.camera.pixelsPerDiameter, "image pixels per particle diameter")
      ->check(CLI::Range(1.0, 64.0))->capture_default_str();
  c.add_option("--piv-dark-fraction", o.camera.darkFraction, "fraction of dark tracer beads per species")
      ->check(CLI::Range(0.0, 1.0))->capture_default_str();
  c.add_option("--piv-phase", o.phaseDegrees, "phase of the images [deg]")->check(CLI::Range(0.0, 360.0));
  c.add_flag("--piv-lab-frame", o.labFrame, "camera fixed in the lab instead of on the box");
  c.add_option("--piv-profile-heights", o.heights, "heights [m] of the radial v_z profiles");
}

PivOutput::PivOutput(const PivRunOptions& options, const sim::Model& model, double startTime, std::string outputDir)
    : options_(options) {
  if (!enabled()) return;
  const sim::Vibration& v = model.vibration;
  if (v.frequency <= 0) throw std::runtime_error("--piv needs a vibrating box (frequency > 0)");
  piv_.windowSize = options_.window;
  piv_.overlap = options_.overlap;
  piv_.passes = options_.passes;
  if (options_.shift == "subpixel") piv_.windowShift = sim::WindowShift::SubPixel;
  if (options_.shift == "deform") piv_.windowShift = sim::WindowShift::Deform;
  if (options_.peak == "centroid") piv_.peakFit = sim::PeakFit::Centroid;
  if (options_.peak == "gaussian2d") piv_.peakFit = sim::PeakFit::Gaussian2D;
  piv_.centroidRadius = options_.centroidRadius;
  options_.camera.labFrame = options_.labFrame;
  const double period = 1 / v.frequency, phase = options_.phaseDegrees / 360;
  tolerance_ = std::max(1e-12, 0.5 * model.particleTimeStep * std::max(1, model.particleStepsPerGasStep));
  // the last cycles + 1 phase-locked instants at or before the end of the run
  const long long last = (long long)std::floor((model.endTime - v.startTime + tolerance_) / period - phase);
  const long long first = last - options_.cycles;
  const double firstTime = v.startTime + (double(first) + phase) * period;
  if (firstTime < std::max(startTime, v.startTime) - tolerance_)
    throw std::runtime_error("--piv-cycles " + std::to_string(options_.cycles) + " needs the run to last at least " +
                             std::to_string((options_.cycles + 1) * period) + " s after the vibration starts");
  for (long long k = first; k <= last; ++k) times_.push_back(v.startTime + (double(k) + phase) * period);
  dir_ = (fs::path(outputDir) / "piv").string();
  fs::create_directories(fs::path(dir_) / "images");
  imager_ = std::make_unique<render::PivImager>(model, options_.camera);  // fail before the run, not in it
  const sim::PixelMapping& m = imager_->camera().mapping;
  grid_ = sim::pivWindowGrid(m.width, m.height, piv_);
  const sim::GreyImage blank(m.width, m.height);
  sim::checkPivInput(blank, blank, piv_);  // window or centroid options the images cannot take
}

PivOutput::~PivOutput() = default;

void PivOutput::capture(const sim::Model& model, const sim::State& state) {
  const auto start = std::chrono::steady_clock::now();
  const sim::GreyImage image = imager_->render(model, state);
  char name[32];
  std::snprintf(name, sizeof name, "image_%05d.png", next_);
  render::writeGreyPng((fs::path(dir_) / "images" / name).string(), image);
  const double zShift = options_.labFrame ? sim::particleFrameAt(model, state.time).z : 0.0;
  sim::ParticleSnapshot snapshot = sim::takeSnapshot(state, zShift);
  renderSeconds_ += seconds(start);
  if (next_ > 0) {
    const auto pivStart = std::chrono::steady_clock::now();
    const sim::PivField field = sim::computePiv(previousImage_, image, piv_);
    pivSeconds_ += seconds(pivStart);
    const sim::PixelMapping& m = imager_->camera().mapping;
    const double dt = snapshot.time - previous_.time;
    const int half = 2 * int(fields_.size()) < int(times_.size()) - 1 ? 0 : 1;
    fields_.push_back(field);
    pairTimes_.push_back(dt);
    pivHalf_[half].add(sim::pivVelocity(field, m, dt));
    frontHalf_[half].add(sim::particleField(model, previous_, snapshot, m, grid_, sim::ParticleLayer::Front));
    depth_.add(sim::particleField(model, previous_, snapshot, m, grid_, sim::ParticleLayer::Depth));
    visible_.add(sim::particleField(model, previous_, snapshot, m, grid_, sim::ParticleLayer::Visible));
    flux_.add(sim::particleField(model, previous_, snapshot, m, grid_, sim::ParticleLayer::Depth, true));
    lastField_ = field;
    lastImage_ = previousImage_;
  }
  previousImage_ = image;
  previous_ = std::move(snapshot);
  ++next_;
}

void PivOutput::finish(const sim::Model& model) {
  if (!enabled() || fields_.empty()) {
    if (enabled()) std::fprintf(stderr, "vibrobed: --piv: no image pair was captured\n");
    return;
  }
  const sim::PixelMapping& m = imager_->camera().mapping;
  sim::FieldAverage pivAll = pivHalf_[0], frontAll = frontHalf_[0];  // the whole run: both halves
  pivAll.merge(pivHalf_[1]);
  frontAll.merge(frontHalf_[1]);
  const sim::VelocityGrid piv = pivAll.mean(), front = frontAll.mean(), depth = depth_.mean(), flux = flux_.mean();
  const sim::VelocityGrid visible = visible_.mean();
  const sim::VelocityGrid diff = sim::difference(piv, front);
  sim::writeVelocityGridCsv(dir_ + "/piv_field.csv", piv);
  sim::writeVelocityGridCsv(dir_ + "/particle_front.csv", front);
  sim::writeVelocityGridCsv(dir_ + "/particle_depth.csv", depth);
  sim::writeVelocityGridCsv(dir_ + "/particle_visible.csv", visible);
  sim::writeVelocityGridCsv(dir_ + "/solids_flux.csv", flux);
  sim::writeVelocityGridCsv(dir_ + "/difference.csv", diff);

  // the bed interior: windows two diameters from the side walls and the plate, one window below the loose top (thesis §3.4.1: the upper rows of vectors are unreliable)
  const std::vector<uint8_t> bed =
      sim::interiorMask(diff, frontAll.meanWeight(), model, 4 * model.species[0].radius + 0.5 * options_.window / m.pixelsPerMeter,
                        std::max(1, piv_.windowSize / grid_.step), 0.75,
                        options_.labFrame ? 2 * model.vibration.amplitude : 0.0);
  // ... where PIV works: the median test kept the window in at least 90 % of the pairs
  std::vector<uint8_t> interior = bed;
  for (size_t k = 0; k < interior.size(); ++k) interior[k] = bed[k] && piv.weight[k] >= 0.9 * double(fields_.size());
  sim::VelocityGrid interiorDiff = diff;
  interiorDiff.valid = interior;
  sim::writeVelocityGridCsv(dir_ + "/difference_interior.csv", interiorDiff);
  const double rmsFront = sim::spatialRms(front.vx, front.vz, &interior);
  const double rmsPiv = sim::spatialRms(piv.vx, piv.vz, &interior);
  rmsDifference_ = sim::spatialRms(diff.vx, diff.vz, &interior);
  int interiorCount = 0, invalid = 0;
  for (uint8_t k : interior) interiorCount += k;
  for (const sim::PivField& f : fields_)
    for (uint8_t k : f.valid) invalid += !k;

  JsonObject json;
  json.add("pairs", int(fields_.size()));
  json.add("dt", pairTimes_.front());
  json.add("image_width", m.width);
  json.add("image_height", m.height);
  json.add("pixels_per_meter", m.pixelsPerMeter);
  json.add("window", piv_.windowSize);
  json.add("step", grid_.step);
  json.add("windows_per_pair", int(grid_.size()));
  json.add("outlier_fraction", double(invalid) / double(fields_.size() * grid_.size()));
  json.add("interior_windows", interiorCount);
  json.add("rms_particle_front", rmsFront);
  json.add("rms_piv", rmsPiv);
  json.add("rms_difference", rmsDifference_);
  // no interior (the bed loose at this phase, or no packed region): the comparison is undefined, not 0
  auto addRelative = [&](const char* key, double difference, double reference) {
    if (interiorCount > 0 && reference > 0)
      json.add(key, difference / reference);
    else
      json.addRaw(key, "null");
  };
  addRelative("rms_difference_relative", rmsDifference_, rmsFront);
  const double rmsFrontBed = sim::spatialRms(front.vx, front.vz, &bed);
  json.add("rms_difference_relative_without_validity", rmsFrontBed > 0 ? sim::spatialRms(diff.vx, diff.vz, &bed) / rmsFrontBed : 0.0);
  json.add("rms_particle_depth", sim::spatialRms(depth.vx, depth.vz, &interior));
  // what the images show: the particles weighted by their visible pixels (second layer in the gaps)
  const double rmsVisible = sim::spatialRms(visible.vx, visible.vz, &interior);
  const sim::VelocityGrid diffVisible = sim::difference(piv, visible);
  json.add("rms_particle_visible", rmsVisible);
  addRelative("rms_difference_visible_relative", sim::spatialRms(diffVisible.vx, diffVisible.vz, &interior), rmsVisible);
  const sim::VelocityGrid visibleFront = sim::difference(visible, front);
  addRelative("rms_visible_minus_front_relative", sim::spatialRms(visibleFront.vx, visibleFront.vz, &interior), rmsFront);
  json.add("rms_solids_flux", sim::spatialRms(flux.vx, flux.vz, &interior));
  // sampling noise of the averages from their halves: a difference no larger is not resolved
  double differenceNoise = -1;
  if (pivHalf_[0].fields() > 0 && pivHalf_[1].fields() > 0) {
    differenceNoise = sim::splitHalfNoise(sim::difference(pivHalf_[0].mean(), frontHalf_[0].mean()),
                                          sim::difference(pivHalf_[1].mean(), frontHalf_[1].mean()), interior);
    const double frontNoise = sim::splitHalfNoise(frontHalf_[0].mean(), frontHalf_[1].mean(), interior);
    if (frontNoise >= 0) json.add("rms_particle_front_noise", frontNoise);
  }
  if (differenceNoise >= 0) {
    json.add("rms_difference_noise", differenceNoise);
    addRelative("rms_difference_noise_relative", differenceNoise, rmsFront);
  } else {
    json.addRaw("rms_difference_noise", "null");
    json.addRaw("rms_difference_noise_relative", "null");
  }
  writeHistograms(dir_, "piv", piv, json);
  writeHistograms(dir_, "particle_front", front, json);
  json.add("render_seconds", renderSeconds_);
  json.add("piv_seconds", pivSeconds_);
  json.add("piv_windows_per_s", pivSeconds_ > 0 ? double(fields_.size() * grid_.size()) / pivSeconds_ : 0.0);
  json.write(dir_ + "/summary.json");

  std::vector<double> heights = options_.heights;
  if (heights.empty()) {  // quarter heights of the region the interior windows span
    double lo = 1e300, hi = -1e300;
    for (size_t k = 0; k < interior.size(); ++k)
      if (interior[k]) lo = std::min(lo, front.z[k]), hi = std::max(hi, front.z[k]);
    if (lo > hi) lo = 0, hi = model.box.size.z;
    for (int q = 1; q <= 4; ++q) heights.push_back(lo + (hi - lo) * (q - 0.5) / 4);
  }
  sim::writeRadialProfilesCsv(dir_ + "/profiles_piv.csv", piv, heights);
  sim::writeRadialProfilesCsv(dir_ + "/profiles_particle_front.csv", front, heights);
  drawVectors(dir_ + "/vectors_last_pair.png", lastImage_, lastField_);
  drawMosaic(dir_ + "/correlation_mosaic_last_pair.png", lastImage_, previousImage_, lastField_, piv_);
  if (interiorCount == 0)
    std::fprintf(stderr,
                 "vibrobed: warning: PIV found no bed interior (no window packed with front-layer particles and "
                 "valid in 90 %% of the pairs; outliers %.0f %%): at phase %g deg the bed may be in flight, try "
                 "another --piv-phase\n",
                 100.0 * invalid / double(fields_.size() * grid_.size()), options_.phaseDegrees);
  char noiseText[64] = "";
  if (differenceNoise >= 0 && rmsFront > 0)
    std::snprintf(noiseText, sizeof noiseText, ", sampling noise %.1f %%", 100 * differenceNoise / rmsFront);
  std::fprintf(stderr,
               "vibrobed: PIV %zu pairs (%dx%d px, %d windows): RMS particle front %.4g m/s, PIV %.4g m/s, "
               "difference %.4g m/s (%.1f %%%s) over %d interior windows; wrote %s\n",
               fields_.size(), m.width, m.height, int(grid_.size()), rmsFront, rmsPiv, rmsDifference_,
               rmsFront > 0 ? 100 * rmsDifference_ / rmsFront : 0.0, noiseText, interiorCount, dir_.c_str());
}

}  // namespace vibrobed::app
