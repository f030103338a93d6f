// The renderer's passes (one GL program and its buffers each) and the shader helper they share.
#pragma once
#include <vector>

#include "render/camera.h"
#include "render/draw_list.h"
#include "render/gl.h"

namespace vibrobed::render {

// Compiles and links shaders/<name>.vert + <name>.frag (embedded); throws with the log.
GLuint buildProgram(const char* name);
// Uploads a float array to a buffer (orphaning the old storage).
void upload(GLuint buffer, const std::vector<float>& data);

class ParticlePass {
 public:
  ParticlePass();
  ~ParticlePass();
  void draw(const DrawList& list, const CameraMatrices& m, int viewportHeight);

 private:
  GLuint program_ = 0, vao_ = 0, pointVao_ = 0, corners_ = 0, center_ = 0, radius_ = 0, color_ = 0;
  float maxPointSize_ = 1;  // [px] GL_POINT_SIZE_RANGE
};

class WallPass {
 public:
  WallPass();
  ~WallPass();
  void drawOpaque(const DrawList& list, const CameraMatrices& m);       // lines + opaque triangles
  void drawTransparent(const DrawList& list, const CameraMatrices& m);  // alpha < 1 triangles

 private:
  void drawArrays(const std::vector<float>& xyz, const std::vector<float>& rgba, GLenum mode,
                  const CameraMatrices& m);
  GLuint program_ = 0, vao_ = 0, position_ = 0, color_ = 0;
  std::vector<float> xyz_, rgba_;  // scratch for the opaque / transparent split
};

class GasVectorPass {
 public:
  GasVectorPass();
  ~GasVectorPass();
  void draw(const DrawList& list, const CameraMatrices& m, float halfWidth);

 private:
  GLuint program_ = 0, vao_ = 0, shape_ = 0, base_ = 0, vector_ = 0, color_ = 0;
};

class FieldPass {
 public:
  FieldPass();
  ~FieldPass();
  // a texture of width x height RGBA8 texels on the rectangle lower..upper (constant y, or z for screen quads)
  void draw(const std::uint8_t* rgba, int width, int height, const std::array<float, 3>& lower,
            const std::array<float, 3>& upper, float opacity, const Mat4& viewProjection, bool screen);

 private:
  GLuint program_ = 0, vao_ = 0, vertices_ = 0, texture_ = 0;
};

}  // namespace vibrobed::render
