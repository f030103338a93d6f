// Tests app/frame_output.cpp: frame times, PNG frames and a 60-frame movie checked with ffprobe.
#include "app/frame_output.h"
#include "app/usage_error.h"

#include <gtest/gtest.h>

#include "support/temp_folders.h"
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace vibrobed::app {
namespace {

namespace fs = std::filesystem;

using vibrobed::test::tempFolders;

struct SmallRun {
  sim::Model model;
  sim::State state;
  SmallRun() {
    model.box.size = {4e-3, 2e-3, 6e-3};
    model.vibration = {0.5e-3, 50, 0};
    model.species.resize(1);
    model.species[0].color = {0.8f, 0.5f, 0.2f};
    model.nSpecies = 1;
    model.planes = {{{0, 0, 1}, 0, "z-"}};
    model.endTime = 0.1;
    state.nParticles = 8;
    for (int i = 0; i < 8; ++i) {
      state.position.push_back({(0.5 + i % 4) * 1e-3, 1e-3, (0.5 + i / 4) * 1e-3});
      state.velocity.push_back({0, 0, 0});
      state.radius.push_back(0.4e-3);
      state.species.push_back(0);
      state.invMass.push_back(1);
    }
  }
  // a stand-in for the run loop: fixed steps, a frame whenever one is due
  void run(FrameOutput& out, double dt) {
    for (state.time = 0; state.time <= model.endTime + 1e-12; state.time += dt) {
      for (auto& p : state.position) p.z += 1e-6;
      if (out.wantsFrameAt(state.time)) out.capture(model, state);
    }
  }
};

std::string tempDir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("vibrobed_frame_test_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  tempFolders().paths.push_back(dir);
  return dir.string();
}

std::string shell(const std::string& command) {
  std::array<char, 256> buffer{};
  std::string out;
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(popen(command.c_str(), "r"), pclose);
  while (pipe && fgets(buffer.data(), buffer.size(), pipe.get())) out += buffer.data();
  return out;
}

TEST(FrameOutputTest, NoFramesAskedMeansNoOutput) {
  SmallRun r;
  const std::string dir = tempDir("none");
  FrameOutput out({}, r.model, 0, dir);
  EXPECT_FALSE(out.enabled());
  EXPECT_FALSE(out.wantsFrameAt(0.05));
  EXPECT_FALSE(fs::exists(fs::path(dir) / "frames"));
  EXPECT_TRUE(out.finish());
}

TEST(FrameOutputTest, MovieWithoutFramesIsAnError) {
  SmallRun r;
  FrameOptions o;
  o.movie = "x.mp4";
  EXPECT_THROW(FrameOutput(o, r.model, 0, tempDir("moviealone")), UsageError);  // exit code 64 (app/main.cpp)
}

TEST(FrameOutputTest, FpsAndPhaseLockedFrameTimes) {
  SmallRun r;
  FrameOptions fps;
  fps.fps = 100;
  fps.width = 64, fps.height = 48;
  FrameOutput a(fps, r.model, 0, tempDir("fps"));
  r.run(a, 1e-4);
  EXPECT_EQ(a.framesWritten(), 11);  // t = 0, 0.01, ..., 0.1
  FrameOptions locked;
  locked.phaseLocked = true;
  locked.phaseDegrees = 90;  // the plate at its top
  locked.width = 64, locked.height = 48;
  FrameOutput b(locked, r.model, 0, tempDir("locked"));
  EXPECT_NEAR(b.nextFrameTime(), 0.005, 1e-12);
  r.run(b, 1e-4);
  EXPECT_EQ(b.framesWritten(), 5);  // five periods of 20 ms in 0.1 s
  EXPECT_TRUE(b.finish());           // the last PNG is written by then
  EXPECT_TRUE(fs::exists(fs::path(b.framesDir()) / "frame_00004.png"));
}

TEST(FrameOutputTest, SixtyFrameMovieHasTheRightCountAndSize) {
  if (!haveFfmpeg()) GTEST_FAIL() << "ffmpeg is not installed (test.sh installs it)";
  SmallRun r;
  const std::string dir = tempDir("movie");
  FrameOptions o;
  o.frames = 60;
  o.width = 320, o.height = 240;
  o.movie = dir + "/movie.mp4";
  FrameOutput out(o, r.model, 0, dir);
  r.run(out, 1e-4);
  ASSERT_EQ(out.framesWritten(), 60);
  ASSERT_TRUE(out.finish());
  const std::string probe = shell("ffprobe -v error -count_frames -select_streams v:0 -show_entries "
                                  "stream=nb_read_frames,width,height -of csv=p=0 '" + o.movie + "'");
  EXPECT_EQ(probe, "320,240,60\n");
  EXPECT_TRUE(fs::exists(fs::path(dir) / "frames" / "frame_00059.png"));  // frames are kept
}

}  // namespace
}  // namespace vibrobed::app
