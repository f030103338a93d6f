// Colormapped field underlay (and the legend bar): one textured rectangle (shaders/field.*).
#include "render/passes.h"

namespace vibrobed::render {

FieldPass::FieldPass() : program_(buildProgram("field")) {
  glGenVertexArrays(1, &vao_);
  glBindVertexArray(vao_);
  glGenBuffers(1, &vertices_);
  glBindBuffer(GL_ARRAY_BUFFER, vertices_);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 5 * sizeof(float), nullptr);
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 2, GL_FLOAT, GL_FALSE, 5 * sizeof(float), reinterpret_cast<void*>(3 * sizeof(float)));
  glBindVertexArray(0);
  glGenTextures(1, &texture_);
  glBindTexture(GL_TEXTURE_2D, texture_);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
}

FieldPass::~FieldPass() {
  glDeleteTextures(1, &texture_);
  glDeleteBuffers(1, &vertices_);
  glDeleteVertexArrays(1, &vao_);
  glDeleteProgram(program_);
}

void FieldPass::draw(const std::uint8_t* rgba, int width, int height, const std::array<float, 3>& lo,
                     const std::array<float, 3>& hi, float opacity, const Mat4& viewProjection, bool screen) {
  // the rectangle spans x and z (world) or x and y (screen); v runs with z (or y)
  const int up = screen ? 1 : 2, flat = screen ? 2 : 1;
  std::vector<float> v;
  for (int corner : {0, 1, 2, 2, 1, 3}) {
    std::array<float, 3> p{};
    p[0] = (corner & 1) ? hi[0] : lo[0];
    p[up] = (corner & 2) ? hi[up] : lo[up];
    p[flat] = lo[flat];
    v.insert(v.end(), {p[0], p[1], p[2], (corner & 1) ? 1.0f : 0.0f, (corner & 2) ? 1.0f : 0.0f});
  }
  glUseProgram(program_);
  glUniformMatrix4fv(glGetUniformLocation(program_, "u_viewProjection"), 1, GL_FALSE, viewProjection.data());
  glUniform1f(glGetUniformLocation(program_, "u_opacity"), opacity);
  glUniform1i(glGetUniformLocation(program_, "u_texture"), 0);
  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_2D, texture_);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, width, height, 0, GL_RGBA, GL_UNSIGNED_BYTE, rgba);
  glBindVertexArray(vao_);
  upload(vertices_, v);
  glDrawArrays(GL_TRIANGLES, 0, 6);
  glBindVertexArray(0);
}

}  // namespace vibrobed::render
