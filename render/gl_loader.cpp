// The GL function pointers declared in render/gl.h and their loader.
#include "render/gl.h"

#define VIBROBED_GL_DEFINE(name) vibrobed_##name##_t vibrobed_##name = nullptr;
VIBROBED_GL_FUNCTIONS(VIBROBED_GL_DEFINE)
#undef VIBROBED_GL_DEFINE

namespace vibrobed::render {

const char* loadGl(GlProcLoader loader) {
  const char* missing = "";
#define VIBROBED_GL_LOAD(name)                                                      \
  vibrobed_##name = reinterpret_cast<vibrobed_##name##_t>(loader(#name));             \
  if (!vibrobed_##name && !*missing) missing = #name;
  VIBROBED_GL_FUNCTIONS(VIBROBED_GL_LOAD)
#undef VIBROBED_GL_LOAD
  return missing;
}

}  // namespace vibrobed::render
