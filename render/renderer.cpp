// Renderer::draw: clear, field underlay, opaque walls, particles, arrows, translucent planes, legend.
#include "render/renderer.h"

#include <stdexcept>
#include <string>

#include "render/gl.h"
#include "render/passes.h"
#include "render/shader_source.h"

namespace vibrobed::render {

namespace {

GLuint compile(GLenum type, const std::string& name) {
  const char* text = shaderSource(name.c_str());
  if (!text) throw std::runtime_error("no embedded shader " + name);
  const GLuint shader = glCreateShader(type);
  glShaderSource(shader, 1, &text, nullptr);
  glCompileShader(shader);
  GLint ok = 0;
  glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[4096];
    glGetShaderInfoLog(shader, sizeof log, nullptr, log);
    glDeleteShader(shader);
    throw std::runtime_error("shader " + name + ": " + log);
  }
  return shader;
}

}  // namespace

GLuint buildProgram(const char* name) {
  const GLuint vs = compile(GL_VERTEX_SHADER, std::string(name) + ".vert");
  const GLuint fs = compile(GL_FRAGMENT_SHADER, std::string(name) + ".frag");
  const GLuint program = glCreateProgram();
  glAttachShader(program, vs);
  glAttachShader(program, fs);
  glLinkProgram(program);
  glDeleteShader(vs);
  glDeleteShader(fs);
  GLint ok = 0;
  glGetProgramiv(program, GL_LINK_STATUS, &ok);
  if (!ok) {
    char log[4096];
    glGetProgramInfoLog(program, sizeof log, nullptr, log);
    throw std::runtime_error(std::string("program ") + name + ": " + log);
  }
  return program;
}

void upload(GLuint buffer, const std::vector<float>& data) {
  glBindBuffer(GL_ARRAY_BUFFER, buffer);
  glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(data.size() * sizeof(float)), data.empty() ? nullptr : data.data(),
               GL_STREAM_DRAW);
}

Renderer::Renderer()
    : particles_(std::make_unique<ParticlePass>()),
      walls_(std::make_unique<WallPass>()),
      arrows_(std::make_unique<GasVectorPass>()),
      field_(std::make_unique<FieldPass>()) {}

Renderer::~Renderer() = default;

void Renderer::draw(const DrawList& list, const Camera& camera, int width, int height, int x, int y) {
  matrices_ = cameraMatrices(camera, list.boundsLo, list.boundsHi, float(width) / float(std::max(height, 1)));
  glViewport(x, y, width, height);
  glClearColor(style.background[0], style.background[1], style.background[2], 1.0f);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glDepthMask(GL_TRUE);
  glDisable(GL_BLEND);
  glDisable(GL_CULL_FACE);

  if (list.field.width > 0) {  // blended over the background, behind everything else
    glEnable(GL_BLEND);
    glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
    field_->draw(list.field.rgba.data(), list.field.width, list.field.height, list.field.lower, list.field.upper,
                 list.field.opacity, matrices_.viewProjection, false);
    glDisable(GL_BLEND);
  }
  walls_->drawOpaque(list, matrices_);
  particles_->draw(list, matrices_, height);

  glEnable(GL_BLEND);
  glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
  if (!list.arrowBase.empty()) {
    glDisable(GL_DEPTH_TEST);  // arrows stay visible in front of the bed
    const float halfWidth = style.arrowWidth > 0 ? style.arrowWidth : (list.boundsHi[0] - list.boundsLo[0]) / 90;
    arrows_->draw(list, matrices_, halfWidth);
    glEnable(GL_DEPTH_TEST);
  }
  glDepthMask(GL_FALSE);
  walls_->drawTransparent(list, matrices_);
  glDepthMask(GL_TRUE);

  if (style.legendBar && list.legend.visible) {  // colour bar along the right edge, in NDC
    std::vector<std::uint8_t> bar(64 * 4);
    for (int i = 0; i < 64; ++i) {
      const Rgb c = colormap(list.legend.map, i / 63.0);
      for (int k = 0; k < 3; ++k) bar[i * 4 + k] = std::uint8_t(c[k] * 255 + 0.5f);
      bar[i * 4 + 3] = 255;
    }
    const Mat4 identity{1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
    const float barWidth = 24.0f / float(width) * 2;
    glDisable(GL_DEPTH_TEST);
    field_->draw(bar.data(), 1, 64, {0.96f - barWidth, -0.8f, 0}, {0.96f, 0.8f, 0}, 1.0f, identity, true);
    glEnable(GL_DEPTH_TEST);
  }
  glDisable(GL_BLEND);
}

}  // namespace vibrobed::render
