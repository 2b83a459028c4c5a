// The path-traced preview (paper Fig. 1d): the model under the designed environment — the very
// lat-long map Export writes — rendered progressively by three-gpu-pathtracer (a BVH path tracer in
// WebGL2 fragment shaders, on three-mesh-bvh), with the session's material as
// pathTracerMaterial.ts maps it. Each `sample()` traces one tile of one sample per pixel into the
// tracer's float target (the running mean); `draw()` blends that target over the canvas through the
// real-time view's display transform (pathTracedDisplay.glsl.ts).
//
// three-gpu-pathtracer 0.0.28 marks its WebGL class deprecated in favour of a WebGPU one; the app
// renders with WebGL2 (and WebGPU is not in every browser the app runs in), so the WebGL class it is.

import {
  DataTexture, DoubleSide, EquirectangularReflectionMapping, FloatType, GLSL3, LinearFilter, Mesh, MeshPhysicalMaterial, RGBAFormat,
  NormalBlending, Scene, ShaderMaterial, type BufferGeometry, type PerspectiveCamera, type WebGLRenderer,
} from 'three';
import { FullScreenQuad } from 'three/examples/jsm/postprocessing/Pass.js';
import { WebGLPathTracer } from 'three-gpu-pathtracer';
import type { RGBImage } from '../core/specular/cubeLayouts.ts';
import type { PathTracerMaterial } from './pathTracerMaterial.ts';
import { pathTracedDisplayFragmentShader } from './pathTracedDisplay.glsl.ts';
import { fullScreenVertexShader } from './fullScreenQuad.glsl.ts';

/**
 * Path segments traced from the eye (three-gpu-pathtracer's `bounces`): 2 is the camera ray's hit
 * lit by the environment, shadows and all, plus the light of a second hit its scattered ray may
 * meet (one bounce of interreflection; measured 3–6 % brighter than the real-time view's shadowed
 * transfer on the bunny's back); each more adds a bounce.
 */
export const PATH_TRACED_BOUNCES = 2;

/** The lat-long image as an RGBA float texture that the tracer reads the way three.js reads an HDR file. */
function environmentTexture(image: RGBImage): DataTexture {
  const { width, height, data } = image;
  const rgba = new Float32Array(4 * width * height);
  for (let i = 0; i < width * height; i++) {
    rgba[4 * i] = data[3 * i]; rgba[4 * i + 1] = data[3 * i + 1]; rgba[4 * i + 2] = data[3 * i + 2]; rgba[4 * i + 3] = 1;
  }
  const texture = new DataTexture(rgba, width, height, RGBAFormat, FloatType);
  texture.mapping = EquirectangularReflectionMapping;
  // Row 0 is the top (+Y) of a lat-long file, as three.js's HDRLoader leaves its textures.
  texture.flipY = true;
  texture.magFilter = LinearFilter;
  texture.minFilter = LinearFilter;
  texture.needsUpdate = true;
  return texture;
}

export class PathTracedPreview {
  private readonly tracer: WebGLPathTracer;
  private readonly scene = new Scene();
  private readonly surface = new MeshPhysicalMaterial({ metalness: 0, side: DoubleSide });
  private mesh: Mesh | null = null;
  private environment: DataTexture | null = null;
  private readonly display: ShaderMaterial;
  private readonly quad: FullScreenQuad;

  constructor(private readonly renderer: WebGLRenderer) {
    this.tracer = new WebGLPathTracer(renderer);
    this.tracer.bounces = PATH_TRACED_BOUNCES;
    // Drawn by `draw` below, with no delay, fade or raster fallback of the tracer's own.
    this.tracer.renderToCanvas = false;
    this.tracer.rasterizeScene = false;
    this.tracer.renderDelay = 0;
    this.tracer.minSamples = 0;
    this.tracer.fadeDuration = 0;
    this.display = new ShaderMaterial({
      glslVersion: GLSL3,
      vertexShader: fullScreenVertexShader,
      fragmentShader: pathTracedDisplayFragmentShader,
      uniforms: { uRender: { value: null }, uExposureGain: { value: 1 } },
      transparent: true,
      blending: NormalBlending,
      depthTest: false,
      depthWrite: false,
    });
    this.quad = new FullScreenQuad(this.display);
    this.scene.environment = null;
    this.scene.background = null;
  }

  /** Samples per pixel so far (whole samples once every tile of one is traced). */
  get samples(): number {
    return Math.floor(this.tracer.samples);
  }

  /** The model to trace (the viewport's geometry, shared); builds its BVH. */
  setGeometry(geometry: BufferGeometry, camera: PerspectiveCamera): void {
    if (this.mesh) this.scene.remove(this.mesh);
    this.mesh = new Mesh(geometry, this.surface);
    this.scene.add(this.mesh);
    this.tracer.setScene(this.scene, camera);
  }

  setMaterial(material: PathTracerMaterial): void {
    this.surface.color.setRGB(...material.color);
    this.surface.roughness = material.roughness;
    this.surface.ior = material.ior;
    this.surface.specularIntensity = material.specularIntensity;
    this.surface.specularColor.setRGB(...material.specularColor);
    if (this.mesh) this.tracer.updateMaterials();
  }

  /** The environment, a lat-long image in docs/conventions.md's layout (world frame). */
  setEnvironment(image: RGBImage): void {
    this.environment?.dispose();
    this.environment = environmentTexture(image);
    this.scene.environment = this.environment;
    if (this.mesh) this.tracer.updateEnvironment();
  }

  setExposure(ev: number): void {
    this.display.uniforms.uExposureGain.value = 2 ** ev;
  }

  /** Starts over from no samples, seen from `camera` as it is now. */
  restart(camera: PerspectiveCamera): void {
    camera.updateMatrixWorld();
    this.tracer.setCamera(camera);
  }

  /** Traces the next tile (at the renderer's drawing-buffer size) into the render so far. */
  sample(): void {
    if (this.mesh && this.environment) this.tracer.renderSample();
  }

  /** Blends the render so far over the whole drawing buffer as drawn (alpha: the model's coverage). */
  draw(): void {
    this.display.uniforms.uRender.value = this.tracer.target.texture;
    const autoClear = this.renderer.autoClear;
    this.renderer.autoClear = false;
    this.quad.render(this.renderer);
    this.renderer.autoClear = autoClear;
  }

  /**
   * The render so far as linear radiance, row 0 at the top (0 where no surface was hit), and its
   * coverage (alpha: 1 on the model, 0 on the background, between on its edges).
   */
  readRadiance(): { image: RGBImage; alpha: Float32Array } {
    const target = this.tracer.target;
    const { width, height } = target;
    const rgba = new Float32Array(4 * width * height);
    this.renderer.readRenderTargetPixels(target, 0, 0, width, height, rgba);
    const data = new Float32Array(3 * width * height), alpha = new Float32Array(width * height);
    for (let y = 0; y < height; y++) {
      const from = (height - 1 - y) * width; // GL rows run bottom-up
      for (let x = 0; x < width; x++) {
        const i = 4 * (from + x), o = y * width + x;
        data[3 * o] = rgba[i]; data[3 * o + 1] = rgba[i + 1]; data[3 * o + 2] = rgba[i + 2];
        alpha[o] = Math.min(1, Math.max(0, rgba[i + 3]));
      }
    }
    return { image: { width, height, data }, alpha };
  }

  dispose(): void {
    this.tracer.dispose();
    this.environment?.dispose();
    this.surface.dispose();
    this.display.dispose();
    this.quad.dispose();
  }
}
