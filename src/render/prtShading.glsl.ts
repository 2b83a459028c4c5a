// PRT diffuse shading on the GPU (Sloan et al. 2002; the paper's I(r) = Σᵢ cᵢ pᵢʳ, §4.1): each
// vertex's outgoing radiance is albedo ⊙ Σᵢ Tᵢ cᵢ, with Tᵢ fetched from the packed transfer
// texture (transferTexture.ts) by gl_VertexID and cᵢ a vec3 uniform array of MAX_SH_BANDS² entries
// (zero past the solved bands). The fragment shader applies the display transform and, with
// "Show strokes", hatches painted vertices in their target colour; the selected stroke's region
// gets a light cross-hatch and an outline along the 0.5 level of its interpolated mark, about
// two pixels wide whatever the zoom (fwidth), shown even when strokes are not.
// The specular part (specularShading.glsl.ts) is added per fragment on top of the per-vertex
// diffuse radiance: total = diffuse + S(x, n, eye), with x and n interpolated from the vertices
// (world = model coordinates: the model is drawn untransformed) and the eye the camera, so the
// highlight moves over the surface as the camera moves while the diffuse shading stays.

import { MAX_SH_BANDS, shCount } from '../core/sh/basis.ts';
import { displayTransformGlsl } from './displayTransform.glsl.ts';
import { specularRadianceGlsl } from './specularShading.glsl.ts';

/** Length of the lighting uniform array: every coefficient the project supports. */
export const LIGHTING_UNIFORM_LENGTH = shCount(MAX_SH_BANDS);

export const prtVertexShader = /* glsl */ `
precision highp float;
precision highp int;
precision highp sampler2D;
uniform sampler2D uTransfer;
uniform int uTransferWidth;
uniform int uTexelsPerVertex;
uniform vec3 uLighting[${LIGHTING_UNIFORM_LENGTH}];
uniform vec3 uAlbedo;
in vec4 paintMark; // rgb: painted target radiance, a: 1 where a stroke paints this vertex
in float selectMark; // 1 where the selected stroke paints this vertex
out vec3 vRadiance;
out vec4 vMark;
out float vSelect;
out vec3 vPosition; // world
out vec3 vNormal; // world, unnormalised
void main() {
  vec3 sum = vec3(0.0);
  int first = gl_VertexID * uTexelsPerVertex;
  for (int k = 0; k < uTexelsPerVertex; k++) {
    int t = first + k;
    vec4 transfer = texelFetch(uTransfer, ivec2(t % uTransferWidth, t / uTransferWidth), 0);
    int i = 4 * k;
    sum += transfer.x * uLighting[i] + transfer.y * uLighting[i + 1] + transfer.z * uLighting[i + 2] + transfer.w * uLighting[i + 3];
  }
  vRadiance = uAlbedo * sum;
  vMark = paintMark;
  vSelect = selectMark;
  vec4 world = modelMatrix * vec4(position, 1.0);
  vPosition = world.xyz;
  vNormal = mat3(modelMatrix) * normal; // rigid placement only (the viewport never scales the model)
  gl_Position = projectionMatrix * viewMatrix * world;
}
`;

/** Hatching: diagonal screen-space stripes, a dark rule then a band of the stroke's own colour. */
export const prtFragmentShader = /* glsl */ `
precision highp float;
${displayTransformGlsl}
uniform bool uShowStrokes;
in vec3 vRadiance;
in vec4 vMark;
in float vSelect;
in vec3 vPosition;
in vec3 vNormal;
out vec4 fragColor;
${specularRadianceGlsl}
const vec3 SELECTION = vec3(0.55, 0.95, 1.0); // display-encoded: a light cyan no stroke colour hides
void main() {
  vec3 color = displayTransform(vRadiance + specularRadiance(vPosition, vNormal, cameraPosition));
  float selectWidth = fwidth(vSelect); // outside any branch: derivatives need uniform control flow
  if (uShowStrokes && vMark.a > 0.5) {
    float s = fract((gl_FragCoord.x + gl_FragCoord.y) / 9.0);
    vec3 stroke = displayTransform(vMark.rgb / max(vMark.a, 1e-6));
    if (s < 0.16) color = mix(color, vec3(0.05), 0.85);
    else if (s < 0.5) color = stroke;
  }
  if (vSelect > 0.0) {
    float across = fract((gl_FragCoord.x - gl_FragCoord.y) / 7.0);
    if (vSelect >= 0.5 && across < 0.22) color = mix(color, SELECTION, 0.7);
    float edge = abs(vSelect - 0.5) / max(selectWidth, 1e-6);
    color = mix(color, SELECTION, 1.0 - smoothstep(0.6, 1.4, edge));
  }
  fragColor = vec4(color, 1.0);
}
`;
