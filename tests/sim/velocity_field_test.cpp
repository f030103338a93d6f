// Tests sim/analysis/velocity_field.cpp: cumulative histogram bounds, spatial RMS (eq. 5.2), CSV.
#include "sim/analysis/velocity_field.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

namespace vibrobed::sim {
namespace {

TEST(VelocityField, CumulativeHistogramBounds) {
  std::vector<double> v;
  for (int k = 0; k <= 100; ++k) v.push_back(k * 0.01);  // 0 .. 1
  std::vector<uint8_t> valid(v.size(), 1);
  v.push_back(50.0);
  valid.push_back(0);  // an outlier that must not count
  const CumulativeHistogram h = cumulativeHistogram(v, 10, &valid);
  EXPECT_EQ(h.count, 101);
  EXPECT_NEAR(h.p10, 0.1, 1e-12);
  EXPECT_NEAR(h.p90, 0.9, 1e-12);
  ASSERT_EQ(h.fraction.size(), 10u);
  EXPECT_DOUBLE_EQ(h.fraction.back(), 1.0);
  EXPECT_NEAR(h.fraction[4], 51.0 / 101, 1e-12);  // values <= 0.5
}

TEST(VelocityField, SpatialRmsOfField) {
  const std::vector<double> vx = {3, 0, 100}, vy = {4, 0, 0};
  const std::vector<uint8_t> valid = {1, 1, 0};
  EXPECT_NEAR(spatialRms(vx, vy, &valid), std::sqrt(25.0 / 2), 1e-12);
}

TEST(VelocityField, CsvFiles) {
  const std::string path =
      (std::filesystem::temp_directory_path() / "vibrobed_velocity_field_test.csv").string();
  writeFieldCsv(path, {1.5}, {2.5}, {0.1}, {-0.2}, {1});
  std::ifstream in(path);
  std::string header, row;
  std::getline(in, header);
  std::getline(in, row);
  EXPECT_EQ(header, "x,y,vx,vy,valid");
  EXPECT_EQ(row, "1.5,2.5,0.1,-0.2,1");
  std::remove(path.c_str());
}

}  // namespace
}  // namespace vibrobed::sim
