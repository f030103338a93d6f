// The two GL 3.3 core contexts under the one renderer (STYLE.md §7): an off-screen OSMesa
// context for headless frames and tests, and a GLFW window for the GUI.
#pragma once
#include <string>
#include <vector>

#include "render/image_write.h"

struct GLFWwindow;
struct osmesa_context;

namespace vibrobed::render {

// Off-screen OSMesa (llvmpipe) context with its own RGBA8 + depth buffer.
class OsmesaContext {
 public:
  OsmesaContext(int width, int height);  // throws std::runtime_error when OSMesa fails
  ~OsmesaContext();
  OsmesaContext(const OsmesaContext&) = delete;
  OsmesaContext& operator=(const OsmesaContext&) = delete;
  void makeCurrent();         // binds the buffer and reloads the GL function pointers
  void resize(int width, int height);
  int width() const { return width_; }
  int height() const { return height_; }
  RgbaImage read() const;     // the buffer, top row first (after glFinish)

 private:
  osmesa_context* context_ = nullptr;
  std::vector<unsigned char> buffer_;
  int width_ = 0, height_ = 0;
};

// A GLFW window with a 3.3 core context; glfwInit is called (and terminated) here.
class GlfwWindow {
 public:
  // throws std::runtime_error (e.g. "no display") when GLFW cannot open a window
  GlfwWindow(int width, int height, const std::string& title, bool visible = true);
  ~GlfwWindow();
  GlfwWindow(const GlfwWindow&) = delete;
  GlfwWindow& operator=(const GlfwWindow&) = delete;
  void makeCurrent();         // makes the context current and reloads the GL function pointers
  GLFWwindow* handle() const { return window_; }
  void framebufferSize(int& width, int& height) const;
  RgbaImage read() const;     // the back buffer, top row first

 private:
  GLFWwindow* window_ = nullptr;
};

// glibc heap settings that keep freed memory mapped (called by both contexts): llvmpipe's per-draw
// buffers would otherwise be page-faulted in again every frame.
void keepFreedHeapMapped();

// Reads the bound framebuffer's colour (RGBA8), top row first.
RgbaImage readFramebuffer(int width, int height);

}  // namespace vibrobed::render
