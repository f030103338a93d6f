// The GUI's running simulation: Model/State/Workspace, pending controls, view, plots and the
// script hook. Kept apart from the window so panels and scripts edit the same struct.
#pragma once
#include <array>
#include <string>
#include <vector>

#include "render/camera.h"
#include "render/draw_list.h"
#include "sim/controls.h"
#include "sim/model.h"
#include "sim/state.h"
#include "sim/workspace.h"

namespace vibrobed::app {

struct GuiOptions {
  std::string scene = "default";   // preset name or path
  std::vector<std::string> sets;   // --set key=value
  int frames = 0;                  // run N frames, then screenshot (if asked) and exit
  std::string screenshot;          // PNG of the window at the end
  std::string script;              // commands (or a file of them), see runGuiCommand
  std::string state;               // start from this saved state or `vibrobed run` checkpoint
  int threads = 1;                 // llvmpipe shares the cores: OpenMP barriers spin against it
  int width = 1280, height = 800;
  double demoTime = 0.5;            // headless fallback: simulated seconds of the demo (the default bed segregates by then)
  std::string demoOut = "out/demo";
};

// The two bed species the GUI's height plot compares, <h> upper - <h> lower: the densest and the
// lightest (h_rel, eq. 4.1, as in stats.csv); with one density the largest and the smallest
// (size segregation, e.g. the S5 red/blue beads); {-1, -1} with one bed species (no plot).
struct HeightPair {
  int upper = -1, lower = -1;
  std::string label;  // names both species, [mm]
};
HeightPair heightPair(const sim::Model& model);

// A rolling series for ImGui::PlotLines.
struct Series {
  std::vector<float> values;
  size_t capacity = 400;
  void push(float v) {
    if (values.size() == capacity) values.erase(values.begin());
    values.push_back(v);
  }
};

struct GuiSession {
  // the scene and what a reset reloads
  std::string scenePath;
  std::vector<std::string> sets;        // from the command line (dropped when another scene is picked)
  std::vector<int> resetCounts;         // particles per species, applied on reset
  std::array<float, 3> resetBoxMm{};    // box size [mm], applied on reset
  int threads = 2;

  sim::Model model;
  sim::Model sceneModel;                // the model as loaded, before any control change (loadState)
  sim::State state;
  sim::Workspace work;

  // controls: sliders edit `pending`; applyControls runs once per frame when `pendingChanged`
  sim::Controls pending;
  bool pendingChanged = false;
  bool holdGamma = false;
  double heldGamma = 0;
  std::string controlError;             // last SceneError from applyControls (the change was refused)
  std::string controlNotice;            // the stability guard's notices of the last load or change

  bool playing = true;
  int stepsPerFrame = 0;                // 0 = real-time budget
  float budgetMs = 30;                  // stepping time per frame when stepsPerFrame == 0
  int singleSteps = 0;                  // steps to take this frame while paused
  std::string banner;                   // instability diagnosis; the run is paused

  render::ViewOptions view;
  render::Camera camera;
  render::LegendRange legend;           // of the last draw list, for the panel

  // statistics
  Series hRel, bedHeight, gap;          // [mm]
  Series temperatureRatio;              // theta densest / theta lightest where they meet [-] (sim/analysis/bed_stats.h)
  double simPerWall = 0;                // simulated seconds per wall second
  double lastStepWall = 0;              // wall seconds spent stepping in the last frame
  long long frame = 0;

  // actions requested by panels or the script, done by the loop
  bool resetRequested = false;
  std::string loadRequested;            // scene path to load
  std::string stateFile = "out/gui_state.bin";  // Save state / Load state (panel text field)
  std::string saveStateRequested;       // path: the loop saves the state there
  std::string loadStateRequested;       // path: the loop loads the state from there
  std::string stateMessage;             // the last save / load, for the panel
  std::string screenshotRequested;      // PNG path
  bool recording = false;
  int recordFrame = 0;
  std::string recordDir = "out/record";
  bool quitRequested = false;
  double untilTime = -1;                // [s] script `until T`: simulated time the script waits for

  void load(const std::string& path, const std::vector<std::string>& overrides);
  void reset();
  // The session's simulation and controls (vibration phase included) as a checkpoint file of the
  // scene and --set of this session; loadState also takes a `vibrobed run` checkpoint of them (its
  // controls are the scene's). A run resumed from a saved state continues bit for bit. Both throw
  // std::runtime_error naming the problem; a failed load leaves the session as it was.
  void saveState(const std::string& path);
  void loadState(const std::string& path);
  void applyPending();                  // applyControls + Workspace rebuild, errors to controlError
  void advance();                       // steps within the budget (or single steps), catches Instability
  void sample();                        // bed statistics into the plots
  std::vector<std::string> resetOverrides() const;
};

// Executes a script command ("set frequency 60", "step 10", "screenshot a.png", ...); returns the
// number of frames to wait before the next command, or throws std::runtime_error on a bad command.
int runGuiCommand(GuiSession& session, const std::string& command);

// The panels (app/gui_panels.cpp): a left bar (scene, controls, view) of `width` and a right bar
// (statistics, plots) of `statsWidth` in a window `windowWidth` wide.
void drawPanels(GuiSession& session, float width, float height, float statsWidth, float windowWidth);

}  // namespace vibrobed::app
