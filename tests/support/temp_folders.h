// Temporary folders made by a test binary, removed at exit when every test passed (kept for
// diagnosis otherwise).
#pragma once
#include <filesystem>
#include <vector>

#include <gtest/gtest.h>

namespace vibrobed::test {

struct TempFolders {
  std::vector<std::filesystem::path> paths;
  ~TempFolders() {
    if (::testing::UnitTest::GetInstance()->Passed())
      for (const std::filesystem::path& p : paths) std::filesystem::remove_all(p);
  }
};

inline TempFolders& tempFolders() {
  static TempFolders folders;
  return folders;
}

}  // namespace vibrobed::test
