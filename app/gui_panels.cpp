// The GUI side bar (Dear ImGui 1.86): scene and run controls, sliders on the running model,
// view options with the colour legend, statistics with per-stage timings and live plots.
#include <imgui.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>

#include "app/gui_session.h"
#include "app/scene_files.h"
#include "render/colormap.h"
#include "sim/analysis/bed_stats.h"
#include "sim/gas/flow_solver.h"
#include "sim/scene/compile_scene.h"

namespace vibrobed::app {

namespace {

constexpr double kBar = 1e5;  // [Pa]

void scenePanel(GuiSession& s) {
  const std::string current = std::filesystem::path(s.scenePath).stem().string();
  if (ImGui::BeginCombo("scene", current.c_str())) {
    for (const std::string& path : presetPaths()) {
      const std::string name = std::filesystem::path(path).stem().string();
      if (ImGui::Selectable(name.c_str(), path == s.scenePath)) s.loadRequested = path;
    }
    ImGui::EndCombo();
  }
  if (!s.model.description.empty()) ImGui::TextWrapped("%s", s.model.description.c_str());
  if (ImGui::Button(s.playing ? "Pause (space)" : "Play (space)")) s.playing = !s.playing;
  ImGui::SameLine();
  if (ImGui::Button("Step (s)")) s.singleSteps += 1;
  ImGui::SameLine();
  if (ImGui::Button("Reset (r)")) s.resetRequested = true;
  // a prepared state (a long `vibrobed run --checkpoint-every` of this scene, or one saved here)
  char file[512];
  std::snprintf(file, sizeof file, "%s", s.stateFile.c_str());
  if (ImGui::InputText("state file", file, sizeof file)) s.stateFile = file;
  if (ImGui::Button("Save state")) s.saveStateRequested = s.stateFile;
  ImGui::SameLine();
  if (ImGui::Button("Load state")) s.loadStateRequested = s.stateFile;
  if (!s.stateMessage.empty()) ImGui::TextWrapped("%s", s.stateMessage.c_str());
  ImGui::SliderInt("steps/frame", &s.stepsPerFrame, 0, 200, s.stepsPerFrame == 0 ? "real-time budget" : "%d");
  if (s.stepsPerFrame == 0) ImGui::SliderFloat("budget [ms]", &s.budgetMs, 1, 200, "%.0f");
  if (ImGui::Button("Screenshot")) {
    char name[64];
    std::snprintf(name, sizeof name, "out/screenshots/screenshot_%06lld.png", s.frame);
    s.screenshotRequested = name;
  }
  ImGui::SameLine();
  if (ImGui::Checkbox("Record frames", &s.recording) && s.recording) s.recordFrame = 0;
  if (s.recording) ImGui::Text("recording to %s/ (%d)", s.recordDir.c_str(), s.recordFrame);
}

void controlsPanel(GuiSession& s) {
  sim::Controls& c = s.pending;
  const double g = -s.model.gravity.z;
  const double d = s.model.species.empty() ? 1e-4 : 2 * s.model.species[0].radius;
  bool changed = false;

  float f = float(c.frequency), amm = float(c.amplitude * 1e3);
  if (ImGui::SliderFloat("frequency [Hz]", &f, 0, 200, "%.1f")) {
    c.frequency = f;
    if (s.holdGamma && f > 0) c.amplitude = s.heldGamma * g / std::pow(2 * M_PI * f, 2);
    changed = true;
  }
  if (ImGui::SliderFloat("amplitude [mm]", &amm, 0, float(s.model.box.size.z * 1e3 / 2), "%.3f")) {
    c.amplitude = amm * 1e-3;
    changed = true;
  }
  const double w = 2 * M_PI * c.frequency;
  const double gamma = g > 0 ? c.amplitude * w * w / g : 0;
  const double vb = g > 0 ? c.amplitude * w / std::sqrt(g * d) : 0;
  ImGui::Text("Gamma = %.2f   V_b = A w / sqrt(g d) = %.2f", gamma, vb);
  if (ImGui::Checkbox("hold Gamma (f moves A)", &s.holdGamma)) s.heldGamma = gamma;
  if (!s.holdGamma) s.heldGamma = gamma;

  float mu = float(c.friction), muw = float(c.wallFriction), en = float(c.restitution), kn = float(c.normalStiffness);
  if (ImGui::SliderFloat("friction p-p", &mu, 0, 1, "%.3f")) c.friction = mu, changed = true;
  if (ImGui::SliderFloat("friction p-wall", &muw, 0, 1, "%.3f")) c.wallFriction = muw, changed = true;
  if (ImGui::SliderFloat("restitution e_n", &en, 0.05f, 1, "%.3f")) c.restitution = en, changed = true;
  if (ImGui::SliderFloat("stiffness k_n [N/m]", &kn, 1, 1e6, "%.4g", ImGuiSliderFlags_Logarithmic))
    c.normalStiffness = kn, changed = true;
  ImGui::Text("dt = %.3g s (K_N = %.1f steps per contact)", s.model.particleTimeStep, s.model.stepsPerContact);

  float bar = float(c.gasPressure / kBar);
  if (ImGui::SliderFloat("gas pressure [bar]", &bar, 0, 100, bar == 0 ? "vacuum" : "%.3g", ImGuiSliderFlags_Logarithmic))
    c.gasPressure = bar < 1e-4f ? 0.0 : bar * kBar, changed = true;
  if (s.model.gas.enabled)
    ImGui::Text("gas: %d x %d x %d cells, DT = %.3g s", s.model.gas.cells[0], s.model.gas.cells[1], s.model.gas.cells[2],
                s.model.gas.timeStep);
  else
    ImGui::TextDisabled("gas: vacuum (no gas stages run)");
  if (changed) s.pendingChanged = true;
  // the stability guard: a refused change in red (the model kept its values), notices in amber
  if (!s.controlError.empty()) {
    ImGui::PushStyleColor(ImGuiCol_Text, ImVec4{1, 0.35f, 0.3f, 1});
    ImGui::TextWrapped("refused: %s", s.controlError.c_str());
    ImGui::PopStyleColor();
  }
  if (!s.controlNotice.empty()) {
    ImGui::PushStyleColor(ImGuiCol_Text, ImVec4{1, 0.8f, 0.2f, 1});
    ImGui::TextWrapped("%s", s.controlNotice.c_str());
    ImGui::PopStyleColor();
  }

  if (ImGui::TreeNode("needs a reset")) {
    for (size_t i = 0; i < s.resetCounts.size() && i < s.model.species.size(); ++i)
      ImGui::InputInt(("count " + s.model.species[i].name).c_str(), &s.resetCounts[i], 100, 1000);
    ImGui::InputFloat3("box [mm]", s.resetBoxMm.data(), "%.3f");
    if (s.resetOverrides().size() != s.sets.size()) ImGui::TextColored({1, 0.8f, 0.2f, 1}, "applies on reset");
    ImGui::TreePop();
  }
}

void legend(const render::LegendRange& l) {
  if (!l.visible) return;
  ImGui::Text("%s", l.label.c_str());
  ImDrawList* draw = ImGui::GetWindowDrawList();
  const ImVec2 p = ImGui::GetCursorScreenPos();
  const float width = ImGui::GetContentRegionAvail().x, height = 12;
  const int n = 32;
  for (int i = 0; i < n; ++i) {
    const render::Rgb a = render::colormap(l.map, double(i) / n), b = render::colormap(l.map, double(i + 1) / n);
    draw->AddRectFilledMultiColor({p.x + width * i / n, p.y}, {p.x + width * (i + 1) / n, p.y + height},
                                  ImColor(a[0], a[1], a[2]), ImColor(b[0], b[1], b[2]), ImColor(b[0], b[1], b[2]),
                                  ImColor(a[0], a[1], a[2]));
  }
  ImGui::Dummy({width, height});
  ImGui::Text("%.3g", l.lo);
  ImGui::SameLine(width - 40);
  ImGui::Text("%.3g", l.hi);
}

void viewPanel(GuiSession& s, const render::LegendRange& particleLegend) {
  render::ViewOptions& v = s.view;
  const char* colors[] = {"species", "speed", "v_z", "height"};
  int color = int(v.color);
  if (ImGui::Combo("colour", &color, colors, 4)) v.color = render::ColorMode(color);
  legend(particleLegend);
  const char* cameras[] = {"front (ortho)", "orbit (perspective)"};
  int camera = int(s.camera.mode);
  if (ImGui::Combo("camera", &camera, cameras, 2)) s.camera.mode = render::CameraMode(camera);
  if (s.camera.mode == render::CameraMode::Orbit) {
    ImGui::SliderFloat("yaw", &s.camera.yaw, -3.14f, 3.14f);
    ImGui::SliderFloat("pitch", &s.camera.pitch, -1.5f, 1.5f);
  }
  ImGui::SliderFloat("zoom", &s.camera.zoom, 0.3f, 8, "%.2f", ImGuiSliderFlags_Logarithmic);
  ImGui::Checkbox("clip plane (y >=)", &v.clip);
  if (v.clip) {
    float y = float(v.clipOffset * 1e3);
    if (ImGui::SliderFloat("clip y [mm]", &y, 0, float(s.model.box.size.y * 1e3), "%.3f")) v.clipOffset = y * 1e-3;
  }
  ImGui::Checkbox("walls", &v.walls);
  ImGui::BeginDisabled(!s.model.gas.enabled);
  ImGui::Checkbox("gas arrows", &v.gasArrows);
  ImGui::Checkbox("gas cells (lab frame: cut / wall cells)", &v.gasCells);
  float scale = float(v.arrowScale);
  if (ImGui::SliderFloat("arrow scale [m per m/s]", &scale, 1e-5f, 1e-1f, "%.2g", ImGuiSliderFlags_Logarithmic))
    v.arrowScale = scale;
  ImGui::SliderInt("arrow stride", &v.arrowStride, 1, 8);
  const char* fields[] = {"none", "void fraction", "pressure", "gas speed"};
  int field = int(v.field);
  if (ImGui::Combo("field", &field, fields, 4)) v.field = render::FieldQuantity(field);
  ImGui::EndDisabled();
}

void statsPanel(GuiSession& s) {
  const ImGuiIO& io = ImGui::GetIO();
  ImGui::Text("%.1f frames/s   t = %.4f s", io.Framerate, s.state.time);
  ImGui::Text("sim/wall = %.3g (simulated s per wall s)", s.simPerWall);
  ImGui::Text("%d particles, max overlap %.2f %% of d", s.state.nParticles, 100 * s.work.maxOverlapRatio);
  if (s.model.gas.enabled) {
    const sim::GasStats g = sim::gasStats(s.model, s.state, s.work);
    ImGui::Text("gas mass change %.1e", g.relativeMassChange);
    ImGui::Text("gas pressure drop over the bed %.1f Pa", g.bedPressureDrop);
  } else {
    ImGui::Text("gas: none (vacuum)");
  }
  const sim::Profile& p = s.work.profile;
  if (p.steps > 0 && ImGui::BeginTable("profile", 2, ImGuiTableFlags_RowBg)) {
    const std::pair<const char*, double> stages[] = {
        {"neighbor list", p.neighborList}, {"body forces", p.bodyForces}, {"contacts", p.contacts},
        {"walls", p.walls}, {"drag", p.drag}, {"integrate", p.integrate}, {"void fraction", p.voidFraction},
        {"gas", p.gas}, {"check", p.check}, {"total", p.total}};
    for (const auto& [name, seconds] : stages) {
      ImGui::TableNextRow();
      ImGui::TableNextColumn();
      ImGui::TextUnformatted(name);
      ImGui::TableNextColumn();
      ImGui::Text("%9.2f us/step", 1e6 * seconds / double(p.steps));
    }
    ImGui::EndTable();
  }
  if (ImGui::SmallButton("reset timings")) s.work.profile.reset();
  const auto plot = [](const char* label, const Series& series) {
    char overlay[48];
    std::snprintf(overlay, sizeof overlay, "%.3f", series.values.empty() ? 0.0f : series.values.back());
    ImGui::TextWrapped("%s", label);
    ImGui::PlotLines((std::string("##") + label).c_str(), series.values.data(), int(series.values.size()), 0, overlay,
                     FLT_MAX, FLT_MAX, {ImGui::GetContentRegionAvail().x, 60});
  };
  const HeightPair heights = heightPair(s.model);
  if (heights.upper >= 0) plot(heights.label.c_str(), s.hRel);
  plot("bed height (top 5 %) [mm]", s.bedHeight);
  plot("gap between bed and plate [mm]", s.gap);
  if (!s.temperatureRatio.values.empty()) {  // granular temperatures, bed_stats.h: 1 equal, m_l / m_d equipartition
    const std::string label = "theta " + s.model.species[sim::densestSpecies(s.model)].name + "/" +
                              s.model.species[sim::lightestSpecies(s.model)].name + ", shared cells";
    plot(label.c_str(), s.temperatureRatio);
  }
}

}  // namespace

void drawPanels(GuiSession& s, float width, float height, float statsWidth, float windowWidth) {
  const ImGuiWindowFlags fixed = ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize | ImGuiWindowFlags_NoCollapse;
  ImGui::SetNextWindowPos({0, 0});
  ImGui::SetNextWindowSize({width, height});
  ImGui::Begin("vibrobed", nullptr, fixed);
  if (!s.banner.empty()) {
    ImGui::PushStyleColor(ImGuiCol_ChildBg, ImVec4(0.55f, 0.1f, 0.1f, 1));
    ImGui::BeginChild("banner", {0, 90}, true);
    ImGui::TextWrapped("Unstable, paused: %s", s.banner.c_str());
    ImGui::TextWrapped("Lower k_n or raise K_N, then Reset.");
    ImGui::EndChild();
    ImGui::PopStyleColor();
  }
  if (ImGui::CollapsingHeader("Scene", ImGuiTreeNodeFlags_DefaultOpen)) scenePanel(s);
  if (ImGui::CollapsingHeader("Controls", ImGuiTreeNodeFlags_DefaultOpen)) controlsPanel(s);
  if (ImGui::CollapsingHeader("View", ImGuiTreeNodeFlags_DefaultOpen)) viewPanel(s, s.legend);
  ImGui::End();
  ImGui::SetNextWindowPos({windowWidth - statsWidth, 0});
  ImGui::SetNextWindowSize({statsWidth, height});
  ImGui::Begin("statistics", nullptr, fixed);
  statsPanel(s);
  ImGui::End();
}

}  // namespace vibrobed::app
