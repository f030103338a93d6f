// Plain row-major images for the analysis code (PIV on camera or rendered frames, chapter 3 §3.2).
// (0,0) is the top-left pixel, x runs right and y down; no GL or file I/O here.
#pragma once
#include <cstddef>
#include <cstdint>
#include <vector>

namespace vibrobed::sim {

// 8-bit grey image, one byte per pixel.
struct GreyImage {
  int width = 0, height = 0;
  std::vector<uint8_t> pixels;  // [grey 0..255] (width * height) row-major

  GreyImage() = default;
  GreyImage(int w, int h, uint8_t fill = 0) : width(w), height(h), pixels(size_t(w) * h, fill) {}
  uint8_t& at(int x, int y) { return pixels[size_t(y) * width + x]; }
  uint8_t at(int x, int y) const { return pixels[size_t(y) * width + x]; }
};

// Float image (intensities, correlation planes).
struct FloatImage {
  int width = 0, height = 0;
  std::vector<float> pixels;  // (width * height) row-major

  FloatImage() = default;
  FloatImage(int w, int h, float fill = 0) : width(w), height(h), pixels(size_t(w) * h, fill) {}
  float& at(int x, int y) { return pixels[size_t(y) * width + x]; }
  float at(int x, int y) const { return pixels[size_t(y) * width + x]; }
};

}  // namespace vibrobed::sim
