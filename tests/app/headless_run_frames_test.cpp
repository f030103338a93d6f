// Tests the frame options of `vibrobed run` (app/headless_run.cpp + app/frame_output.cpp): a
// 60-frame movie of the default scene, checked with ffprobe, and a clear error without ffmpeg.
#include <gtest/gtest.h>

#include "support/temp_folders.h"
#include <unistd.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

using vibrobed::test::tempFolders;

std::string shell(const std::string& command) {
  std::array<char, 256> buffer{};
  std::string out;
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(popen(command.c_str(), "r"), pclose);
  while (pipe && fgets(buffer.data(), buffer.size(), pipe.get())) out += buffer.data();
  return out;
}

fs::path freshDir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("vibrobed_run_frames_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  tempFolders().paths.push_back(dir);
  return dir;
}

TEST(HeadlessRunFramesTest, SixtyFrameMovieOfTheDefaultScene) {
  if (std::system("command -v ffmpeg > /dev/null && command -v ffprobe > /dev/null") != 0)
    GTEST_FAIL() << "ffmpeg is not installed (test.sh installs it)";
  const fs::path dir = freshDir("movie");
  const std::string command = std::string(VIBROBED_BINARY) + " run default --set packing.settle_time=0 --time 0.01 " +
                              "--threads 1 --quiet --frames 60 --size 320x240 --out '" + dir.string() +
                              "' --movie '" + (dir / "default.mp4").string() + "' > '" + (dir / "log.txt").string() +
                              "' 2>&1";
  ASSERT_EQ(std::system(command.c_str()), 0) << std::ifstream(dir / "log.txt").rdbuf();
  EXPECT_EQ(shell("ffprobe -v error -count_frames -select_streams v:0 -show_entries "
                  "stream=nb_read_frames,width,height -of csv=p=0 '" + (dir / "default.mp4").string() + "'"),
            "320,240,60\n");
  EXPECT_TRUE(fs::exists(dir / "frames" / "frame_00000.png"));
  EXPECT_TRUE(fs::exists(dir / "frames" / "frame_00059.png"));
  EXPECT_FALSE(fs::exists(dir / "frames" / "frame_00060.png"));
}

TEST(HeadlessRunFramesTest, MissingFfmpegIsAClearErrorAndKeepsTheFrames) {
  const fs::path dir = freshDir("noffmpeg");
  // a PATH without ffmpeg (nor anything else but a shell)
  const fs::path bin = dir / "bin";
  fs::create_directories(bin);
  fs::create_symlink("/bin/sh", bin / "sh");
  const std::string command = "PATH='" + bin.string() + "' " + std::string(VIBROBED_BINARY) +
                              " run default --set packing.settle_time=0 --time 0.002 --threads 1 --quiet --frames 3 " +
                              "--size 64x64 --out '" + dir.string() + "' --movie '" + (dir / "x.mp4").string() +
                              "' > '" + (dir / "log.txt").string() + "' 2>&1";
  EXPECT_NE(std::system(command.c_str()), 0);
  std::stringstream log;
  log << std::ifstream(dir / "log.txt").rdbuf();
  EXPECT_NE(log.str().find("ffmpeg is not installed"), std::string::npos) << log.str();
  EXPECT_TRUE(fs::exists(dir / "frames" / "frame_00002.png")) << log.str();
  EXPECT_FALSE(fs::exists(dir / "x.mp4"));
}

TEST(HeadlessRunFramesTest, BadSizeIsRejected) {
  const std::string out = shell(std::string(VIBROBED_BINARY) + " run default --size 12by3 2>&1");
  EXPECT_NE(out.find("expected WxH"), std::string::npos) << out;
}

}  // namespace
