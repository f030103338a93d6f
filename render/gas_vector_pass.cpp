// Gas velocity arrows on the grid: one flat arrow shape, instanced per cell (shaders/gas_vector.*).
#include "render/passes.h"

namespace vibrobed::render {

GasVectorPass::GasVectorPass() : program_(buildProgram("gas_vector")) {
  glGenVertexArrays(1, &vao_);
  glBindVertexArray(vao_);
  GLuint buffers[4];
  glGenBuffers(4, buffers);
  shape_ = buffers[0], base_ = buffers[1], vector_ = buffers[2], color_ = buffers[3];
  // shaft (two triangles) and head (one triangle); x along [0, 1], y in half-widths
  upload(shape_, {0, -0.4f, 0.7f, -0.4f, 0.7f, 0.4f, 0, -0.4f, 0.7f, 0.4f, 0, 0.4f, 0.7f, -1, 1, 0, 0.7f, 1});
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, 0, nullptr);
  const GLuint instanced[3] = {base_, vector_, color_};
  for (int a = 0; a < 3; ++a) {
    glBindBuffer(GL_ARRAY_BUFFER, instanced[a]);
    glEnableVertexAttribArray(a + 1);
    glVertexAttribPointer(a + 1, 3, GL_FLOAT, GL_FALSE, 0, nullptr);
    glVertexAttribDivisor(a + 1, 1);
  }
  glBindVertexArray(0);
}

GasVectorPass::~GasVectorPass() {
  const GLuint buffers[4] = {shape_, base_, vector_, color_};
  glDeleteBuffers(4, buffers);
  glDeleteVertexArrays(1, &vao_);
  glDeleteProgram(program_);
}

void GasVectorPass::draw(const DrawList& list, const CameraMatrices& m, float halfWidth) {
  const size_t n = list.arrowBase.size() / 3;
  if (n == 0) return;
  glUseProgram(program_);
  glUniformMatrix4fv(glGetUniformLocation(program_, "u_viewProjection"), 1, GL_FALSE, m.viewProjection.data());
  glUniform3f(glGetUniformLocation(program_, "u_forward"), m.forward[0], m.forward[1], m.forward[2]);
  glUniform1f(glGetUniformLocation(program_, "u_width"), halfWidth);
  glBindVertexArray(vao_);
  upload(base_, list.arrowBase);
  upload(vector_, list.arrowVector);
  upload(color_, list.arrowColor);
  glDrawArraysInstanced(GL_TRIANGLES, 0, 9, GLsizei(n));
  glBindVertexArray(0);
}

}  // namespace vibrobed::render
