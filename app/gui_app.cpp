// `vibrobed gui [SCENE]` (and `vibrobed` alone): GLFW + Dear ImGui explorer over the one renderer.
// The loop follows Dear ImGui's example: poll, new frame, panels, apply controls, step within a
// budget, draw, UI, swap. Without a display it renders a short headless demo instead.
#include <imgui.h>
#include <backends/imgui_impl_glfw.h>
#include <backends/imgui_impl_opengl3.h>

#include "render/gl.h"  // after imgui_impl_opengl3.h, which includes no GL header itself

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "app/commands.h"
#include "app/frame_output.h"
#include "app/gui_session.h"
#include "app/scene_files.h"
#include "render/gl_context.h"
#include "render/renderer.h"
#include "sim/errors.h"
#include "sim/step.h"

namespace vibrobed::app {

namespace fs = std::filesystem;

namespace {

constexpr float kPanelWidth = 380;       // left bar [px]
constexpr float kStatsWidth = 330;       // right bar [px]

std::vector<std::string> scriptLines(const std::string& script) {
  std::string text = script;
  if (!script.empty() && fs::is_regular_file(script)) {
    std::ifstream in(script);
    std::stringstream all;
    all << in.rdbuf();
    text = all.str();
  }
  std::vector<std::string> lines;
  std::string line;
  for (char c : text + "\n") {
    if (c == '\n' || c == ';') {
      const size_t a = line.find_first_not_of(" \t\r"), b = line.find_last_not_of(" \t\r");
      if (a != std::string::npos) lines.push_back(line.substr(a, b - a + 1));
      line.clear();
    } else {
      line += c;
    }
  }
  return lines;
}

void saveScreenshot(const render::GlfwWindow& window, const std::string& path) {
  if (fs::path(path).has_parent_path()) fs::create_directories(fs::path(path).parent_path());
  render::writePng(path, window.read());
  std::printf("screenshot: %s\n", path.c_str());
}

void handleKeys(GuiSession& s) {
  if (ImGui::GetIO().WantCaptureKeyboard) return;
  if (ImGui::IsKeyPressed(GLFW_KEY_SPACE)) s.playing = !s.playing;
  if (ImGui::IsKeyPressed(GLFW_KEY_S)) s.singleSteps += 1;
  if (ImGui::IsKeyPressed(GLFW_KEY_R)) s.resetRequested = true;
}

void handleMouse(GuiSession& s) {
  const ImGuiIO& io = ImGui::GetIO();
  if (io.WantCaptureMouse) return;
  if (io.MouseWheel != 0) s.camera.zoom = std::clamp(s.camera.zoom * std::pow(1.1f, io.MouseWheel), 0.3f, 8.0f);
  if (s.camera.mode == render::CameraMode::Orbit && ImGui::IsMouseDragging(ImGuiMouseButton_Left)) {
    s.camera.yaw += io.MouseDelta.x * 0.01f;
    s.camera.pitch = std::clamp(s.camera.pitch + io.MouseDelta.y * 0.01f, -1.5f, 1.5f);
  }
}

// --state FILE: throws (the caller reports it) when the file does not fit the scene
void loadStartState(GuiSession& s, const std::string& path) {
  s.loadState(path);
  std::fprintf(stderr, "vibrobed gui: loaded the state %s at t = %.6g s\n", path.c_str(), s.state.time);
}

// Save state / Load state requested by the panel or a script; failures go to the panel and stderr
void handleStateRequests(GuiSession& s) {
  const auto attempt = [&s](std::string& request, bool save) {
    if (request.empty()) return;
    try {
      if (save) s.saveState(request);
      else s.loadState(request);
      char text[512];
      std::snprintf(text, sizeof text, "%s %s at t = %.6g s", save ? "saved" : "loaded", request.c_str(), s.state.time);
      s.stateMessage = text;
    } catch (const std::exception& e) {
      s.stateMessage = std::string(save ? "save state: " : "") + e.what();
    }
    std::fprintf(stderr, "vibrobed gui: %s\n", s.stateMessage.c_str());
    request.clear();
  };
  attempt(s.saveStateRequested, true);
  attempt(s.loadStateRequested, false);
}

int runWindow(const GuiOptions& opt, render::GlfwWindow& window) {
  GuiSession s;
  s.threads = opt.threads;
  s.sets = opt.sets;
  s.load(resolveScenePath(opt.scene), opt.sets);
  if (!opt.state.empty()) loadStartState(s, opt.state);

  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGui::GetIO().IniFilename = nullptr;
  ImGui::StyleColorsDark();
  ImGui_ImplGlfw_InitForOpenGL(window.handle(), true);
  ImGui_ImplOpenGL3_Init("#version 330 core");
  int exitCode = 0;
  {
    render::Renderer renderer;
    render::GasView gasView;
    renderer.style.legendBar = false;  // the View panel draws the legend with its numbers
    const std::vector<std::string> script = scriptLines(opt.script);
    size_t next = 0;
    int wait = 0;
    const double startTime = glfwGetTime();
    const double startSimTime = s.state.time;
    while (!glfwWindowShouldClose(window.handle())) {
      glfwPollEvents();
      ImGui_ImplOpenGL3_NewFrame();
      ImGui_ImplGlfw_NewFrame();
      ImGui::NewFrame();

      // a script waits for frames (`wait N`) or for simulated time (`until T`, while the run plays)
      const auto scriptWaits = [&] { return wait > 0 || (s.state.time < s.untilTime && s.playing && s.banner.empty()); };
      while (!scriptWaits() && next < script.size()) wait = runGuiCommand(s, script[next++]);
      if (wait > 0) --wait;
      int width = 0, height = 0, windowWidth = 0, windowHeight = 0;
      window.framebufferSize(width, height);
      glfwGetWindowSize(window.handle(), &windowWidth, &windowHeight);
      const float pixelRatio = windowWidth > 0 ? float(width) / float(windowWidth) : 1.0f;  // HiDPI
      drawPanels(s, kPanelWidth, float(windowHeight), kStatsWidth, float(windowWidth));
      handleKeys(s);
      handleMouse(s);

      if (!s.loadRequested.empty()) {
        try {
          s.sets.clear();
          s.load(s.loadRequested, {});
        } catch (const sim::SceneError& e) {
          s.controlError = e.what();
        }
        s.loadRequested.clear();
      }
      if (s.resetRequested) s.reset(), s.resetRequested = false;
      handleStateRequests(s);
      s.applyPending();
      s.advance();
      if (s.frame % 4 == 0) s.sample();

      const render::DrawList list = render::buildDrawList(s.model, s.state, s.view, gasView.update(s.model, s.state));
      s.legend = list.legend;
      const int viewX = std::min(width - 1, int(kPanelWidth * pixelRatio));
      const int viewWidth = std::max(1, width - viewX - int(kStatsWidth * pixelRatio));
      renderer.draw(list, s.camera, viewWidth, height, viewX, 0);
      glViewport(0, 0, width, height);
      ImGui::Render();
      ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());

      if (s.recording) {
        char name[32];
        std::snprintf(name, sizeof name, "/frame_%05d.png", s.recordFrame++);
        fs::create_directories(s.recordDir);
        render::writePng(s.recordDir + name, window.read());
      }
      if (!s.screenshotRequested.empty()) saveScreenshot(window, s.screenshotRequested), s.screenshotRequested.clear();
      ++s.frame;
      const bool lastFrame = (opt.frames > 0 && s.frame >= opt.frames) || s.quitRequested;
      if (lastFrame && !opt.screenshot.empty()) saveScreenshot(window, opt.screenshot);
      glfwSwapBuffers(window.handle());
      if (lastFrame) break;
    }
    if (!s.banner.empty()) std::fprintf(stderr, "vibrobed gui: %s\n", s.banner.c_str());
    const double seconds = glfwGetTime() - startTime;
    std::fprintf(stderr, "vibrobed gui: %lld frames in %.2f s (%.1f frames/s), %d particles, simulated %.4f s (%.4f simulated s per wall s)\n",
                 s.frame, seconds, seconds > 0 ? double(s.frame) / seconds : 0.0, s.state.nParticles,
                 s.state.time - startSimTime, seconds > 0 ? (s.state.time - startSimTime) / seconds : 0.0);
  }
  ImGui_ImplOpenGL3_Shutdown();
  ImGui_ImplGlfw_Shutdown();
  ImGui::DestroyContext();
  return exitCode;
}

}  // namespace

// The no-display fallback: a short run of the scene with PNG frames and a movie (if ffmpeg).
int runHeadlessDemo(const GuiOptions& opt) {
  GuiSession session;  // the GUI's load path, so that --state works here too
  session.threads = opt.threads;
  session.sets = opt.sets;
  session.load(resolveScenePath(opt.scene), opt.sets);
  if (!opt.state.empty()) loadStartState(session, opt.state);
  sim::Model& model = session.model;
  sim::State& state = session.state;
  sim::Workspace& work = session.work;
  model.endTime = state.time + opt.demoTime;
  FrameOptions frames;
  frames.frames = 60;
  frames.width = 960, frames.height = 540;
  if (haveFfmpeg()) frames.movie = (fs::path(opt.demoOut) / "demo.mp4").string();
  FrameOutput out(frames, model, state.time, opt.demoOut);
  std::fprintf(stderr, "vibrobed: rendering a %.2g s headless demo of %s (%d particles) into %s\n", opt.demoTime,
               model.name.c_str(), state.nParticles, opt.demoOut.c_str());
  int code = 0;
  try {
    while (true) {
      if (out.wantsFrameAt(state.time)) out.capture(model, state);
      if (state.time >= model.endTime) break;
      sim::step(model, state, work);
    }
  } catch (const sim::Instability& e) {
    std::fprintf(stderr, "vibrobed: %s\n", e.what());
    code = 3;
  }
  if (!out.finish()) code = code ? code : 1;
  const std::string movie = frames.movie.empty() ? "" : fs::absolute(frames.movie).string();
  std::printf("demo: %d frames in %s%s%s\n", out.framesWritten(), fs::absolute(out.framesDir()).c_str(),
              movie.empty() ? " (ffmpeg not installed: no movie)" : ", movie ", movie.c_str());
  return code;
}

int runGui(const GuiOptions& opt) {
  std::unique_ptr<render::GlfwWindow> window;
  try {
    window = std::make_unique<render::GlfwWindow>(opt.width, opt.height, "vibrobed");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "vibrobed: cannot open a window (%s)\n", e.what());
    return runHeadlessDemo(opt);
  }
  return runWindow(opt, *window);
}

void registerGuiCommand(CLI::App& root, int& exitCode) {
  auto opt = std::make_shared<GuiOptions>();
  CLI::App* cmd = root.add_subcommand("gui", "Open the interactive explorer (the default without a subcommand)");
  cmd->add_option("scene", opt->scene, "Scene file or preset name (default: default)");
  cmd->add_option("--set", opt->sets, "Override a scene key: key=value (repeatable)");
  cmd->add_option("--frames", opt->frames, "Run N frames, then exit (with --screenshot: save it first)")
      ->check(nonNegative());
  cmd->add_option("--screenshot", opt->screenshot, "Save a PNG of the window at the end");
  cmd->add_option("--script", opt->script,
                  "Commands separated by ';' or a file of them: set frequency 60; step 10; screenshot a.png; wait 5; until 0.5; quit");
  cmd->add_option("--threads", opt->threads, "OpenMP threads")->check(CLI::Range(1, 256));
  cmd->add_option("--state", opt->state,
                  "Start from a state saved by the GUI (Save state) or a `vibrobed run` checkpoint of the same scene and --set");
  cmd->add_option_function<std::string>(
      "--size",
      [opt](const std::string& s) {
        if (std::sscanf(s.c_str(), "%dx%d", &opt->width, &opt->height) != 2 || opt->width < 320 || opt->height < 240)
          throw CLI::ValidationError("--size", "expected WxH >= 320x240, got '" + s + "'");
      },
      "Window size WxH (default 1280x800)");
  cmd->add_option("--demo-time", opt->demoTime, "Without a display: simulated seconds of the headless demo")
      ->check(positive());
  cmd->add_option("--demo-out", opt->demoOut, "Without a display: output folder of the demo");
  cmd->callback([opt, &exitCode]() { exitCode = runGui(*opt); });
  // `vibrobed` with no subcommand opens the GUI on the default scene
  root.callback([&root, &exitCode]() {
    if (root.get_subcommands().empty()) exitCode = runGui(GuiOptions{});
  });
}

}  // namespace vibrobed::app
