#version 330 core
// The disc inside its point sprite, with a half-pixel anti-aliased edge.
in vec3 v_colour;
in float v_radius_px;
out vec4 colour;
void main() {
  float size = 2.0 * v_radius_px + 1.0;
  float d = length(gl_PointCoord - vec2(0.5)) * size;  // pixels from the centre
  float alpha = clamp(v_radius_px + 0.5 - d, 0.0, 1.0);
  if (alpha <= 0.0) discard;
  colour = vec4(v_colour * mix(1.0, 0.6, smoothstep(v_radius_px - 1.0, v_radius_px, d)), alpha);
}
