// Box edges (lines), the plate (opaque triangles) and extra planes (translucent triangles).
#include "render/passes.h"

namespace vibrobed::render {

WallPass::WallPass() : program_(buildProgram("wall")) {
  glGenVertexArrays(1, &vao_);
  glBindVertexArray(vao_);
  glGenBuffers(1, &position_);
  glGenBuffers(1, &color_);
  glBindBuffer(GL_ARRAY_BUFFER, position_);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 0, nullptr);
  glBindBuffer(GL_ARRAY_BUFFER, color_);
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 4, GL_FLOAT, GL_FALSE, 0, nullptr);
  glBindVertexArray(0);
}

WallPass::~WallPass() {
  glDeleteBuffers(1, &position_);
  glDeleteBuffers(1, &color_);
  glDeleteVertexArrays(1, &vao_);
  glDeleteProgram(program_);
}

void WallPass::drawArrays(const std::vector<float>& xyz, const std::vector<float>& rgba, GLenum mode,
                          const CameraMatrices& m) {
  if (xyz.empty()) return;
  glUseProgram(program_);
  glUniformMatrix4fv(glGetUniformLocation(program_, "u_viewProjection"), 1, GL_FALSE, m.viewProjection.data());
  glBindVertexArray(vao_);
  upload(position_, xyz);
  upload(color_, rgba);
  glDrawArrays(mode, 0, GLsizei(xyz.size() / 3));
  glBindVertexArray(0);
}

// triangles whose three vertices are opaque (or not), gathered into the scratch arrays
static void split(const DrawList& list, bool opaque, std::vector<float>& xyz, std::vector<float>& rgba) {
  xyz.clear();
  rgba.clear();
  const size_t triangles = list.wallTriangles.size() / 9;
  for (size_t t = 0; t < triangles; ++t) {
    const bool isOpaque = list.wallTriangleColors[t * 12 + 3] >= 1.0f;
    if (isOpaque != opaque) continue;
    xyz.insert(xyz.end(), list.wallTriangles.begin() + t * 9, list.wallTriangles.begin() + t * 9 + 9);
    rgba.insert(rgba.end(), list.wallTriangleColors.begin() + t * 12, list.wallTriangleColors.begin() + t * 12 + 12);
  }
}

void WallPass::drawOpaque(const DrawList& list, const CameraMatrices& m) {
  drawArrays(list.lines, list.lineColors, GL_LINES, m);
  split(list, true, xyz_, rgba_);
  drawArrays(xyz_, rgba_, GL_TRIANGLES, m);
}

void WallPass::drawTransparent(const DrawList& list, const CameraMatrices& m) {
  split(list, false, xyz_, rgba_);
  drawArrays(xyz_, rgba_, GL_TRIANGLES, m);
}

}  // namespace vibrobed::render
