// A plain RGBA8 image and its PNG writer (stb_image_write), written atomically.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

namespace vibrobed::render {

struct RgbaImage {
  int width = 0, height = 0;
  std::vector<std::uint8_t> pixels;  // RGBA8, top row first (width * height * 4)
  const std::uint8_t* at(int x, int y) const { return &pixels[(size_t(y) * width + x) * 4]; }
};

// Writes a PNG through a temporary file and a rename; throws std::runtime_error on failure.
void writePng(const std::string& path, const RgbaImage& image);

}  // namespace vibrobed::render
