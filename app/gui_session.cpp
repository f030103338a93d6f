// The GUI's simulation session: load / reset, controls through applyControls, stepping within a
// time budget (an Instability pauses the run with a banner), plots, and the script commands.
#include "app/gui_session.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <stdexcept>

#include "app/checkpoint_file.h"
#include "app/scene_files.h"
#include "sim/archive.h"
#include "sim/checkpoint.h"
#include "sim/analysis/bed_stats.h"
#include "sim/errors.h"
#include "sim/step.h"

namespace vibrobed::app {

namespace {
std::string joinNotices(const std::vector<std::string>& notices) {
  std::string out;
  for (const std::string& n : notices) out += (out.empty() ? "" : "\n") + ("notice: " + n);
  return out;
}
}  // namespace

void GuiSession::load(const std::string& path, const std::vector<std::string>& overrides) {
  sim::Compiled compiled = loadAndCompile(path, overrides);
  scenePath = path;
  model = std::move(compiled.model);
  sceneModel = model;
  state = std::move(compiled.state);
  sim::prepareWorkspace(model, state, work, threads);
  pending = sim::currentControls(model);
  pendingChanged = false;
  heldGamma = model.vibration.gamma(-model.gravity.z);
  controlError.clear();
  controlNotice = joinNotices(compiled.notices);
  banner.clear();
  resetCounts.clear();
  for (const sim::Species& s : model.species) resetCounts.push_back(s.count);
  resetBoxMm = {float(model.box.size.x * 1e3), float(model.box.size.y * 1e3), float(model.box.size.z * 1e3)};
  hRel = bedHeight = gap = temperatureRatio = Series{};
  if (view.clipOffset == 0) view.clipOffset = 0.5 * model.box.size.y;
}

void GuiSession::saveState(const std::string& path) {
  applyPending();  // the controls the state runs with
  sim::Controls c = sim::currentControls(model);
  c.startTime = model.vibration.startTime;
  sim::ArchiveWriter out;
  out.tag("GUIS");
  out.pod(c);
  sim::saveSimulation(out, state, work);
  const std::filesystem::path parent = std::filesystem::path(path).parent_path();
  if (!parent.empty()) std::filesystem::create_directories(parent);
  writeCheckpointFile(path, sceneFingerprint(model.sourcePath, sets), out.bytes());
}

void GuiSession::loadState(const std::string& path) {
  const std::string payload = readCheckpointFile(path, sceneFingerprint(model.sourcePath, sets), "load state");
  sim::ArchiveReader in(payload);
  // the model as the scene gave it, then the saved controls, then the saved simulation (the
  // session's state stands in until then: same scene and --set, so the same particles and grid)
  sim::Model m = sceneModel;
  sim::State st = state;
  std::vector<std::string> notices;
  try {
    if (in.nextTagIs("GUIS")) {
      in.tag("GUIS");
      sim::Controls c;
      in.pod(c);
      notices = sim::applyControls(c, m, st);
    } else {
      in.tag("RUNP");  // a `vibrobed run` checkpoint: the scene's controls; its analyses are not needed
      RunProgress progress;
      in.pod(progress);
    }
    sim::Workspace loaded;
    loaded.profile = work.profile;
    sim::loadSimulation(in, m, st, loaded, threads);
    model = std::move(m);
    state = std::move(st);
    work = std::move(loaded);
  } catch (const sim::SceneError& e) {
    throw std::runtime_error("load state: " + path + ": its controls: " + e.what());
  } catch (const sim::CheckpointError& e) {
    throw std::runtime_error("load state: " + path + ": " + e.what());
  }
  pending = sim::currentControls(model);
  pendingChanged = false;
  heldGamma = model.vibration.gamma(-model.gravity.z);
  controlError.clear();
  controlNotice = joinNotices(notices);
  banner.clear();
  hRel = bedHeight = gap = temperatureRatio = Series{};
}

std::vector<std::string> GuiSession::resetOverrides() const {
  std::vector<std::string> out = sets;
  for (size_t s = 0; s < resetCounts.size() && s < model.species.size(); ++s)
    if (resetCounts[s] != model.species[s].count)
      out.push_back("species[" + std::to_string(s) + "].count=" + std::to_string(resetCounts[s]));
  const sim::Vec3 L = model.box.size;
  if (std::abs(resetBoxMm[0] - L.x * 1e3) > 1e-4 || std::abs(resetBoxMm[1] - L.y * 1e3) > 1e-4 ||
      std::abs(resetBoxMm[2] - L.z * 1e3) > 1e-4) {
    std::ostringstream s;
    s << "box.size=[" << resetBoxMm[0] * 1e-3 << ", " << resetBoxMm[1] * 1e-3 << ", " << resetBoxMm[2] * 1e-3 << "]";
    out.push_back(s.str());
  }
  return out;
}

void GuiSession::reset() {
  const sim::Controls keep = pending;  // sliders survive a reset
  std::vector<std::string> overrides = resetOverrides();
  try {
    load(scenePath, overrides);
  } catch (const sim::SceneError& e) {
    controlError = std::string("reset: ") + e.what();
    return;
  }
  sets = overrides;
  pending = keep;
  pendingChanged = true;
}

void GuiSession::applyPending() {
  if (!pendingChanged) return;
  pendingChanged = false;
  try {
    controlNotice = joinNotices(sim::applyControls(pending, model, state));
    sim::prepareWorkspace(model, state, work, threads);
    controlError.clear();
    if (!controlNotice.empty()) std::fprintf(stderr, "vibrobed gui: %s\n", controlNotice.c_str());
  } catch (const sim::SceneError& e) {
    controlError = e.what();
    pending = sim::currentControls(model);
    std::fprintf(stderr, "vibrobed gui: refused: %s\n", controlError.c_str());
  }
}

void GuiSession::advance() {
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  const double t0 = state.time;
  const auto elapsedMs = [&] { return std::chrono::duration<double, std::milli>(Clock::now() - start).count(); };
  try {
    if (playing && banner.empty()) {
      int n = 0;
      do {
        sim::step(model, state, work);
        ++n;
      } while (stepsPerFrame > 0 ? n < stepsPerFrame : elapsedMs() < budgetMs);
    }
    for (; singleSteps > 0 && banner.empty(); --singleSteps) sim::step(model, state, work);
  } catch (const sim::Instability& e) {
    banner = e.what();
    playing = false;
    singleSteps = 0;
  }
  lastStepWall = elapsedMs() * 1e-3;
  if (lastStepWall > 0 && state.time > t0) simPerWall = 0.9 * simPerWall + 0.1 * (state.time - t0) / lastStepWall;
}

HeightPair heightPair(const sim::Model& model) {
  HeightPair p;
  if (sim::hasTwoDensities(model)) {
    p.upper = sim::densestSpecies(model);
    p.lower = sim::lightestSpecies(model);
    p.label = "h_rel = <h> " + model.species[p.upper].name + " - <h> " + model.species[p.lower].name + " [mm]";
    return p;
  }
  for (int s = 0; s < model.nSpecies; ++s) {
    if (model.isIntruder(s) || model.species[s].count == 0) continue;
    if (p.upper < 0 || model.species[s].radius > model.species[p.upper].radius) p.upper = s;
    if (p.lower < 0 || model.species[s].radius < model.species[p.lower].radius) p.lower = s;
  }
  if (p.upper < 0 || p.upper == p.lower) return HeightPair{};
  p.label = "<h> " + model.species[p.upper].name + " - <h> " + model.species[p.lower].name +
            " [mm] (one density: larger - smaller)";
  return p;
}

void GuiSession::sample() {
  const bool twoDensities = sim::hasTwoDensities(model);
  const sim::BedStats b = sim::computeBedStats(model, state, twoDensities);
  const HeightPair pair = heightPair(model);
  if (pair.upper >= 0) hRel.push(float((b.meanHeight[pair.upper] - b.meanHeight[pair.lower]) * 1e3));
  if (twoDensities) temperatureRatio.push(float(b.temperatureRatioLocal));
  bedHeight.push(float(b.bedHeight * 1e3));
  gap.push(float(b.bedBottom * 1e3));
}

namespace {

bool onOff(const std::string& word) {
  if (word == "on" || word == "1" || word == "true") return true;
  if (word == "off" || word == "0" || word == "false") return false;
  throw std::runtime_error("expected on/off, got '" + word + "'");
}

}  // namespace

int runGuiCommand(GuiSession& s, const std::string& line) {
  std::istringstream in(line);
  std::string verb, a, b;
  in >> verb >> a >> b;
  const auto number = [&](const std::string& text) {
    size_t used = 0;
    double v = 0;
    try {
      v = std::stod(text, &used);
    } catch (...) {
    }
    if (used == 0 || used != text.size()) throw std::runtime_error("'" + line + "': expected a number, got '" + text + "'");
    return v;
  };
  if (verb.empty() || verb[0] == '#') return 0;
  if (verb == "set") {  // the same path as a slider: pending controls, applied by the loop
    const double v = number(b);
    const double g = -s.model.gravity.z;
    sim::Controls& c = s.pending;
    if (a == "frequency") {
      c.frequency = v;
      if (s.holdGamma && v > 0) c.amplitude = s.heldGamma * g / std::pow(2 * M_PI * v, 2);
    } else if (a == "amplitude") c.amplitude = v;
    else if (a == "gamma") c.amplitude = c.frequency > 0 ? v * g / std::pow(2 * M_PI * c.frequency, 2) : 0;
    else if (a == "friction") c.friction = v;
    else if (a == "wall_friction") c.wallFriction = v;
    else if (a == "restitution") c.restitution = v;
    else if (a == "stiffness") c.normalStiffness = v;
    else if (a == "pressure") c.gasPressure = v;
    else throw std::runtime_error("'" + line + "': unknown control (frequency amplitude gamma friction wall_friction "
                                  "restitution stiffness pressure)");
    s.pendingChanged = true;
  } else if (verb == "hold_gamma") {
    s.holdGamma = onOff(a);
    s.heldGamma = s.model.vibration.gamma(-s.model.gravity.z);
  } else if (verb == "play") s.playing = true;
  else if (verb == "pause") s.playing = false;
  else if (verb == "step") s.singleSteps += a.empty() ? 1 : int(number(a));
  else if (verb == "reset") s.resetRequested = true;
  else if (verb == "steps_per_frame") s.stepsPerFrame = int(number(a));
  else if (verb == "color") {
    using render::ColorMode;
    if (a == "species") s.view.color = ColorMode::Species;
    else if (a == "speed") s.view.color = ColorMode::Speed;
    else if (a == "vz") s.view.color = ColorMode::VerticalVelocity;
    else if (a == "height") s.view.color = ColorMode::Height;
    else throw std::runtime_error("'" + line + "': color species|speed|vz|height");
  } else if (verb == "camera") {
    if (a != "front" && a != "orbit") throw std::runtime_error("'" + line + "': camera front|orbit");
    s.camera.mode = a == "orbit" ? render::CameraMode::Orbit : render::CameraMode::Front;
  } else if (verb == "arrows") s.view.gasArrows = onOff(a);
  else if (verb == "cells") s.view.gasCells = onOff(a);
  else if (verb == "clip") {
    s.view.clip = onOff(a);
    if (!b.empty()) s.view.clipOffset = number(b);
  } else if (verb == "screenshot") {
    if (a.empty()) throw std::runtime_error("'" + line + "': screenshot FILE.png");
    s.screenshotRequested = a;
  } else if (verb == "save_state" || verb == "load_state") {
    if (a.empty()) throw std::runtime_error("'" + line + "': " + verb + " FILE");
    (verb == "save_state" ? s.saveStateRequested : s.loadStateRequested) = a;
  } else if (verb == "wait") return std::max(0, int(number(a)));
  else if (verb == "until") s.untilTime = number(a);  // the script goes on once the simulated time reaches T
  else if (verb == "quit") s.quitRequested = true;
  else throw std::runtime_error("unknown script command '" + verb + "' (set hold_gamma play pause step reset "
                                "steps_per_frame color camera arrows clip screenshot save_state load_state wait until quit)");
  return 0;
}

}  // namespace vibrobed::app
