#version 330 core
// Small discs (a few pixels across) as point sprites: one vertex per grain instead of four, and
// the colour looked up once per grain rather than per fragment. Used when discs are small.
layout(location = 1) in vec2 centre;   // D
layout(location = 2) in float radius;  // D
layout(location = 3) in float value;
uniform vec2 u_scale;
uniform vec2 u_offset;
uniform float u_px_per_D;
uniform sampler2D u_colormap;
uniform float u_lo;
uniform float u_hi;
uniform int u_log;
out vec3 v_colour;
out float v_radius_px;
void main() {
  v_radius_px = radius * u_px_per_D;
  gl_PointSize = 2.0 * v_radius_px + 1.0;
  gl_Position = vec4(centre * u_scale + u_offset, 0.0, 1.0);
  if (isnan(value)) {
    v_colour = vec3(0.84);
  } else {
    float t = u_log != 0 ? (log(max(value, 1e-300)) - log(u_lo)) / (log(u_hi) - log(u_lo))
                         : (value - u_lo) / (u_hi - u_lo);
    v_colour = textureLod(u_colormap, vec2(clamp(t, 0.0, 1.0), 0.5), 0.0).rgb;
  }
}
