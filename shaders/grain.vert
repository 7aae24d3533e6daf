#version 330 core
// One instanced unit quad per grain: corner in [-1,1]^2, scaled by the radius plus one pixel of
// margin for the anti-aliased edge. Positions in D (world), mapped to clip space by a 2D camera.
layout(location = 0) in vec2 corner;
layout(location = 1) in vec2 centre;     // D
layout(location = 2) in float radius;    // D
layout(location = 3) in float value;     // the scalar on screen (any unit)
uniform vec2 u_scale;    // clip units per D, x and y
uniform vec2 u_offset;   // clip position of world (0, 0)
uniform float u_pixel;   // D per pixel
out vec2 v_local;        // position in units of the radius (edge at length 1)
out float v_value;
out float v_edge;        // one pixel in units of the radius
void main() {
  float r = radius + u_pixel;
  v_local = corner * (r / radius);
  v_value = value;
  v_edge = u_pixel / radius;
  gl_Position = vec4((centre + corner * r) * u_scale + u_offset, 0.0, 1.0);
}
