// Embedded GLSL 330 core sources from shaders/ (generated at build time).
#pragma once

namespace vibrobed::render {
// Returns the text of shaders/<name> (e.g. "particle.vert"), or nullptr if there is none.
const char* shaderSource(const char* name);
}  // namespace vibrobed::render
