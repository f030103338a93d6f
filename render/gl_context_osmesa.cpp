// Off-screen OpenGL 3.3 core context through OSMesa (Mesa llvmpipe): headless frames and tests.
#include "render/gl.h"  // first: GL prototypes before osmesa.h pulls in <GL/gl.h>

#include <GL/osmesa.h>

#include <stdexcept>

#include "render/gl_context.h"

namespace vibrobed::render {

OsmesaContext::OsmesaContext(int width, int height) : width_(width), height_(height) {
  keepFreedHeapMapped();
  const int attributes[] = {OSMESA_FORMAT, OSMESA_RGBA, OSMESA_DEPTH_BITS, 24, OSMESA_STENCIL_BITS, 0,
                            OSMESA_ACCUM_BITS, 0, OSMESA_PROFILE, OSMESA_CORE_PROFILE,
                            OSMESA_CONTEXT_MAJOR_VERSION, 3, OSMESA_CONTEXT_MINOR_VERSION, 3, 0};
  context_ = OSMesaCreateContextAttribs(attributes, nullptr);
  if (!context_) throw std::runtime_error("OSMesa: cannot create an OpenGL 3.3 core context");
  buffer_.resize(size_t(width) * height * 4);
  makeCurrent();
}

OsmesaContext::~OsmesaContext() {
  if (context_) OSMesaDestroyContext(context_);
}

void OsmesaContext::makeCurrent() {
  if (!OSMesaMakeCurrent(context_, buffer_.data(), GL_UNSIGNED_BYTE, width_, height_))
    throw std::runtime_error("OSMesa: cannot make the context current");
  const char* missing = loadGl(reinterpret_cast<GlProcLoader>(&OSMesaGetProcAddress));
  if (*missing) throw std::runtime_error(std::string("OSMesa: missing GL function ") + missing);
}

void OsmesaContext::resize(int width, int height) {
  if (width == width_ && height == height_) return;
  width_ = width;
  height_ = height;
  buffer_.assign(size_t(width) * height * 4, 0);
  makeCurrent();
}

RgbaImage OsmesaContext::read() const {
  glFinish();
  RgbaImage image{width_, height_, std::vector<std::uint8_t>(buffer_.size())};
  const size_t row = size_t(width_) * 4;
  for (int y = 0; y < height_; ++y)  // OSMesa rows are bottom-up
    std::copy(buffer_.begin() + (height_ - 1 - y) * row, buffer_.begin() + (height_ - y) * row,
              image.pixels.begin() + y * row);
  return image;
}

RgbaImage readFramebuffer(int width, int height) {
  RgbaImage image{width, height, std::vector<std::uint8_t>(size_t(width) * height * 4)};
  std::vector<std::uint8_t> raw(image.pixels.size());
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, width, height, GL_RGBA, GL_UNSIGNED_BYTE, raw.data());
  const size_t row = size_t(width) * 4;
  for (int y = 0; y < height; ++y)
    std::copy(raw.begin() + (height - 1 - y) * row, raw.begin() + (height - y) * row,
              image.pixels.begin() + y * row);
  return image;
}

}  // namespace vibrobed::render
