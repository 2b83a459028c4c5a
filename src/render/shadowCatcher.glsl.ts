// The shadow catcher on screen: the ground plane drawn over the plate, showing the plate's own
// radiance at the fragment (sampled from the plate's texture through the plate's frame) times the
// ground's shadow ratio (shadowCatcher.ts), through the display transform — the darkening is in
// linear light, and where the ratio is 1 the fragment is the plate's pixel again.

import { displayTransformGlsl } from './displayTransform.glsl.ts';

export const shadowCatcherVertexShader = /* glsl */ `
in vec3 ratio;
out vec3 vRatio;
void main() {
  vRatio = ratio;
  gl_Position = projectionMatrix * modelViewMatrix * vec4(position, 1.0);
}
`;

export const shadowCatcherFragmentShader = /* glsl */ `
precision highp float;
uniform sampler2D uPlate;
uniform float uPlateGain; // 2^(background exposure)
uniform vec4 uFrame; // the plate's frame in the drawing buffer: x, y (bottom-left), width, height, pixels
${displayTransformGlsl}
in vec3 vRatio;
out vec4 outColor;
void main() {
  vec2 uv = (gl_FragCoord.xy - uFrame.xy) / uFrame.zw;
  if (uv.x < 0.0 || uv.y < 0.0 || uv.x > 1.0 || uv.y > 1.0) discard;
  vec3 plate = texture(uPlate, vec2(uv.x, 1.0 - uv.y)).rgb * uPlateGain;
  outColor = vec4(displayTransform(plate * clamp(vRatio, 0.0, 1.0)), 1.0);
}
`;
