// The display transform of docs/conventions.md on the GPU: ×2^exposure, no tone map, sRGB transfer
// function. Constants come from src/core/color/colorPick.ts, whose CPU twin the tests check. The render
// target is linear and three.js adds no conversion of its own (ShaderMaterial without
// <colorspace_fragment>, renderer.outputColorSpace = LinearSRGBColorSpace), so it is applied once.
// `uLinearOutput` skips it (no exposure, no encoding, no clamp), for a float target whose pixels
// are the radiance itself (the composite's EXR).

import { SRGB } from '../core/color/colorPick.ts';
import { glslFloat } from './glslFloat.ts';

export const displayTransformGlsl = /* glsl */ `
uniform float uExposureGain; // 2^exposure
uniform bool uLinearOutput;
vec3 linearToSrgb(vec3 linear) {
  vec3 x = clamp(linear, 0.0, 1.0);
  vec3 curve = ${glslFloat(1 + SRGB.offset)} * pow(x, vec3(${glslFloat(1 / SRGB.gamma)})) - ${glslFloat(SRGB.offset)};
  return mix(${glslFloat(SRGB.linearSlope)} * x, curve, step(${glslFloat(SRGB.linearCutoff)}, x));
}
vec3 displayTransform(vec3 radiance) {
  return uLinearOutput ? radiance : linearToSrgb(radiance * uExposureGain);
}
`;

/** The display transform's uniforms, for a material that draws into the composite (Viewport.linearComposite). */
export function displayUniforms(): { uExposureGain: { value: number }; uLinearOutput: { value: boolean } } {
  return { uExposureGain: { value: 1 }, uLinearOutput: { value: false } };
}
