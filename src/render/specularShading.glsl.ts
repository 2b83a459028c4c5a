// Specular shading on the GPU, the port of src/core/specular/specularShading.ts (formulas in
// specularLobe.ts), per fragment with interpolated vertex normals:
//   v = normalize(e − x), μ = n·v (S = 0 where μ ≤ 0), r = 2μn − v, r_d = R⁻¹ r,
//   S = k_s ⊙ g(μ) ⊙ P(r_d),   P(r) = Σ_u K(r·d_u) E_u   (specularSources.ts).
// P is not summed per fragment: the app renders it once per solve into a cube (the "prefiltered
// cube", prefilterFragmentShader below: P at every texel centre of an M² cube, summed on the GPU
// over the source list) and the model's shader samples that cube bilinearly at r_d. At a texel
// centre the cube holds the sum exactly (float rounding); between centres bilinear interpolation
// deviates from the sum by about h²/8 · |∇²P| for a texel spacing h, so M is chosen from the lobe
// (prefilterFaceSize): spacing ≤ half the source level's, at most 1/8 of the lobe's half-maximum
// angle, which keeps the deviation under 0.3 % of the highlight's peak (test/app-specular.test.ts).
// At the painted vertices, seen from their painting eye, the design made S equal to the painted
// colour with this same sum, so painting is exact up to that interpolation.
//
// The lobe enters as four uniforms computed by lobeUniforms from the same TS the CPU design uses
// (specularLobe.ts), and the GLSL bodies below are written so that they also run as JavaScript
// (the test evaluates them against lobeKernel and interpolateTable):
//   Phong: K(c) = scale · c^s,            scale = (s + 1)/(2π), g ≡ 1;
//   GGX:   K(c) = scale · c / (h(1 + c) + 1)²,  scale = α²/(π N_α), h = (α² − 1)/2, g = E(μ) table.

import type { SpecularLobe } from '../core/specular/SpecularMaterial.ts';
import { GGX_VIEW_TABLE_SIZE, ggxAlpha, ggxLobeNormalization, ggxViewScaleTable, lobeHalfMaxAngle } from '../core/specular/specularLobe.ts';
import type { SpecularSources } from '../core/specular/specularSources.ts';
import { glslFloat } from './glslFloat.ts';
import { shBasisGlsl } from './shBasis.glsl.ts';
import { MAX_SH_BANDS } from '../core/sh/basis.ts';

/** The lobe as the shaders take it (see the header). */
export interface LobeUniforms {
  /** 0: Phong, 1: GGX. */
  model: 0 | 1;
  /** Phong exponent s (unused for GGX). */
  exponent: number;
  scale: number;
  /** GGX (α² − 1)/2 (unused for Phong). */
  half: number;
  /** g(μ) at μ_k = (k + ½)/32: the GGX E table, ones for Phong. */
  viewTable: Float32Array;
}

export const VIEW_TABLE_SIZE = GGX_VIEW_TABLE_SIZE;

export function lobeUniforms(lobe: SpecularLobe): LobeUniforms {
  if (lobe.model === 'phong') {
    const s = lobe.shininess;
    return { model: 0, exponent: s, scale: (s + 1) / (2 * Math.PI), half: 0, viewTable: new Float32Array(VIEW_TABLE_SIZE).fill(1) };
  }
  const alpha = ggxAlpha(lobe.roughness);
  const a = alpha * alpha;
  return {
    model: 1,
    exponent: 0,
    scale: a / (Math.PI * ggxLobeNormalization(alpha)),
    half: 0.5 * (a - 1),
    viewTable: Float32Array.from(ggxViewScaleTable(lobe.roughness)),
  };
}

/** Body of `float lobeKernel(float c)` (valid JavaScript too, with pow = Math.pow). */
export const LOBE_KERNEL_BODY = `
  if (c <= 0.0) return 0.0;
  if (uLobeModel == 0) return uLobeScale * pow(c, uLobeExponent);
  float d = uLobeHalf * (1.0 + c) + 1.0;
  return uLobeScale * c / (d * d);
`;

/** Body of `float viewScale(float mu)`: linear interpolation between texel centres, clamped. */
export const VIEW_SCALE_BODY = `
  float u = mu * ${glslFloat(VIEW_TABLE_SIZE)} - 0.5;
  if (u <= 0.0) return uViewScale[0];
  if (u >= ${glslFloat(VIEW_TABLE_SIZE - 1)}) return uViewScale[${VIEW_TABLE_SIZE - 1}];
  int k = int(floor(u));
  float f = u - float(k);
  return uViewScale[k] + f * (uViewScale[k + 1] - uViewScale[k]);
`;

export const lobeGlsl = /* glsl */ `
uniform int uLobeModel;
uniform float uLobeExponent;
uniform float uLobeScale;
uniform float uLobeHalf;
uniform float uViewScale[${VIEW_TABLE_SIZE}];
float lobeKernel(float c) {${LOBE_KERNEL_BODY}}
float viewScale(float mu) {${VIEW_SCALE_BODY}}
`;

/**
 * `vec3 specularRadiance(vec3 x, vec3 normal, vec3 eye)` for the model's fragment shader: the
 * header's S from the prefiltered cube (design frame), with the lobe's g and the material's k_s.
 */
export const specularRadianceGlsl = /* glsl */ `
${lobeGlsl}
uniform samplerCube uSpecularCube;
uniform mat3 uSpecularLookup; // R⁻¹ (environmentLookupMatrix): world → design frame
uniform vec3 uSpecularColor; // k_s
uniform bool uSpecularOn;
vec3 specularRadiance(vec3 x, vec3 normal, vec3 eye) {
  if (!uSpecularOn) return vec3(0.0);
  vec3 n = normalize(normal);
  vec3 v = normalize(eye - x);
  float mu = dot(n, v);
  if (mu <= 0.0) return vec3(0.0);
  vec3 r = 2.0 * mu * n - v;
  // textureLod: no mipmaps, and no implicit derivatives inside this branch.
  return uSpecularColor * viewScale(mu) * textureLod(uSpecularCube, uSpecularLookup * r, 0.0).rgb;
}
`;

/**
 * `vec3 cubeFaceDirection(int face, float sc, float tc)`: CubeMap.ts's faceDirection, the inverse
 * of the OpenGL face-selection table, unnormalised.
 */
export const cubeFaceDirectionGlsl = /* glsl */ `
vec3 cubeFaceDirection(int face, float sc, float tc) {
  if (face == 0) return vec3(1.0, -tc, -sc);
  if (face == 1) return vec3(-1.0, -tc, sc);
  if (face == 2) return vec3(sc, 1.0, tc);
  if (face == 3) return vec3(sc, -1.0, -tc);
  if (face == 4) return vec3(sc, -tc, 1.0);
  return vec3(-sc, -tc, -1.0);
}
`;

/** Sources per row of the source texture (two RGBA32F texels each: direction, power). */
export const SOURCE_TEXTURE_WIDTH = 2048;

/** The source list packed for the prefilter: texel 2u = (d_u, 0), texel 2u + 1 = (E_u, 0). */
export function packSources(sources: SpecularSources): { data: Float32Array; width: number; height: number } {
  const texels = Math.max(1, 2 * sources.count);
  const width = Math.min(SOURCE_TEXTURE_WIDTH, texels);
  const height = Math.ceil(texels / width);
  const data = new Float32Array(4 * width * height);
  for (let u = 0; u < sources.count; u++) {
    for (let c = 0; c < 3; c++) {
      data[8 * u + c] = sources.directions[3 * u + c];
      data[8 * u + 4 + c] = sources.power[3 * u + c];
    }
  }
  return { data, width, height };
}

export const prefilterVertexShader = /* glsl */ `
void main() {
  gl_Position = vec4(position.xy, 0.0, 1.0); // a quad covering the face
}
`;

/**
 * P at the texel centres of one face of the prefiltered cube (rendered into face uFace of a cube
 * render target of size uFaceSize): window pixel (i + ½, j + ½) is texel (i, j), i.e. s and t of
 * CubeMap.ts, since row j of a face is t and window row 0 is texture row 0.
 */
export const prefilterFragmentShader = /* glsl */ `
precision highp float;
precision highp int;
precision highp sampler2D;
${lobeGlsl}
${cubeFaceDirectionGlsl}
${shBasisGlsl(MAX_SH_BANDS)}
uniform int uFace;
uniform float uFaceSize;
uniform sampler2D uSources;
uniform int uSourceCount;
uniform int uSourceWidth;
// SpecularLighting.glossy: the lobe's view of the environment's SH part (uGlossyCount = bands², 0: none).
uniform vec3 uGlossy[${MAX_SH_BANDS * MAX_SH_BANDS}];
uniform int uGlossyCount;
out vec4 fragColor;
void main() {
  vec2 st = gl_FragCoord.xy / uFaceSize;
  vec3 d = normalize(cubeFaceDirection(uFace, 2.0 * st.x - 1.0, 2.0 * st.y - 1.0));
  vec3 sum = vec3(0.0);
  if (uGlossyCount > 0) {
    float Y[${MAX_SH_BANDS * MAX_SH_BANDS}];
    shBasis(d, Y);
    for (int i = 0; i < uGlossyCount; i++) sum += uGlossy[i] * Y[i];
  }
  for (int u = 0; u < uSourceCount; u++) {
    int t = 2 * u;
    vec3 direction = texelFetch(uSources, ivec2(t % uSourceWidth, t / uSourceWidth), 0).xyz;
    float c = dot(d, direction);
    if (c <= 0.0) continue;
    vec3 power = texelFetch(uSources, ivec2((t + 1) % uSourceWidth, (t + 1) / uSourceWidth), 0).xyz;
    sum += lobeKernel(c) * power;
  }
  fragColor = vec4(sum, 1.0);
}
`;

/** Fraction of the lobe's half-maximum angle the prefiltered cube's texel spacing may reach. */
export const PREFILTER_TEXELS_PER_HALF_MAX = 8;
export const MIN_PREFILTER_SIZE = 32;
export const MAX_PREFILTER_SIZE = 256;

/**
 * Face size M of the prefiltered cube for a lobe: the smallest power of two from 32 whose
 * face-centre texel angle 2·atan(1/M) is at most half-max/8 (see the header), at most 256.
 */
export function prefilterFaceSize(lobe: SpecularLobe): number {
  const needed = 1 / Math.tan(lobeHalfMaxAngle(lobe) / (2 * PREFILTER_TEXELS_PER_HALF_MAX));
  let m = MIN_PREFILTER_SIZE;
  while (m < needed && m < MAX_PREFILTER_SIZE) m *= 2;
  return m;
}

/**
 * The raw radiance cube (design frame) for the corner sphere: `vec3 specularLight(vec3 world)`,
 * L(R⁻¹ω), read with the same lookup matrix as the model.
 */
export const specularLightGlsl = /* glsl */ `
uniform samplerCube uSpecularLight;
uniform mat3 uSpecularLookup;
uniform bool uSpecularOn;
vec3 specularLight(vec3 direction) {
  if (!uSpecularOn) return vec3(0.0);
  return textureLod(uSpecularLight, uSpecularLookup * direction, 0.0).rgb;
}
`;
