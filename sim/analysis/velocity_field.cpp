// Velocity-field statistics (thesis table 3.1, eq. 5.2) and their CSV files.
#include "sim/analysis/velocity_field.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <stdexcept>

namespace vibrobed::sim {
namespace {

double quantile(const std::vector<double>& sorted, double q) {
  if (sorted.empty()) return 0;
  const double pos = q * (sorted.size() - 1);
  const size_t lo = size_t(std::floor(pos)), hi = std::min(lo + 1, sorted.size() - 1);
  return sorted[lo] + (pos - lo) * (sorted[hi] - sorted[lo]);
}

void commit(std::ofstream& out, const std::string& path) {
  out.close();
  if (!out || std::rename((path + ".tmp").c_str(), path.c_str()) != 0)
    throw std::runtime_error("cannot write '" + path + "'");
}

}  // namespace

CumulativeHistogram cumulativeHistogram(const std::vector<double>& values, int bins,
                                        const std::vector<uint8_t>* valid) {
  std::vector<double> v;
  for (size_t k = 0; k < values.size(); ++k)
    if ((!valid || (*valid)[k]) && std::isfinite(values[k])) v.push_back(values[k]);
  std::sort(v.begin(), v.end());
  CumulativeHistogram h;
  h.count = int(v.size());
  if (v.empty() || bins < 1) return h;
  h.p10 = quantile(v, 0.1);
  h.p90 = quantile(v, 0.9);
  const double lo = v.front(), hi = v.back(), width = hi > lo ? (hi - lo) / bins : 1.0;
  size_t taken = 0;
  for (int b = 1; b <= bins; ++b) {
    const double upper = b == bins ? hi : lo + b * width;
    while (taken < v.size() && v[taken] <= upper) ++taken;
    h.upper.push_back(upper);
    h.fraction.push_back(double(taken) / v.size());
  }
  return h;
}

double spatialRms(const std::vector<double>& vx, const std::vector<double>& vy,
                  const std::vector<uint8_t>* valid) {
  double sum = 0;
  int n = 0;
  for (size_t k = 0; k < vx.size(); ++k) {
    if (valid && !(*valid)[k]) continue;
    sum += vx[k] * vx[k] + vy[k] * vy[k];
    ++n;
  }
  return n ? std::sqrt(sum / n) : 0.0;
}

void writeFieldCsv(const std::string& path, const std::vector<double>& x,
                   const std::vector<double>& y, const std::vector<double>& vx,
                   const std::vector<double>& vy, const std::vector<uint8_t>& valid) {
  std::ofstream out(path + ".tmp");
  out << "x,y,vx,vy,valid\n";
  char line[160];
  for (size_t k = 0; k < x.size(); ++k) {
    std::snprintf(line, sizeof line, "%.6g,%.6g,%.6g,%.6g,%d\n", x[k], y[k], vx[k], vy[k],
                  int(valid[k]));
    out << line;
  }
  commit(out, path);
}

void writeHistogramCsv(const std::string& path, const CumulativeHistogram& h) {
  std::ofstream out(path + ".tmp");
  out << "upper,fraction\n";
  char line[96];
  for (size_t b = 0; b < h.upper.size(); ++b) {
    std::snprintf(line, sizeof line, "%.6g,%.6g\n", h.upper[b], h.fraction[b]);
    out << line;
  }
  std::snprintf(line, sizeof line, "# p10=%.6g p90=%.6g count=%d\n", h.p10, h.p90, h.count);
  out << line;
  commit(out, path);
}

}  // namespace vibrobed::sim
