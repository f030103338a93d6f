// app/phase_diagram.cpp: every outcome of a sweep point gets its own symbol in the plot area (the
// thesis fig. 4.1 symbols for the classes, a grey ring for a point the guard refused, a red cross for
// an unstable run, a grey cross for the rest).
#include "app/phase_diagram.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <map>
#include <string>
#include <tuple>

#include <unistd.h>

#include <stb/stb_image.h>

namespace {

namespace fs = std::filesystem;
using vibrobed::app::DiagramPoint;
using Colour = std::tuple<int, int, int>;

// pixels of each colour in the plot area of the diagram (app/phase_diagram.cpp: x 70-560, y 40-420)
std::map<Colour, long> plotColours(const std::vector<DiagramPoint>& points) {
  const fs::path png = fs::temp_directory_path() / ("vibrobed_phase_diagram_" + std::to_string(::getpid()) + ".png");
  vibrobed::app::writePhaseDiagram(png.string(), points, "test");
  int w = 0, h = 0, n = 0;
  unsigned char* pixels = stbi_load(png.c_str(), &w, &h, &n, 3);
  std::map<Colour, long> count;
  if (!pixels) return count;
  for (int y = 41; y < 420; ++y)
    for (int x = 71; x < 560; ++x) {
      const unsigned char* p = pixels + (size_t(y) * w + x) * 3;
      ++count[{p[0], p[1], p[2]}];
    }
  stbi_image_free(pixels);
  fs::remove(png);
  return count;
}

TEST(PhaseDiagram, EachOutcomeHasItsSymbol) {
  const Colour orange{214, 120, 30}, blue{40, 90, 200}, brown{120, 60, 20}, asterisk{60, 60, 60}, red{210, 30, 30},
      grey{150, 150, 150};
  const std::map<Colour, long> none = plotColours({{25, 6, "top"}});
  const std::map<Colour, long> all = plotColours({{25, 6, "top"},
                                                  {50, 6, "middle"},
                                                  {75, 6, "bottom"},
                                                  {100, 6, "mixed"},
                                                  {25, 10, "refused"},
                                                  {50, 10, "unstable"},
                                                  {75, 10, "failed"}});
  auto at = [](const std::map<Colour, long>& m, const Colour& c) { return m.count(c) ? m.at(c) : 0L; };
  for (const auto& [name, c] : std::map<std::string, Colour>{
           {"top", orange}, {"middle", blue}, {"bottom", brown}, {"mixed", asterisk}, {"unstable", red}, {"refused and failed", grey}})
    std::printf("%s: %ld px (with only the top point: %ld)\n", name.c_str(), at(all, c), at(none, c));
  for (const Colour& c : {blue, brown, asterisk, red, grey}) {
    EXPECT_GT(at(all, c), 20);
    EXPECT_EQ(at(none, c), 0);
  }
  EXPECT_GT(at(none, orange), 20);
  // the refused ring and the grey cross: both grey, so more grey than the ring alone draws
  const long ringOnly = at(plotColours({{25, 6, "top"}, {25, 10, "refused"}}), grey);
  EXPECT_GT(at(all, grey), ringOnly + 20);
  EXPECT_GT(ringOnly, 20);
}

}  // namespace
