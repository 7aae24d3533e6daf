#version 330 core
// Instanced rectangles (bars) and segments (force chains): each instance is a segment from a to b
// with a half-width in D; the unit quad's corner x in [0,1] runs along it, y in [-1,1] across.
layout(location = 0) in vec2 corner;
layout(location = 1) in vec4 segment;    // a.x, a.y, b.x, b.y in D
layout(location = 2) in float half_width; // D
uniform vec2 u_scale;
uniform vec2 u_offset;
void main() {
  vec2 a = segment.xy, b = segment.zw;
  vec2 along = b - a;
  vec2 n = normalize(vec2(-along.y, along.x) + vec2(1e-12, 0.0));
  vec2 p = a + along * (0.5 * (corner.x + 1.0)) + n * corner.y * half_width;
  gl_Position = vec4(p * u_scale + u_offset, 0.0, 1.0);
}
