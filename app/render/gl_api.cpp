#include "gl_api.h"

namespace render {

bool GlApi::load(const std::function<void*(const char*)>& get, std::string* error) {
#define PILLAR_GL_LOAD(type, name)                                      \
  name = reinterpret_cast<type>(get("gl" #name));                       \
  if (!name) {                                                          \
    if (error) *error = "OpenGL function gl" #name " is not available"; \
    return false;                                                       \
  }
  PILLAR_GL_FUNCTIONS(PILLAR_GL_LOAD)
#undef PILLAR_GL_LOAD
  return true;
}

}  // namespace render
