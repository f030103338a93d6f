// Statistics of velocity fields (thesis §3.4.2 and §5.6.2): cumulative histograms with the 10 % /
// 90 % bounds (table 3.1), the spatial RMS of a time-averaged field (eq. 5.2), CSV output.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

namespace vibrobed::sim {

// Empirical cumulative distribution of one velocity component.
struct CumulativeHistogram {
  std::vector<double> upper;     // upper edge of each bin, same unit as the values
  std::vector<double> fraction;  // fraction of values <= upper, in [0, 1]
  double p10 = 0, p90 = 0;       // values below which 10 % and 90 % of the vectors lie
  int count = 0;
};

// Cumulative histogram over `bins` equal bins spanning the data (valid entries only when valid
// is given); p10/p90 interpolate linearly between sorted values.
CumulativeHistogram cumulativeHistogram(const std::vector<double>& values, int bins,
                                        const std::vector<uint8_t>* valid = nullptr);

// sqrt(sum(v_i . v_i) / N) over the (valid) vectors of a time-averaged field, eq. 5.2.
double spatialRms(const std::vector<double>& vx, const std::vector<double>& vy,
                  const std::vector<uint8_t>* valid = nullptr);

// "x,y,vx,vy,valid" rows; written to path + ".tmp" and renamed. Throws std::runtime_error.
void writeFieldCsv(const std::string& path, const std::vector<double>& x,
                   const std::vector<double>& y, const std::vector<double>& vx,
                   const std::vector<double>& vy, const std::vector<uint8_t>& valid);
// "upper,fraction" rows followed by comment lines with p10 and p90.
void writeHistogramCsv(const std::string& path, const CumulativeHistogram& h);

}  // namespace vibrobed::sim
