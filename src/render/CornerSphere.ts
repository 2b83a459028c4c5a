// The paper's bottom-right sphere (Fig. 2): the current environment's radiance L(ω) = Σ cᵢ Yᵢ(ω)
// shown at each point of a sphere in the direction of its normal, evaluated per fragment with the
// generated SH basis (shBasis.glsl.ts), under the viewport's display transform. It is seen with the
// main camera's orientation, so its lit side faces the way the light falls on the model.

import { GLSL3, Mesh, PerspectiveCamera, Scene, ShaderMaterial, SphereGeometry, Vector3, type Camera, type WebGLRenderer } from 'three';
import { MAX_SH_BANDS } from '../core/sh/basis.ts';
import { displayTransformGlsl } from './displayTransform.glsl.ts';
import { shBasisGlsl } from './shBasis.glsl.ts';
import { LIGHTING_UNIFORM_LENGTH } from './prtShading.glsl.ts';
import { lightingUniformArray, setLightingUniform } from './PrtMaterial.ts';

const vertexShader = /* glsl */ `
out vec3 vDirection;
void main() {
  vDirection = position; // unit sphere at the origin: the position is the normal
  gl_Position = projectionMatrix * modelViewMatrix * vec4(position, 1.0);
}
`;

const fragmentShader = /* glsl */ `
precision highp float;
${displayTransformGlsl}
uniform vec3 uLighting[${LIGHTING_UNIFORM_LENGTH}];
uniform int uCount;
in vec3 vDirection;
out vec4 fragColor;
${shBasisGlsl(MAX_SH_BANDS)}
void main() {
  float Y[${LIGHTING_UNIFORM_LENGTH}];
  shBasis(normalize(vDirection), Y);
  vec3 radiance = vec3(0.0);
  for (int i = 0; i < uCount; i++) radiance += uLighting[i] * Y[i];
  fragColor = vec4(displayTransform(radiance), 1.0);
}
`;

/** Size of the corner view as a fraction of the viewport's shorter side, and its margin (CSS px). */
const SIZE_FRACTION = 0.24;
const MAX_SIZE_PX = 200;
const MARGIN_PX = 12;

export class CornerSphere {
  private readonly scene = new Scene();
  private readonly camera = new PerspectiveCamera(20, 1, 0.1, 100);
  readonly material: ShaderMaterial;
  private readonly forward = new Vector3();

  constructor() {
    this.material = new ShaderMaterial({
      glslVersion: GLSL3,
      vertexShader,
      fragmentShader,
      uniforms: {
        uLighting: { value: lightingUniformArray() },
        uCount: { value: 0 },
        uExposureGain: { value: 1 },
      },
    });
    this.scene.add(new Mesh(new SphereGeometry(1, 64, 32), this.material));
  }

  setLighting(coefficients: ArrayLike<number>, bands: number): void {
    setLightingUniform(this.material.uniforms.uLighting.value as Vector3[], coefficients, bands);
    this.material.uniforms.uCount.value = bands * bands;
  }

  setExposure(exposure: number): void {
    this.material.uniforms.uExposureGain.value = 2 ** exposure;
  }

  /** The corner rectangle in CSS pixels from the bottom-left, for a viewport of the given size. */
  static rect(width: number, height: number): { x: number; y: number; size: number } {
    const size = Math.round(Math.min(MAX_SIZE_PX, SIZE_FRACTION * Math.min(width, height)));
    return { x: width - size - MARGIN_PX, y: MARGIN_PX, size };
  }

  /** Draws over the bottom-right corner of what the renderer has drawn, looking as `view` looks. */
  render(renderer: WebGLRenderer, view: Camera, width: number, height: number): void {
    const { x, y, size } = CornerSphere.rect(width, height);
    view.getWorldDirection(this.forward);
    // Distance so the unit sphere fills ~90% of the square: sin(half fov) = 1 / d.
    const distance = 1 / Math.sin((0.45 * this.camera.fov * Math.PI) / 180);
    this.camera.position.copy(this.forward).multiplyScalar(-distance);
    this.camera.quaternion.copy(view.quaternion);
    this.camera.updateMatrixWorld();
    const autoClear = renderer.autoClear;
    renderer.autoClear = false;
    renderer.setScissorTest(true);
    renderer.setScissor(x, y, size, size);
    renderer.setViewport(x, y, size, size);
    renderer.clearDepth();
    renderer.render(this.scene, this.camera);
    renderer.setScissorTest(false);
    renderer.setViewport(0, 0, width, height);
    renderer.autoClear = autoClear;
  }

  dispose(): void {
    this.material.dispose();
  }
}
