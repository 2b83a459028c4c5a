// The display transform of docs/conventions.md on the GPU: ×2^exposure, no tone map, sRGB transfer
// function. Constants come from src/core/color/colorPick.ts, whose CPU twin the tests check. The render
// target is linear and three.js adds no conversion of its own (ShaderMaterial without
// <colorspace_fragment>, renderer.outputColorSpace = LinearSRGBColorSpace), so it is applied once.

import { SRGB } from '../core/color/colorPick.ts';
import { glslFloat } from './glslFloat.ts';

export const displayTransformGlsl = /* glsl */ `
uniform float uExposureGain; // 2^exposure
vec3 linearToSrgb(vec3 linear) {
  vec3 x = clamp(linear, 0.0, 1.0);
  vec3 curve = ${glslFloat(1 + SRGB.offset)} * pow(x, vec3(${glslFloat(1 / SRGB.gamma)})) - ${glslFloat(SRGB.offset)};
  return mix(${glslFloat(SRGB.linearSlope)} * x, curve, step(${glslFloat(SRGB.linearCutoff)}, x));
}
vec3 displayTransform(vec3 radiance) {
  return linearToSrgb(radiance * uExposureGain);
}
`;
