// The path-traced render on screen: its linear radiance through the same display transform as the
// real-time view (displayTransform.glsl.ts), over the viewport's background where no surface was
// hit (the tracer leaves alpha 0 there: the scene has no background of its own).

import { displayTransformGlsl } from './displayTransform.glsl.ts';

export const pathTracedDisplayFragmentShader = /* glsl */ `
precision highp float;
uniform sampler2D uRender;
uniform vec3 uBackground; // display code values, as the clear colour writes them
${displayTransformGlsl}
in vec2 vUv;
out vec4 outColor;
void main() {
  vec4 traced = texture(uRender, vUv);
  outColor = vec4(mix(uBackground, displayTransform(traced.rgb), clamp(traced.a, 0.0, 1.0)), 1.0);
}
`;
