// The photograph behind the model: a half-float texture of its linear radiance drawn into the
// plate's frame of the viewport (plateFrame.ts) before the model, through the display transform.

import { DataTexture, DataUtils, GLSL3, HalfFloatType, LinearFilter, RGBAFormat, ShaderMaterial, type WebGLRenderer } from 'three';
import { FullScreenQuad } from 'three/examples/jsm/postprocessing/Pass.js';
import type { RGBImage } from '../core/specular/cubeLayouts.ts';
import { displayUniforms } from './displayTransform.glsl.ts';
import { backgroundPlateFragmentShader } from './backgroundPlate.glsl.ts';
import { fullScreenVertexShader } from './fullScreenQuad.glsl.ts';

export class BackgroundPlate {
  private readonly material = new ShaderMaterial({
    glslVersion: GLSL3,
    vertexShader: fullScreenVertexShader,
    fragmentShader: backgroundPlateFragmentShader,
    uniforms: { uPlate: { value: null }, uPlateGain: { value: 1 }, ...displayUniforms() },
    depthTest: false,
    depthWrite: false,
  });
  private readonly quad = new FullScreenQuad(this.material);
  private texture_: DataTexture | null = null;
  /** The plate shown (null: none), in pixels. */
  image: RGBImage | null = null;

  /** Shows `image` (linear RGB, row 0 at the top; null removes the plate). */
  setImage(image: RGBImage | null): void {
    this.texture_?.dispose();
    this.texture_ = null;
    this.image = image;
    if (image) {
      const { width, height, data } = image;
      const half = new Uint16Array(4 * width * height);
      const one = DataUtils.toHalfFloat(1);
      for (let p = 0; p < width * height; p++) {
        half[4 * p] = DataUtils.toHalfFloat(data[3 * p]);
        half[4 * p + 1] = DataUtils.toHalfFloat(data[3 * p + 1]);
        half[4 * p + 2] = DataUtils.toHalfFloat(data[3 * p + 2]);
        half[4 * p + 3] = one;
      }
      this.texture_ = new DataTexture(half, width, height, RGBAFormat, HalfFloatType);
      this.texture_.magFilter = LinearFilter;
      this.texture_.minFilter = LinearFilter;
      this.texture_.needsUpdate = true;
    }
    this.material.uniforms.uPlate.value = this.texture_;
  }

  /** EV: the plate's radiance is its pixel value × 2^exposure. */
  setPlateExposure(exposure: number): void {
    this.material.uniforms.uPlateGain.value = 2 ** exposure;
  }

  /** The viewport's exposure (the display transform's gain, as the model's). */
  setExposure(exposure: number): void {
    this.material.uniforms.uExposureGain.value = 2 ** exposure;
  }

  /** Draws linear radiance (a float target) rather than display code values (displayTransform.glsl.ts). */
  setLinearOutput(on: boolean): void {
    this.material.uniforms.uLinearOutput.value = on;
  }

  /** The plate's texture (null: none) and its gains, for the shadow catcher that shows it darkened. */
  get texture(): DataTexture | null {
    return this.texture_;
  }

  get plateGain(): number {
    return this.material.uniforms.uPlateGain.value as number;
  }

  get exposureGain(): number {
    return this.material.uniforms.uExposureGain.value as number;
  }

  /** Draws the plate into the renderer's current viewport. */
  draw(renderer: WebGLRenderer): void {
    if (this.texture_) this.quad.render(renderer);
  }
}
