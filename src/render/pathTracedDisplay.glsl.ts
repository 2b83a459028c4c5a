// The path-traced render on screen: its linear radiance through the same display transform as the
// real-time view (displayTransform.glsl.ts), blended by its coverage over what is drawn beneath
// (the clear colour, or the photograph and its shadow catcher): the tracer leaves alpha 0 where no
// surface was hit, the scene having no background of its own.

import { displayTransformGlsl } from './displayTransform.glsl.ts';

export const pathTracedDisplayFragmentShader = /* glsl */ `
precision highp float;
uniform sampler2D uRender;
${displayTransformGlsl}
in vec2 vUv;
out vec4 outColor;
void main() {
  vec4 traced = texture(uRender, vUv);
  outColor = vec4(displayTransform(traced.rgb), clamp(traced.a, 0.0, 1.0));
}
`;
