// Draws a Scene with OpenGL 3.3 core: one instanced draw for the grains (discs with anti-aliased
// edges, coloured through a 1D colormap texture), one for the bars, one for force chains.
// Buffers are reallocated only when the grain count grows; values can be updated alone.
#pragma once
#include <string>

#include "gl_api.h"
#include "scene.h"

namespace render {

class GrainRenderer {
 public:
  // Compiles the shaders and creates buffers in the current context; false with `error` set.
  bool init(const GlApi& gl, std::string* error);
  void release();  // in the same context, before it goes
  void upload(const Scene& scene);               // geometry, values, bars, chains
  void upload_values(const std::vector<float>& v);  // the scalar field alone
  void draw(const Camera2D& camera, int width, int height, const ColourScale& colours, bool chains);
  // Discs at most this many pixels across are drawn as point sprites (0: never; for benchmarks).
  float point_sprite_max_px = 12.0f;

 private:
  void set_colormap(report::Colormap map);
  const GlApi* gl_ = nullptr;
  GLuint grain_program_ = 0, flat_program_ = 0, points_program_ = 0;
  GLuint grain_vao_ = 0, flat_vao_ = 0, chain_vao_ = 0;
  float max_radius_ = 0.5f;  // D, of the uploaded grains
  GLuint quad_vbo_ = 0, centre_vbo_ = 0, radius_vbo_ = 0, value_vbo_ = 0, bar_vbo_ = 0, chain_vbo_ = 0;
  GLuint colormap_tex_ = 0;
  int capacity_ = 0, count_ = 0, chain_capacity_ = 0, chain_count_ = 0;
  int colormap_loaded_ = -1;
  float bars_[10] = {};  // two segments of (a, b, half width)
};

}  // namespace render
