// The viewport's PRT material (prtShading.glsl.ts): transfer texture + lighting uniforms, and the
// specular light's shared uniforms (SpecularCubeTexture.ts), which it reads without copies.

import { GLSL3, ShaderMaterial, Vector3, type DataTexture } from 'three';
import { displayUniforms } from './displayTransform.glsl.ts';
import type { Vec3 } from '../core/math/geometry.ts';
import { LIGHTING_UNIFORM_LENGTH, prtFragmentShader, prtVertexShader } from './prtShading.glsl.ts';
import { packTransfer, transferTexture, TRANSFER_TEXTURE_WIDTH } from './transferTexture.ts';
import type { UniformMap } from './SpecularCubeTexture.ts';

/** Writes bands²·3 coefficient-major RGB coefficients into a vec3 uniform array, zeroing the rest. */
export function setLightingUniform(target: Vector3[], coefficients: ArrayLike<number>, bands: number): void {
  const n = Math.min(bands * bands, target.length);
  for (let i = 0; i < target.length; i++) {
    if (i < n) target[i].set(coefficients[3 * i], coefficients[3 * i + 1], coefficients[3 * i + 2]);
    else target[i].set(0, 0, 0);
  }
}

export function lightingUniformArray(): Vector3[] {
  return Array.from({ length: LIGHTING_UNIFORM_LENGTH }, () => new Vector3());
}

export class PrtMaterial extends ShaderMaterial {
  private texture: DataTexture | null = null;

  constructor(specularUniforms: UniformMap) {
    super({
      glslVersion: GLSL3,
      vertexShader: prtVertexShader,
      fragmentShader: prtFragmentShader,
      uniforms: {
        uTransfer: { value: null },
        uTransferWidth: { value: 1 },
        uTexelsPerVertex: { value: 0 },
        uLighting: { value: lightingUniformArray() },
        uAlbedo: { value: new Vector3(0.8, 0.8, 0.8) },
        ...displayUniforms(),
        uShowStrokes: { value: true },
        ...specularUniforms,
      },
    });
  }

  /** The GPU's MAX_TEXTURE_SIZE; the viewport sets it once its renderer exists. */
  maxTextureSize = TRANSFER_TEXTURE_WIDTH;

  /** Uploads V·bands² transfer values (vertex-major); throws when the GPU cannot hold them. */
  setTransfer(transfer: Float32Array, bands: number, vertexCount: number): void {
    const packed = packTransfer(transfer, bands, vertexCount, this.maxTextureSize);
    this.texture?.dispose();
    this.texture = transferTexture(packed);
    this.uniforms.uTransfer.value = this.texture;
    this.uniforms.uTransferWidth.value = packed.width;
    this.uniforms.uTexelsPerVertex.value = packed.texelsPerVertex;
  }

  setLighting(coefficients: ArrayLike<number>, bands: number): void {
    setLightingUniform(this.uniforms.uLighting.value as Vector3[], coefficients, bands);
  }

  setAlbedo(albedo: Vec3): void {
    (this.uniforms.uAlbedo.value as Vector3).set(albedo[0], albedo[1], albedo[2]);
  }

  setExposure(exposure: number): void {
    this.uniforms.uExposureGain.value = 2 ** exposure;
  }

  setShowStrokes(show: boolean): void {
    this.uniforms.uShowStrokes.value = show;
  }

  get showStrokes(): boolean {
    return this.uniforms.uShowStrokes.value as boolean;
  }

  override dispose(): void {
    this.texture?.dispose();
    super.dispose();
  }
}
