// The background plate on screen: its linear radiance × 2^(background exposure) through the same
// display transform as the model (displayTransform.glsl.ts), so a plate pixel and a model pixel of
// the same radiance show the same code values (plateImage.ts).

import { displayTransformGlsl } from './displayTransform.glsl.ts';

export const backgroundPlateFragmentShader = /* glsl */ `
precision highp float;
uniform sampler2D uPlate;
uniform float uPlateGain; // 2^(background exposure)
${displayTransformGlsl}
in vec2 vUv;
out vec4 outColor;
void main() {
  // The texture's row 0 is the plate's top row (RGBImage order): v runs down.
  outColor = vec4(displayTransform(texture(uPlate, vec2(vUv.x, 1.0 - vUv.y)).rgb * uPlateGain), 1.0);
}
`;
