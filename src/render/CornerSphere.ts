// The paper's bottom-right sphere (Fig. 2): the current environment's radiance L(ω) = Σ cᵢ Yᵢ(ω)
// shown at each point of a sphere in the direction of its normal, evaluated per fragment with the
// generated SH basis (shBasis.glsl.ts), under the viewport's display transform. It is seen with the
// main camera's orientation, so its lit side faces the way the light falls on the model. The
// specular light is added in the same direction, L(ω) = Σ cᵢ Yᵢ(ω) + L_spec(R⁻¹ω) (the raw radiance
// cube of SpecularCubeTexture.ts), so painted highlights show there as the lights they made.

import { GLSL3, Mesh, PerspectiveCamera, Scene, ShaderMaterial, SphereGeometry, Vector3, type Camera, type WebGLRenderer } from 'three';
import { MAX_SH_BANDS } from '../core/sh/basis.ts';
import { displayTransformGlsl } from './displayTransform.glsl.ts';
import { shBasisGlsl } from './shBasis.glsl.ts';
import { LIGHTING_UNIFORM_LENGTH } from './prtShading.glsl.ts';
import { lightingUniformArray, setLightingUniform } from './PrtMaterial.ts';
import { specularLightGlsl } from './specularShading.glsl.ts';
import type { UniformMap } from './SpecularCubeTexture.ts';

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
${specularLightGlsl}
void main() {
  float Y[${LIGHTING_UNIFORM_LENGTH}];
  vec3 direction = normalize(vDirection);
  shBasis(direction, Y);
  vec3 radiance = specularLight(direction);
  for (int i = 0; i < uCount; i++) radiance += uLighting[i] * Y[i];
  fragColor = vec4(displayTransform(radiance), 1.0);
}
`;

/** Size of the corner view as a fraction of the viewport's shorter side, and its margin (CSS px). */
const SIZE_FRACTION = 0.24;
const MAX_SIZE_PX = 200;
const MARGIN_PX = 12;
/** The corner camera's vertical field of view (degrees); the sphere spans 90% of it. */
const FOV_DEGREES = 20;
const HALF_ANGLE = (0.45 * FOV_DEGREES * Math.PI) / 180;
/** Camera distance so the unit sphere's silhouette is seen at HALF_ANGLE: sin(angle) = 1 / d. */
const DISTANCE = 1 / Math.sin(HALF_ANGLE);

export class CornerSphere {
  private readonly scene = new Scene();
  /**
   * The silhouette's radius in the square's normalised coordinates (±1 at its edges): the
   * silhouette is seen HALF_ANGLE off the axis, the edges fov/2 off it, so r = tan(0.45 fov) / tan(fov/2).
   */
  static readonly SILHOUETTE_RADIUS = Math.tan(HALF_ANGLE) / Math.tan((FOV_DEGREES * Math.PI) / 360);
  readonly camera = new PerspectiveCamera(FOV_DEGREES, 1, 0.1, 100);
  readonly material: ShaderMaterial;
  private readonly forward = new Vector3();

  constructor(specularUniforms: UniformMap = {}) {
    this.material = new ShaderMaterial({
      glslVersion: GLSL3,
      vertexShader,
      fragmentShader,
      uniforms: {
        uLighting: { value: lightingUniformArray() },
        uCount: { value: 0 },
        uExposureGain: { value: 1 },
        ...specularUniforms,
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

  /**
   * The corner sphere's normalised coordinates of a client position: centre 0, x right, y up, ±1
   * at the square's edges (the silhouette at SILHOUETTE_RADIUS); null outside the square unless
   * `anywhere`. `canvas` is the viewport canvas's client rectangle.
   */
  static normalisedPoint(clientX: number, clientY: number, canvas: { left: number; top: number; width: number; height: number }, anywhere = false): [number, number] | null {
    const { x, y, size } = CornerSphere.rect(canvas.width, canvas.height);
    const half = size / 2;
    const centreX = canvas.left + x + half;
    const centreY = canvas.top + canvas.height - y - half; // rect() counts from the bottom
    const nx = (clientX - centreX) / half, ny = (centreY - clientY) / half;
    if (!anywhere && (Math.abs(nx) > 1 || Math.abs(ny) > 1)) return null;
    return [nx, ny];
  }

  /**
   * Trackball coordinates (src/core/rotation/trackball.ts, radius 1) of a point of the square: the
   * x, y of the sphere point seen there, in view axes and sphere radii. The corner camera is a
   * perspective one (about 6.4 radii away), so this is where its ray through the point meets the
   * sphere, not the square's coordinates scaled: then the trackball's lift z = √(1 − x² − y²)
   * is that very point (within 45° of the view axis, where the lift is the sphere), and the light
   * under the cursor follows it exactly. Off the silhouette the square's coordinates are scaled to
   * meet it continuously (the trackball's hyperbolic sheet takes over there).
   */
  static trackballCoordinates(point: readonly [number, number]): [number, number] {
    const t = Math.tan((FOV_DEGREES * Math.PI) / 360);
    // The ray from the camera at (0, 0, D) along u = (x t, y t, −1): |o + s u|² = 1.
    const ux = point[0] * t, uy = point[1] * t;
    const u2 = ux * ux + uy * uy + 1;
    const discriminant = DISTANCE * DISTANCE - u2 * (DISTANCE * DISTANCE - 1);
    if (discriminant >= 0) {
      const s = (DISTANCE - Math.sqrt(discriminant)) / u2;
      return [s * ux, s * uy];
    }
    const scale = Math.sqrt(1 - 1 / (DISTANCE * DISTANCE)) / CornerSphere.SILHOUETTE_RADIUS;
    return [point[0] * scale, point[1] * scale];
  }

  /** Puts the corner camera where it sees the unit sphere as `view` would, filling ~90% of the square. */
  placeCamera(view: Camera): void {
    view.getWorldDirection(this.forward);
    this.camera.position.copy(this.forward).multiplyScalar(-DISTANCE);
    this.camera.quaternion.copy(view.quaternion);
    this.camera.updateMatrixWorld();
  }

  /** Draws over the bottom-right corner of what the renderer has drawn, looking as `view` looks. */
  render(renderer: WebGLRenderer, view: Camera, width: number, height: number): void {
    const { x, y, size } = CornerSphere.rect(width, height);
    this.placeCamera(view);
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
