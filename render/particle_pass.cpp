// Particles as instanced sphere impostors (shaders/particle.*): one quad, n instances.
#include "render/passes.h"

namespace vibrobed::render {

ParticlePass::ParticlePass() : program_(buildProgram("particle")) {
  glGenVertexArrays(1, &vao_);
  glBindVertexArray(vao_);
  GLuint buffers[4];
  glGenBuffers(4, buffers);
  corners_ = buffers[0], center_ = buffers[1], radius_ = buffers[2], color_ = buffers[3];
  upload(corners_, {-1, -1, 1, -1, -1, 1, 1, 1});
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, 0, nullptr);
  const GLuint instanced[3] = {center_, radius_, color_};
  const int components[3] = {3, 1, 3};
  for (int a = 0; a < 3; ++a) {
    glBindBuffer(GL_ARRAY_BUFFER, instanced[a]);
    glEnableVertexAttribArray(a + 1);
    glVertexAttribPointer(a + 1, components[a], GL_FLOAT, GL_FALSE, 0, nullptr);
    glVertexAttribDivisor(a + 1, 1);
  }
  glBindVertexArray(0);
}

ParticlePass::~ParticlePass() {
  const GLuint buffers[4] = {corners_, center_, radius_, color_};
  glDeleteBuffers(4, buffers);
  glDeleteVertexArrays(1, &vao_);
  glDeleteProgram(program_);
}

void ParticlePass::draw(const DrawList& list, const CameraMatrices& m) {
  if (list.particles() == 0) return;
  glUseProgram(program_);
  glUniformMatrix4fv(glGetUniformLocation(program_, "u_view"), 1, GL_FALSE, m.view.data());
  glUniformMatrix4fv(glGetUniformLocation(program_, "u_projection"), 1, GL_FALSE, m.projection.data());
  glUniform1i(glGetUniformLocation(program_, "u_orthographic"), m.orthographic ? 1 : 0);
  glUniform3f(glGetUniformLocation(program_, "u_lightDirection"), -0.371f, 0.557f, 0.743f);
  glUniform3f(glGetUniformLocation(program_, "u_halfway"), -0.198f, 0.298f, 0.934f);  // normalize(light + z)
  glBindVertexArray(vao_);
  upload(center_, list.center);
  upload(radius_, list.radius);
  upload(color_, list.color);
  glDrawArraysInstanced(GL_TRIANGLE_STRIP, 0, 4, GLsizei(list.particles()));
  glBindVertexArray(0);
}

}  // namespace vibrobed::render
