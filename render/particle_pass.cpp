// Particles as sphere impostors (shaders/particle.*). Orthographic views draw one point sprite
// per particle (a third cheaper than quads on llvmpipe: no triangle setup); perspective views,
// and particles larger than the largest point, draw an instanced quad.
#include <algorithm>

#include "render/passes.h"

namespace vibrobed::render {

ParticlePass::ParticlePass() : program_(buildProgram("particle")) {
  GLuint buffers[4];
  glGenBuffers(4, buffers);
  corners_ = buffers[0], center_ = buffers[1], radius_ = buffers[2], color_ = buffers[3];
  upload(corners_, {-1, -1, 1, -1, -1, 1, 1, 1});
  GLuint arrays[2];
  glGenVertexArrays(2, arrays);
  vao_ = arrays[0], pointVao_ = arrays[1];
  // the same per-particle buffers, per instance (quads) or per vertex (points)
  for (GLuint vao : {vao_, pointVao_}) {
    glBindVertexArray(vao);
    if (vao == vao_) {
      glBindBuffer(GL_ARRAY_BUFFER, corners_);
      glEnableVertexAttribArray(0);
      glVertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, 0, nullptr);
    }
    const GLuint perParticle[3] = {center_, radius_, color_};
    const int components[3] = {3, 1, 3};
    for (int a = 0; a < 3; ++a) {
      glBindBuffer(GL_ARRAY_BUFFER, perParticle[a]);
      glEnableVertexAttribArray(a + 1);
      glVertexAttribPointer(a + 1, components[a], GL_FLOAT, GL_FALSE, 0, nullptr);
      glVertexAttribDivisor(a + 1, vao == vao_ ? 1 : 0);
    }
  }
  glBindVertexArray(0);
  GLfloat range[2] = {1, 1};
  glGetFloatv(GL_POINT_SIZE_RANGE, range);
  maxPointSize_ = range[1];
}

ParticlePass::~ParticlePass() {
  const GLuint buffers[4] = {corners_, center_, radius_, color_};
  glDeleteBuffers(4, buffers);
  const GLuint arrays[2] = {vao_, pointVao_};
  glDeleteVertexArrays(2, arrays);
  glDeleteProgram(program_);
}

void ParticlePass::draw(const DrawList& list, const CameraMatrices& m, int viewportHeight) {
  if (list.particles() == 0) return;
  const float pixelScale = 0.5f * m.projection[5] * float(viewportHeight);
  const float maxRadius = *std::max_element(list.radius.begin(), list.radius.end());
  const bool points = m.orthographic && 2 * maxRadius * pixelScale <= maxPointSize_;
  glUseProgram(program_);
  glUniformMatrix4fv(glGetUniformLocation(program_, "u_view"), 1, GL_FALSE, m.view.data());
  glUniformMatrix4fv(glGetUniformLocation(program_, "u_projection"), 1, GL_FALSE, m.projection.data());
  glUniform1i(glGetUniformLocation(program_, "u_orthographic"), m.orthographic ? 1 : 0);
  glUniform1i(glGetUniformLocation(program_, "u_points"), points ? 1 : 0);
  glUniform1f(glGetUniformLocation(program_, "u_pixelScale"), pixelScale);
  glUniform3f(glGetUniformLocation(program_, "u_lightDirection"), -0.371f, 0.557f, 0.743f);
  glUniform3f(glGetUniformLocation(program_, "u_halfway"), -0.198f, 0.298f, 0.934f);  // normalize(light + z)
  upload(center_, list.center);
  upload(radius_, list.radius);
  upload(color_, list.color);
  if (points) {
    glEnable(GL_PROGRAM_POINT_SIZE);
    glBindVertexArray(pointVao_);
    glDrawArrays(GL_POINTS, 0, GLsizei(list.particles()));
    glDisable(GL_PROGRAM_POINT_SIZE);
  } else {
    glBindVertexArray(vao_);
    glDrawArraysInstanced(GL_TRIANGLE_STRIP, 0, 4, GLsizei(list.particles()));
  }
  glBindVertexArray(0);
}

}  // namespace vibrobed::render
