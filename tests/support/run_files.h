// Reading what `vibrobed run` wrote, for the app tests: numbers and strings of summary.json, and a
// column of stats.csv with its times.
#pragma once
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

namespace vibrobed::test {

// "key": NUMBER in a JSON text; NaN when absent
inline double jsonNumber(const std::string& json, const std::string& key) {
  std::smatch m;
  if (!std::regex_search(json, m, std::regex("\"" + key + "\": (-?[0-9.eE+-]+)"))) return NAN;
  return std::stod(m[1]);
}

// "key": "TEXT" in a JSON text; "" when absent
inline std::string jsonText(const std::string& json, const std::string& key) {
  std::smatch m;
  return std::regex_search(json, m, std::regex("\"" + key + "\": \"([^\"]*)\"")) ? m[1].str() : "";
}

// column `name` of DIR/stats.csv with its times (empty when the column is not there)
struct Series {
  std::vector<double> t, v;
};
inline Series statsColumn(const std::filesystem::path& dir, const std::string& name) {
  std::ifstream in(dir / "stats.csv");
  std::string line;
  std::getline(in, line);
  std::stringstream hs(line);
  int col = -1, k = 0;
  for (std::string h; std::getline(hs, h, ','); ++k)
    if (h == name) col = k;
  Series s;
  if (col < 0) return s;
  while (std::getline(in, line)) {
    std::stringstream ls(line);
    std::vector<double> row;
    for (std::string x; std::getline(ls, x, ',');) row.push_back(std::atof(x.c_str()));
    if (col < int(row.size())) s.t.push_back(row[0]), s.v.push_back(row[col]);
  }
  return s;
}

// mean of the series over t0 <= t <= t1; NaN when no row is there
inline double meanOver(const Series& s, double t0, double t1) {
  double sum = 0;
  int n = 0;
  for (size_t i = 0; i < s.t.size(); ++i)
    if (s.t[i] >= t0 - 1e-9 && s.t[i] <= t1 + 1e-9) sum += s.v[i], ++n;
  return n ? sum / n : NAN;
}

}  // namespace vibrobed::test
