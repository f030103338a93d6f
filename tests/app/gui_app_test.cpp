// Tests app/gui_app.cpp end to end: the GUI under Xvfb with a script (slider, step, screenshot),
// and the headless demo it falls back to without a display.
#include <gtest/gtest.h>

#include "support/temp_folders.h"
#include <unistd.h>

#include <stb/stb_image.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

using vibrobed::test::tempFolders;

// 400 particles in a thin box; bronze is pure red so the screenshot check cannot mistake the UI for it
constexpr const char* kScene = R"toml(
[scene]
name = "gui smoke"
[[species]]
name = "glass"
density = 2525
radius = 100e-6
count = 300
color = [0.55, 0.75, 0.95]
[[species]]
name = "bronze"
density = 8900
radius = 100e-6
count = 100
color = [1.0, 0.0, 0.0]
[box]
size = [4e-3, 0.4e-3, 6e-3]
[vibration]
frequency = 50
gamma = 3
[time]
end = 1.0
)toml";

fs::path writeScene(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("vibrobed_gui_test_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  tempFolders().paths.push_back(dir);
  std::ofstream(dir / "scene.toml") << kScene;
  return dir;
}

bool haveXvfb() { return std::system("command -v xvfb-run > /dev/null 2>&1") == 0; }

TEST(GuiAppTest, ScriptedRunUnderXvfbSavesAScreenshotWithParticles) {
  if (!haveXvfb()) GTEST_FAIL() << "xvfb-run is not installed (test.sh installs xvfb)";
  const fs::path dir = writeScene("xvfb");
  const fs::path shot = dir / "shot.png";
  const std::string command = "xvfb-run -a -s '-screen 0 1280x1024x24' " + std::string(VIBROBED_BINARY) + " gui '" +
                              (dir / "scene.toml").string() + "' --size 1024x700 --frames 12 --screenshot '" +
                              shot.string() + "' --script 'set frequency 70; pause; step 3; wait 2; play' > '" +
                              (dir / "log.txt").string() + "' 2>&1";
  ASSERT_EQ(std::system(command.c_str()), 0) << std::ifstream(dir / "log.txt").rdbuf();
  int w = 0, h = 0, n = 0;
  unsigned char* pixels = stbi_load(shot.c_str(), &w, &h, &n, 4);
  ASSERT_NE(pixels, nullptr);
  EXPECT_EQ(w, 1024);
  EXPECT_EQ(h, 700);
  long red = 0;  // bronze pixels right of the side panel
  for (int y = 0; y < h; ++y)
    for (int x = 400; x < w; ++x) {
      const unsigned char* p = pixels + (size_t(y) * w + x) * 4;
      red += p[0] > 150 && p[1] < 60 && p[2] < 60;
    }
  stbi_image_free(pixels);
  EXPECT_GT(red, 2000);
}

TEST(GuiAppTest, ScriptWaitsForSimulatedTime) {
  if (!haveXvfb()) GTEST_FAIL() << "xvfb-run is not installed (test.sh installs xvfb)";
  const fs::path dir = writeScene("until");
  const std::string command = "xvfb-run -a -s '-screen 0 1280x1024x24' " + std::string(VIBROBED_BINARY) + " gui '" +
                              (dir / "scene.toml").string() + "' --size 800x600 --script 'until 0.01; quit' > '" +
                              (dir / "log.txt").string() + "' 2>&1";
  ASSERT_EQ(std::system(command.c_str()), 0) << std::ifstream(dir / "log.txt").rdbuf();
  std::stringstream log;
  log << std::ifstream(dir / "log.txt").rdbuf();
  const size_t at = log.str().find("simulated ");
  ASSERT_NE(at, std::string::npos) << log.str();
  const double simulated = std::atof(log.str().c_str() + at + 10);
  std::printf("gui script 'until 0.01': %s", log.str().substr(log.str().rfind("vibrobed gui:")).c_str());
  EXPECT_GE(simulated, 0.01);
  EXPECT_LT(simulated, 0.05);  // stops soon after, not at the end of the run
}

TEST(GuiAppTest, SaveStateAndLoadStateFromTheScriptAndTheCommandLine) {
  if (!haveXvfb()) GTEST_FAIL() << "xvfb-run is not installed (test.sh installs xvfb)";
  const fs::path dir = writeScene("state");
  const fs::path state = dir / "saved" / "state.bin";
  const std::string gui = "xvfb-run -a -s '-screen 0 1280x1024x24' " + std::string(VIBROBED_BINARY) + " gui '" +
                          (dir / "scene.toml").string() + "' --size 800x600 ";
  // save after a few steps, step on, load it back: the time returns to the saved one
  std::string command = gui + "--script 'pause; step 3; wait 2; save_state " + state.string() +
                        "; wait 1; step 4; wait 2; load_state " + state.string() + "; wait 2; quit' > '" +
                        (dir / "log.txt").string() + "' 2>&1";
  ASSERT_EQ(std::system(command.c_str()), 0) << std::ifstream(dir / "log.txt").rdbuf();
  std::stringstream log;
  log << std::ifstream(dir / "log.txt").rdbuf();
  std::printf("%s", log.str().c_str());
  const size_t saved = log.str().find("vibrobed gui: saved ");
  const size_t loaded = log.str().find("vibrobed gui: loaded ");
  ASSERT_NE(saved, std::string::npos);
  ASSERT_NE(loaded, std::string::npos);
  const auto timeAfter = [&](size_t from) { return std::atof(log.str().c_str() + log.str().find("at t = ", from) + 7); };
  EXPECT_EQ(timeAfter(saved), timeAfter(loaded));
  EXPECT_TRUE(fs::exists(state));

  // --state: the window starts from it; a file that is not a state is refused with the reason
  command = gui + "--state '" + state.string() + "' --frames 3 > '" + (dir / "log2.txt").string() + "' 2>&1";
  ASSERT_EQ(std::system(command.c_str()), 0) << std::ifstream(dir / "log2.txt").rdbuf();
  std::stringstream log2;
  log2 << std::ifstream(dir / "log2.txt").rdbuf();
  EXPECT_NE(log2.str().find("loaded the state"), std::string::npos) << log2.str();
  std::ofstream(dir / "junk.bin") << "junk";
  command = gui + "--state '" + (dir / "junk.bin").string() + "' --frames 3 > '" + (dir / "log3.txt").string() + "' 2>&1";
  EXPECT_NE(std::system(command.c_str()), 0);
  std::stringstream log3;
  log3 << std::ifstream(dir / "log3.txt").rdbuf();
  std::printf("%s", log3.str().c_str());
  EXPECT_NE(log3.str().find("not a vibrobed checkpoint"), std::string::npos) << log3.str();
}

TEST(GuiAppTest, WithoutADisplayRendersAHeadlessDemo) {
  const fs::path dir = writeScene("nodisplay");
  const std::string command = "env -u DISPLAY -u WAYLAND_DISPLAY " + std::string(VIBROBED_BINARY) + " gui '" +
                              (dir / "scene.toml").string() + "' --demo-time 0.002 --demo-out '" +
                              (dir / "demo").string() + "' > '" + (dir / "log.txt").string() + "' 2>&1";
  ASSERT_EQ(std::system(command.c_str()), 0) << std::ifstream(dir / "log.txt").rdbuf();
  std::stringstream log;
  log << std::ifstream(dir / "log.txt").rdbuf();
  EXPECT_NE(log.str().find("cannot open a window"), std::string::npos) << log.str();
  EXPECT_TRUE(fs::exists(dir / "demo" / "frames" / "frame_00059.png")) << log.str();
}

}  // namespace
