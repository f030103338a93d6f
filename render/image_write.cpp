// PNG output with stb_image_write (implementation provided by libstb): temp file, then rename.
#include "render/image_write.h"

#include <stb/stb_image_write.h>

#include <cstdio>
#include <stdexcept>

namespace vibrobed::render {

void writePng(const std::string& path, const RgbaImage& image) {
  const std::string temporary = path + ".tmp.png";
  if (!stbi_write_png(temporary.c_str(), image.width, image.height, 4, image.pixels.data(), image.width * 4))
    throw std::runtime_error("cannot write PNG " + path);
  if (std::rename(temporary.c_str(), path.c_str()) != 0) {
    std::remove(temporary.c_str());
    throw std::runtime_error("cannot rename " + temporary + " to " + path);
  }
}

}  // namespace vibrobed::render
