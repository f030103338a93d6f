// A small CPU drawing surface for analysis pictures (PIV arrows, correlation maps); no GL.
#pragma once
#include <cstdint>

#include "render/image_io.h"
#include "sim/analysis/image.h"

namespace vibrobed::render {

struct Rgb {
  uint8_t r = 0, g = 0, b = 0;
};

// Viridis-like colormap, t clamped to [0, 1].
Rgb colormap(double t);

class Canvas {
 public:
  Canvas(int width, int height, Rgb fill = {});
  explicit Canvas(const sim::GreyImage& background);  // grey image as the background
  int width() const { return image_.width; }
  int height() const { return image_.height; }
  const RgbImage& image() const { return image_; }

  void setPixel(int x, int y, Rgb c);
  // Line between pixel centres (x0, y0) and (x1, y1).
  void drawLine(double x0, double y0, double x1, double y1, Rgb c);
  // Arrow from (x0, y0) to (x1, y1) with a head of headLength px.
  void drawArrow(double x0, double y0, double x1, double y1, Rgb c, double headLength = 3);
  void drawCross(double x, double y, int halfSize, Rgb c);
  // Float image colormapped over [lo, hi], drawn with its top-left at (x0, y0), scaled by an
  // integer zoom factor.
  void drawField(const sim::FloatImage& field, int x0, int y0, float lo, float hi, int zoom = 1);

 private:
  RgbImage image_;
};

}  // namespace vibrobed::render
