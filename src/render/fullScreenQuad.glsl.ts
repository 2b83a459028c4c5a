// The vertex shader of a picture drawn over the whole viewport (three.js's FullScreenQuad: a
// triangle whose positions are already clip coordinates), handing its uv to the fragment shader.

export const fullScreenVertexShader = /* glsl */ `
out vec2 vUv;
void main() {
  vUv = uv;
  gl_Position = vec4(position.xy, 0.0, 1.0);
}
`;
