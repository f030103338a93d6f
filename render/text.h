// Text labels on a Canvas (axis labels, legends of analysis pictures) with stb_easy_font's
// built-in quad font; no GL.
#pragma once
#include <string>

#include "render/canvas.h"

namespace vibrobed::render {

// Draws ASCII text with its top-left corner at (x, y), each font unit `scale` pixels
// (glyphs are about 7 x 8 units). Returns the width drawn [px].
int drawText(Canvas& canvas, double x, double y, const std::string& text, Rgb color, int scale = 1);
int textWidth(const std::string& text, int scale = 1);   // [px]
constexpr int kTextHeight = 8;                           // font units per line

}  // namespace vibrobed::render
