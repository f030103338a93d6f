// `vibrobed verify` through the built binary (app/verify.cpp): the verdict lines and CSV files of a
// fast case in both frames, and the lab-frame refusal of P3.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <sys/wait.h>
#include <unistd.h>

#include "support/temp_folders.h"

namespace {

namespace fs = std::filesystem;

struct Result {
  int exitCode;
  std::string output;
};

Result runVerify(const std::string& args) {
  const std::string log = (fs::temp_directory_path() / ("vibrobed_verify_test_" + std::to_string(::getpid()) + ".log")).string();
  const int status = std::system((std::string(VIBROBED_BINARY) + " verify " + args + " > " + log + " 2>&1").c_str());
  std::ifstream in(log);
  std::stringstream ss;
  ss << in.rdbuf();
  fs::remove(log);
  return {WEXITSTATUS(status), ss.str()};
}

TEST(VerifyCommand, LabFrameSameFormatAsTheBoxFrame) {
  const fs::path dir = fs::temp_directory_path() / ("vibrobed_verify_" + std::to_string(::getpid()));
  vibrobed::test::tempFolders().paths.push_back(dir);
  const Result box = runVerify("P4 --out " + (dir / "box").string());
  const Result lab = runVerify("P4 --frame lab --out " + (dir / "lab").string());
  EXPECT_EQ(box.exitCode, 0) << box.output;
  EXPECT_EQ(lab.exitCode, 0) << lab.output;
  EXPECT_EQ(lab.output.rfind("P4 PASS measured=", 0), 0u) << lab.output;
  EXPECT_TRUE(fs::exists(dir / "lab" / "P4.csv"));
  // G2 in the lab frame: the verdict line and its CSV
  const Result g2 = runVerify("G2 --frame lab --out " + (dir / "lab").string());
  EXPECT_EQ(g2.exitCode, 0) << g2.output;
  EXPECT_NE(g2.output.find("G2 PASS measured=max|u|="), std::string::npos) << g2.output;
  EXPECT_TRUE(fs::exists(dir / "lab" / "G2.csv"));
}

TEST(VerifyCommand, LabFrameP3IsRefused) {
  const Result r = runVerify("P3 --frame lab --out " + (fs::temp_directory_path() / "vibrobed_verify_p3").string());
  EXPECT_EQ(r.exitCode, 2);
  EXPECT_NE(r.output.find("P3 has no lab-frame version"), std::string::npos) << r.output;
  const Result bad = runVerify("G1 --frame moving");
  EXPECT_NE(bad.exitCode, 0);
}

}  // namespace
