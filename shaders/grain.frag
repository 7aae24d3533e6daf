#version 330 core
// Disc with a one-pixel anti-aliased edge and a thin dark rim; colour from a 1D colormap texture
// (256 x 1) over [u_lo, u_hi], optionally logarithmic. NaN values: neutral grey.
in vec2 v_local;
in float v_value;
in float v_edge;
uniform sampler2D u_colormap;
uniform float u_lo;
uniform float u_hi;
uniform int u_log;
out vec4 colour;
void main() {
  float d = length(v_local);
  float alpha = clamp((1.0 - d) / v_edge + 0.5, 0.0, 1.0);
  if (alpha <= 0.0) discard;
  vec3 c;
  if (isnan(v_value)) {
    c = vec3(0.84);
  } else {
    float t = u_log != 0 ? (log(max(v_value, 1e-300)) - log(u_lo)) / (log(u_hi) - log(u_lo))
                         : (v_value - u_lo) / (u_hi - u_lo);
    c = texture(u_colormap, vec2(clamp(t, 0.0, 1.0), 0.5)).rgb;
  }
  float rim = smoothstep(1.0 - 3.0 * v_edge, 1.0 - v_edge, d);
  colour = vec4(mix(c, c * 0.45, rim * 0.6), alpha);
}
