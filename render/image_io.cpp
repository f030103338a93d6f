// PNG reading and atomic writing through Debian's libstb (implementations live in the library).
#include "render/image_io.h"

#include <stb/stb_image.h>
#include <stb/stb_image_write.h>

#include <cstdio>
#include <stdexcept>

namespace vibrobed::render {
namespace {

void writeAtomically(const std::string& path, int w, int h, int channels, const uint8_t* data) {
  if (w <= 0 || h <= 0) throw std::runtime_error("cannot write empty image '" + path + "'");
  const std::string tmp = path + ".tmp";
  if (!stbi_write_png(tmp.c_str(), w, h, channels, data, w * channels)) {
    std::remove(tmp.c_str());
    throw std::runtime_error("cannot write PNG '" + path + "'");
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw std::runtime_error("cannot rename '" + tmp + "' to '" + path + "'");
  }
}

}  // namespace

sim::GreyImage readGreyImage(const std::string& path) {
  int w = 0, h = 0, channels = 0;
  uint8_t* data = stbi_load(path.c_str(), &w, &h, &channels, 1);
  if (!data) {
    const char* reason = stbi_failure_reason();
    throw std::runtime_error("cannot read image '" + path + "': " + (reason ? reason : "unknown"));
  }
  sim::GreyImage image(w, h);
  std::copy(data, data + size_t(w) * h, image.pixels.begin());
  stbi_image_free(data);
  return image;
}

void writeGreyPng(const std::string& path, const sim::GreyImage& image) {
  writeAtomically(path, image.width, image.height, 1, image.pixels.data());
}

void writeRgbPng(const std::string& path, const RgbImage& image) {
  writeAtomically(path, image.width, image.height, 3, image.pixels.data());
}

}  // namespace vibrobed::render
