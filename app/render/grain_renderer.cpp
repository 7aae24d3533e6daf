#include "grain_renderer.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "shader_sources.h"

namespace render {

void Camera2D::fit(const Scene& s, int w, int h, double margin) {
  const double x0 = s.x_min - 1, x1 = s.x_max + 1, y0 = s.bar_bottom - 1, y1 = s.bar_top + 1;
  centre_x = 0.5 * (x0 + x1);
  centre_y = 0.5 * (y0 + y1);
  const double free = 1 - 2 * margin;
  px_per_D = std::max(1e-6, std::min(w * free / (x1 - x0), h * free / (y1 - y0)));
}

namespace {
GLuint compile(const GlApi& gl, GLenum kind, const char* source, std::string* error) {
  GLuint s = gl.CreateShader(kind);
  gl.ShaderSource(s, 1, &source, nullptr);
  gl.CompileShader(s);
  GLint ok = 0;
  gl.GetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[2048];
    gl.GetShaderInfoLog(s, sizeof log, nullptr, log);
    if (error) *error = std::string("shader compilation failed: ") + log;
    gl.DeleteShader(s);
    return 0;
  }
  return s;
}

GLuint link(const GlApi& gl, const char* vs, const char* fs, std::string* error) {
  GLuint v = compile(gl, GL_VERTEX_SHADER, vs, error), f = compile(gl, GL_FRAGMENT_SHADER, fs, error);
  if (!v || !f) return 0;
  GLuint p = gl.CreateProgram();
  gl.AttachShader(p, v);
  gl.AttachShader(p, f);
  gl.LinkProgram(p);
  gl.DeleteShader(v);
  gl.DeleteShader(f);
  GLint ok = 0;
  gl.GetProgramiv(p, GL_LINK_STATUS, &ok);
  if (!ok) {
    char log[2048];
    gl.GetProgramInfoLog(p, sizeof log, nullptr, log);
    if (error) *error = std::string("shader link failed: ") + log;
    return 0;
  }
  return p;
}

void attribute(const GlApi& gl, GLuint index, GLuint vbo, int components, int divisor) {
  gl.BindBuffer(GL_ARRAY_BUFFER, vbo);
  gl.EnableVertexAttribArray(index);
  gl.VertexAttribPointer(index, components, GL_FLOAT, GL_FALSE, 0, nullptr);
  gl.VertexAttribDivisor(index, divisor);
}
}  // namespace

bool GrainRenderer::init(const GlApi& gl, std::string* error) {
  gl_ = &gl;
  grain_program_ = link(gl, shaders::kGrainVert, shaders::kGrainFrag, error);
  flat_program_ = link(gl, shaders::kFlatVert, shaders::kFlatFrag, error);
  points_program_ = link(gl, shaders::kGrain_pointsVert, shaders::kGrain_pointsFrag, error);
  if (!grain_program_ || !flat_program_ || !points_program_) return false;
  const float quad[8] = {-1, -1, 1, -1, -1, 1, 1, 1};  // a triangle strip
  GLuint buffers[6];
  gl.GenBuffers(6, buffers);
  quad_vbo_ = buffers[0];
  centre_vbo_ = buffers[1];
  radius_vbo_ = buffers[2];
  value_vbo_ = buffers[3];
  bar_vbo_ = buffers[4];
  chain_vbo_ = buffers[5];
  gl.BindBuffer(GL_ARRAY_BUFFER, quad_vbo_);
  gl.BufferData(GL_ARRAY_BUFFER, sizeof quad, quad, GL_STATIC_DRAW);
  GLuint vaos[3];
  gl.GenVertexArrays(3, vaos);
  grain_vao_ = vaos[0];
  flat_vao_ = vaos[1];
  chain_vao_ = vaos[2];
  gl.BindVertexArray(grain_vao_);
  attribute(gl, 0, quad_vbo_, 2, 0);
  attribute(gl, 1, centre_vbo_, 2, 1);
  attribute(gl, 2, radius_vbo_, 1, 1);
  attribute(gl, 3, value_vbo_, 1, 1);
  gl.BindBuffer(GL_ARRAY_BUFFER, bar_vbo_);
  gl.BufferData(GL_ARRAY_BUFFER, sizeof bars_, bars_, GL_DYNAMIC_DRAW);
  for (GLuint vao : {flat_vao_, chain_vao_}) {
    const GLuint vbo = vao == flat_vao_ ? bar_vbo_ : chain_vbo_;
    gl.BindVertexArray(vao);
    attribute(gl, 0, quad_vbo_, 2, 0);
    gl.BindBuffer(GL_ARRAY_BUFFER, vbo);
    gl.EnableVertexAttribArray(1);
    gl.VertexAttribPointer(1, 4, GL_FLOAT, GL_FALSE, 5 * sizeof(float), nullptr);
    gl.VertexAttribDivisor(1, 1);
    gl.EnableVertexAttribArray(2);
    gl.VertexAttribPointer(2, 1, GL_FLOAT, GL_FALSE, 5 * sizeof(float), reinterpret_cast<void*>(4 * sizeof(float)));
    gl.VertexAttribDivisor(2, 1);
  }
  gl.BindVertexArray(0);
  gl.GenTextures(1, &colormap_tex_);
  return true;
}

void GrainRenderer::release() {
  if (!gl_) return;
  const GlApi& gl = *gl_;
  GLuint buffers[6] = {quad_vbo_, centre_vbo_, radius_vbo_, value_vbo_, bar_vbo_, chain_vbo_};
  gl.DeleteBuffers(6, buffers);
  GLuint vaos[3] = {grain_vao_, flat_vao_, chain_vao_};
  gl.DeleteVertexArrays(3, vaos);
  gl.DeleteTextures(1, &colormap_tex_);
  gl.DeleteProgram(grain_program_);
  gl.DeleteProgram(flat_program_);
  gl.DeleteProgram(points_program_);
  gl_ = nullptr;
}

void GrainRenderer::upload(const Scene& s) {
  const GlApi& gl = *gl_;
  count_ = s.size();
  max_radius_ = s.radius.empty() ? 0.5f : *std::max_element(s.radius.begin(), s.radius.end());
  const bool grow = count_ > capacity_;
  if (grow) capacity_ = std::max(count_, 2 * capacity_);
  auto put = [&](GLuint vbo, const std::vector<float>& data, int per_grain) {
    gl.BindBuffer(GL_ARRAY_BUFFER, vbo);
    if (grow) gl.BufferData(GL_ARRAY_BUFFER, GLsizeiptr(capacity_) * per_grain * sizeof(float), nullptr, GL_DYNAMIC_DRAW);
    if (!data.empty()) gl.BufferSubData(GL_ARRAY_BUFFER, 0, GLsizeiptr(data.size() * sizeof(float)), data.data());
  };
  put(centre_vbo_, s.xy, 2);
  put(radius_vbo_, s.radius, 1);
  put(value_vbo_, s.value, 1);
  // Bars: thick horizontal segments just outside the bar planes, across the pillar and beyond.
  const float half = 0.2f, x0 = s.x_min - 2, x1 = s.x_max + 2;
  const float bars[10] = {x0, s.bar_top + half, x1, s.bar_top + half, half,
                          x0, s.bar_bottom - half, x1, s.bar_bottom - half, half};
  std::copy(bars, bars + 10, bars_);
  gl.BindBuffer(GL_ARRAY_BUFFER, bar_vbo_);
  gl.BufferSubData(GL_ARRAY_BUFFER, 0, sizeof bars_, bars_);
  chain_count_ = int(s.chains.size() / 5);
  gl.BindBuffer(GL_ARRAY_BUFFER, chain_vbo_);
  if (chain_count_ > chain_capacity_) {
    chain_capacity_ = std::max(chain_count_, 2 * chain_capacity_);
    gl.BufferData(GL_ARRAY_BUFFER, GLsizeiptr(chain_capacity_) * 5 * sizeof(float), nullptr, GL_DYNAMIC_DRAW);
  }
  if (chain_count_) gl.BufferSubData(GL_ARRAY_BUFFER, 0, GLsizeiptr(s.chains.size() * sizeof(float)), s.chains.data());
}

void GrainRenderer::upload_values(const std::vector<float>& v) {
  const GlApi& gl = *gl_;
  gl.BindBuffer(GL_ARRAY_BUFFER, value_vbo_);
  gl.BufferSubData(GL_ARRAY_BUFFER, 0, GLsizeiptr(std::min<size_t>(v.size(), size_t(count_)) * sizeof(float)), v.data());
}

void GrainRenderer::set_colormap(report::Colormap map) {
  if (colormap_loaded_ == int(map)) return;
  std::vector<unsigned char> rgb(256 * 3);
  for (int k = 0; k < 256; ++k) {
    const QColor c = report::colormap_color(map, k / 255.0);
    rgb[3 * k] = static_cast<unsigned char>(c.red());
    rgb[3 * k + 1] = static_cast<unsigned char>(c.green());
    rgb[3 * k + 2] = static_cast<unsigned char>(c.blue());
  }
  const GlApi& gl = *gl_;
  gl.BindTexture(GL_TEXTURE_2D, colormap_tex_);
  gl.PixelStorei(GL_UNPACK_ALIGNMENT, 1);
  gl.TexImage2D(GL_TEXTURE_2D, 0, GL_RGB8, 256, 1, 0, GL_RGB, GL_UNSIGNED_BYTE, rgb.data());
  gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  gl.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  gl.PixelStorei(GL_UNPACK_ALIGNMENT, 4);  // back to the default for whoever shares the context
  gl.BindTexture(GL_TEXTURE_2D, 0);
  colormap_loaded_ = int(map);
}

void GrainRenderer::draw(const Camera2D& cam, int width, int height, const ColourScale& colours, bool chains) {
  const GlApi& gl = *gl_;
  gl.Viewport(0, 0, width, height);
  gl.ClearColor(1, 1, 1, 1);
  gl.Clear(GL_COLOR_BUFFER_BIT);
  gl.Enable(GL_BLEND);
  // Colour blends by alpha; destination alpha stays 1, so a compositor (QOpenGLWidget) sees an
  // opaque frame and anti-aliased edges do not turn translucent.
  gl.BlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
  const float sx = float(2 * cam.px_per_D / width), sy = float(2 * cam.px_per_D / height);
  const float ox = float(-cam.centre_x) * sx, oy = float(-cam.centre_y) * sy;
  set_colormap(colours.map);
  // Small discs as point sprites (one vertex each), large ones as instanced quads.
  const bool points = 2.0 * max_radius_ * cam.px_per_D <= point_sprite_max_px;
  const GLuint program = points ? points_program_ : grain_program_;
  gl.UseProgram(program);
  gl.Uniform2f(gl.GetUniformLocation(program, "u_scale"), sx, sy);
  gl.Uniform2f(gl.GetUniformLocation(program, "u_offset"), ox, oy);
  gl.Uniform1f(gl.GetUniformLocation(program, "u_pixel"), float(1.0 / cam.px_per_D));
  gl.Uniform1f(gl.GetUniformLocation(program, "u_px_per_D"), float(cam.px_per_D));
  gl.Uniform1f(gl.GetUniformLocation(program, "u_lo"), colours.lo);
  gl.Uniform1f(gl.GetUniformLocation(program, "u_hi"), colours.hi > colours.lo ? colours.hi : colours.lo + 1);
  gl.Uniform1i(gl.GetUniformLocation(program, "u_log"), colours.log ? 1 : 0);
  gl.ActiveTexture(GL_TEXTURE0);
  gl.BindTexture(GL_TEXTURE_2D, colormap_tex_);
  gl.Uniform1i(gl.GetUniformLocation(program, "u_colormap"), 0);
  gl.BindVertexArray(grain_vao_);
  if (count_ && points) {
    gl.Enable(GL_PROGRAM_POINT_SIZE);
    gl.DrawArraysInstanced(GL_POINTS, 0, 1, count_);  // one point per instance
    gl.Disable(GL_PROGRAM_POINT_SIZE);
  } else if (count_) {
    gl.DrawArraysInstanced(GL_TRIANGLE_STRIP, 0, 4, count_);
  }
  gl.UseProgram(flat_program_);
  gl.Uniform2f(gl.GetUniformLocation(flat_program_, "u_scale"), sx, sy);
  gl.Uniform2f(gl.GetUniformLocation(flat_program_, "u_offset"), ox, oy);
  gl.Uniform4f(gl.GetUniformLocation(flat_program_, "u_colour"), 0.35f, 0.35f, 0.35f, 1.0f);
  gl.BindVertexArray(flat_vao_);
  gl.DrawArraysInstanced(GL_TRIANGLE_STRIP, 0, 4, 2);
  if (chains && chain_count_) {
    gl.Uniform4f(gl.GetUniformLocation(flat_program_, "u_colour"), 0.75f, 0.1f, 0.1f, 0.85f);
    gl.BindVertexArray(chain_vao_);
    gl.DrawArraysInstanced(GL_TRIANGLE_STRIP, 0, 4, chain_count_);
  }
  gl.BindVertexArray(0);
  gl.UseProgram(0);
  gl.BindTexture(GL_TEXTURE_2D, 0);
  gl.Disable(GL_BLEND);
}

}  // namespace render
