// On-screen OpenGL 3.3 core context through a GLFW window (the GUI).
#include "render/gl.h"  // first: GL prototypes before anything else includes <GL/gl.h>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <stdexcept>

#include "render/gl_context.h"

namespace vibrobed::render {

GlfwWindow::GlfwWindow(int width, int height, const std::string& title, bool visible) {
  keepFreedHeapMapped();
  glfwSetErrorCallback(nullptr);
  if (!glfwInit()) {
    const char* description = nullptr;
    glfwGetError(&description);
    throw std::runtime_error(std::string("no display: GLFW cannot initialise (") +
                             (description ? description : "unknown error") + ")");
  }
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
  glfwWindowHint(GLFW_VISIBLE, visible ? GLFW_TRUE : GLFW_FALSE);
  window_ = glfwCreateWindow(width, height, title.c_str(), nullptr, nullptr);
  if (!window_) {
    const char* description = nullptr;
    glfwGetError(&description);
    glfwTerminate();
    throw std::runtime_error(std::string("GLFW cannot open a 3.3 core window (") +
                             (description ? description : "unknown error") + ")");
  }
  makeCurrent();
}

GlfwWindow::~GlfwWindow() {
  if (window_) glfwDestroyWindow(window_);
  glfwTerminate();
}

void GlfwWindow::makeCurrent() {
  glfwMakeContextCurrent(window_);
  const char* missing = loadGl(reinterpret_cast<GlProcLoader>(&glfwGetProcAddress));
  if (*missing) throw std::runtime_error(std::string("GLFW: missing GL function ") + missing);
}

void GlfwWindow::framebufferSize(int& width, int& height) const { glfwGetFramebufferSize(window_, &width, &height); }

RgbaImage GlfwWindow::read() const {
  int w = 0, h = 0;
  framebufferSize(w, h);
  glReadBuffer(GL_BACK);
  return readFramebuffer(w, h);
}

}  // namespace vibrobed::render
