// Canvas text: stb_easy_font turns a string into axis-aligned quads, filled here pixel by pixel.
#include "render/text.h"

#include <cmath>
#include <vector>

#include <stb/stb_easy_font.h>

namespace vibrobed::render {

namespace {

struct FontVertex {
  float x, y, z;
  unsigned char color[4];
};

}  // namespace

int textWidth(const std::string& text, int scale) {
  std::string copy = text;
  return stb_easy_font_width(copy.data()) * scale;
}

int drawText(Canvas& canvas, double x, double y, const std::string& text, Rgb color, int scale) {
  std::string copy = text;
  std::vector<FontVertex> quads(4 * (copy.size() * 12 + 8));  // at most a dozen quads per glyph
  const int n = stb_easy_font_print(0, 0, copy.data(), nullptr, quads.data(), int(quads.size() * sizeof(FontVertex)));
  for (int q = 0; q < n; ++q) {
    const FontVertex* v = &quads[4 * q];
    const int x0 = int(std::lround(x + v[0].x * scale)), x1 = int(std::lround(x + v[2].x * scale));
    const int y0 = int(std::lround(y + v[0].y * scale)), y1 = int(std::lround(y + v[2].y * scale));
    for (int py = std::min(y0, y1); py < std::max(y0, y1); ++py)
      for (int px = std::min(x0, x1); px < std::max(x0, x1); ++px) canvas.setPixel(px, py, color);
  }
  return textWidth(text, scale);
}

}  // namespace vibrobed::render
