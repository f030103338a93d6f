// Renderer::draw(DrawList, Camera): the GL calls, the same under a GLFW window and OSMesa.
// Create it with a context current (GL 3.3 core, functions loaded by the context class).
#pragma once
#include <array>
#include <memory>

#include "render/camera.h"
#include "render/draw_list.h"

namespace vibrobed::render {

class ParticlePass;
class WallPass;
class GasVectorPass;
class FieldPass;

struct RenderStyle {
  std::array<float, 3> background{0.96f, 0.96f, 0.95f};
  bool legendBar = true;       // a colour bar at the right edge (no text; the GUI labels it)
  float arrowWidth = 0;        // arrow half-width [m]; 0 = 1/90 of the box width
};

class Renderer {
 public:
  Renderer();  // compiles the shaders; throws std::runtime_error with the compiler log
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // Clears the bound framebuffer and draws into the viewport (x, y, width, height), GL's origin
  // at the lower left.
  void draw(const DrawList& list, const Camera& camera, int width, int height, int x = 0, int y = 0);
  CameraMatrices lastMatrices() const { return matrices_; }
  RenderStyle style;

 private:
  std::unique_ptr<ParticlePass> particles_;
  std::unique_ptr<WallPass> walls_;
  std::unique_ptr<GasVectorPass> arrows_;
  std::unique_ptr<FieldPass> field_;
  CameraMatrices matrices_;
};

}  // namespace vibrobed::render
