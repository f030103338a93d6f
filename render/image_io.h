// PNG reading and atomic writing (stb_image / stb_image_write) for camera images and analysis
// output (PIV vectors and correlation maps, thesis chapter 3 §3.2).
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "sim/analysis/image.h"

namespace vibrobed::render {

// 8-bit RGB image, 3 bytes per pixel, row-major, (0,0) top-left.
struct RgbImage {
  int width = 0, height = 0;
  std::vector<uint8_t> pixels;  // (3 * width * height)

  RgbImage() = default;
  RgbImage(int w, int h) : width(w), height(h), pixels(size_t(3) * w * h, 0) {}
};

// Reads any PNG (or other stb-supported format) as 8-bit grey; throws std::runtime_error with
// the path and reason when the file is missing or unreadable.
sim::GreyImage readGreyImage(const std::string& path);
// Write to path + ".tmp" and rename, so readers never see half a file; throw on failure.
void writeGreyPng(const std::string& path, const sim::GreyImage& image);
void writeRgbPng(const std::string& path, const RgbImage& image);

}  // namespace vibrobed::render
