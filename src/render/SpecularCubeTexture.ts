// The specular light on the GPU (specularShading.glsl.ts): per solve, the source list goes into a
// float texture, the GPU sums it into the prefiltered cube (a half-float cube render target, one
// draw per face), and the raw radiance cube (design frame) is uploaded for the corner sphere.
// The uniforms are shared objects: a material that spreads `uniforms` (model) or
// `lightUniforms` (corner sphere) into its own sees every update without further calls.
// Cube faces are uploaded as CubeMap.ts stores them: our shaders sample with the world
// direction (WebGL's convention), not through three.js's mirrored environment-map path.

import {
  ClampToEdgeWrapping, CubeTexture, DataTexture, FloatType, GLSL3, HalfFloatType, LinearFilter, Matrix3, Mesh, NearestFilter,
  OrthographicCamera, PlaneGeometry, RGBAFormat, Scene, ShaderMaterial, Vector3, WebGLCubeRenderTarget, type IUniform, type WebGLRenderer,
} from 'three';
import type { Quaternion } from '../core/math/geometry.ts';
import type { CubeMap } from '../core/specular/CubeMap.ts';
import type { SpecularLighting } from '../core/specular/SpecularLighting.ts';
import { joinSources } from '../core/specular/specularSources.ts';
import { environmentLookupMatrix } from '../core/rotation/quaternion.ts';
import { MAX_SH_BANDS } from '../core/sh/basis.ts';
import {
  MIN_PREFILTER_SIZE, VIEW_TABLE_SIZE, lobeUniforms, packSources, prefilterFaceSize, prefilterFragmentShader, prefilterVertexShader,
} from './specularShading.glsl.ts';

export type UniformMap = Record<string, IUniform>;

/** Whether a specular light shows anything: lights, the lobe's view of an SH part, or a base. */
function hasHighlight(lighting: SpecularLighting): boolean {
  return lighting.sources.count > 0 || lighting.glossy !== undefined || (lighting.base?.count ?? 0) > 0;
}

/** The RGB cube as six RGBA float faces (three.js removed RGB float formats). */
export function cubeFacesRGBA(cube: CubeMap): Float32Array[] {
  const n = cube.size * cube.size;
  return Array.from({ length: 6 }, (_, f) => {
    const out = new Float32Array(4 * n);
    const base = 3 * f * n;
    for (let k = 0; k < n; k++) {
      out[4 * k] = cube.data[base + 3 * k];
      out[4 * k + 1] = cube.data[base + 3 * k + 1];
      out[4 * k + 2] = cube.data[base + 3 * k + 2];
      out[4 * k + 3] = 1;
    }
    return out;
  });
}

export class SpecularCubeTexture {
  /** For the model's material (specularRadianceGlsl). */
  readonly uniforms: UniformMap;
  /** For the corner sphere (specularLightGlsl). */
  readonly lightUniforms: UniformMap;
  /** The lighting shown (null: none), and what the last prefilter cost on the CPU side. */
  lighting: SpecularLighting | null = null;
  lastUploadMs = 0;
  private readonly lookup = new Matrix3();
  private readonly on: IUniform<boolean> = { value: false };
  private readonly lookupUniform: IUniform<Matrix3> = { value: this.lookup };
  private target: WebGLCubeRenderTarget | null = null;
  private readonly targets = new Map<number, WebGLCubeRenderTarget>();
  private sourcesTexture: DataTexture | null = null;
  private light: CubeTexture | null = null;
  private lightSize = 0;
  private readonly scene = new Scene();
  private readonly camera = new OrthographicCamera(-1, 1, 1, -1, 0, 1);
  private readonly prefilter: ShaderMaterial;

  constructor() {
    const lobe = lobeUniforms({ model: 'phong', shininess: 20 });
    const shared: UniformMap = {
      uLobeModel: { value: lobe.model },
      uLobeExponent: { value: lobe.exponent },
      uLobeScale: { value: lobe.scale },
      uLobeHalf: { value: lobe.half },
      uViewScale: { value: Array.from(lobe.viewTable) },
    };
    this.uniforms = {
      ...shared,
      uSpecularCube: { value: null },
      uSpecularLookup: this.lookupUniform,
      uSpecularColor: { value: new Vector3(0, 0, 0) },
      uSpecularOn: this.on,
    };
    this.lightUniforms = { uSpecularLight: { value: null }, uSpecularLookup: this.lookupUniform, uSpecularOn: this.on };
    this.prefilter = new ShaderMaterial({
      glslVersion: GLSL3,
      vertexShader: prefilterVertexShader,
      fragmentShader: prefilterFragmentShader,
      uniforms: {
        ...shared, uFace: { value: 0 }, uFaceSize: { value: 1 }, uSources: { value: null }, uSourceCount: { value: 0 }, uSourceWidth: { value: 1 },
        uGlossy: { value: Array.from({ length: MAX_SH_BANDS * MAX_SH_BANDS }, () => new Vector3()) }, uGlossyCount: { value: 0 },
      },
      depthTest: false,
      depthWrite: false,
    });
    const quad = new Mesh(new PlaneGeometry(2, 2), this.prefilter);
    quad.frustumCulled = false;
    this.scene.add(quad);
    this.setRotation([0, 0, 0, 1]);
  }

  /** Whether there is specular light to shade with. */
  get active(): boolean {
    return this.on.value;
  }

  /** Benchmarks: shading with the specular light (true: when there is one) or without it. */
  setShading(on: boolean): void {
    this.on.value = on && this.lighting !== null && hasHighlight(this.lighting);
  }

  /** Face size of the prefiltered cube now in use (0: none). */
  get prefilterSize(): number {
    return this.target?.width ?? 0;
  }

  /** The session rotation: only the lookup changes (the cube stays in the design frame). */
  setRotation(rotation: Quaternion): void {
    this.lookup.fromArray(environmentLookupMatrix(rotation));
  }

  /**
   * Shows a solved specular light (null or no lights: none). Renders the prefilter now; with
   * `preview` (while a stroke is being drawn) at the smallest size, a quarter of the texels or
   * fewer, since software WebGL pays for every texel × source.
   */
  update(renderer: WebGLRenderer, lighting: SpecularLighting | null, options: { preview?: boolean } = {}): void {
    const started = performance.now();
    this.lighting = lighting;
    const active = lighting !== null && hasHighlight(lighting);
    this.on.value = active;
    if (!lighting) return;
    this.setRotation(lighting.rotation);
    const u = this.uniforms;
    const lobe = lobeUniforms(lighting.material);
    u.uLobeModel.value = lobe.model;
    u.uLobeExponent.value = lobe.exponent;
    u.uLobeScale.value = lobe.scale;
    u.uLobeHalf.value = lobe.half;
    const table = u.uViewScale.value as number[];
    for (let k = 0; k < VIEW_TABLE_SIZE; k++) table[k] = lobe.viewTable[k];
    const ks = lighting.material.specular;
    (u.uSpecularColor.value as Vector3).set(ks[0], ks[1], ks[2]);
    if (!active) return;
    this.renderPrefilter(renderer, lighting, options.preview ? MIN_PREFILTER_SIZE : prefilterFaceSize(lighting.material));
    this.uploadLight(renderer, lighting.cube);
    this.lastUploadMs = performance.now() - started;
  }

  private renderPrefilter(renderer: WebGLRenderer, lighting: SpecularLighting, size: number): void {
    // One target per size, kept (the live preview and the final size alternate while painting).
    let target = this.targets.get(size);
    if (!target) {
      target = new WebGLCubeRenderTarget(size, {
        type: HalfFloatType, format: RGBAFormat, minFilter: LinearFilter, magFilter: LinearFilter,
        generateMipmaps: false, depthBuffer: false,
      });
      this.targets.set(size, target);
    }
    this.target = target;
    this.uniforms.uSpecularCube.value = target.texture;
    // A base environment's own sources are summed with the lights' (baseHighlight.ts).
    const sources = lighting.base ? joinSources(lighting.sources, lighting.base) : lighting.sources;
    const packed = packSources(sources);
    this.sourcesTexture?.dispose();
    this.sourcesTexture = new DataTexture(packed.data, packed.width, packed.height, RGBAFormat, FloatType);
    this.sourcesTexture.minFilter = this.sourcesTexture.magFilter = NearestFilter;
    this.sourcesTexture.generateMipmaps = false;
    this.sourcesTexture.needsUpdate = true;
    const p = this.prefilter.uniforms;
    p.uSources.value = this.sourcesTexture;
    p.uSourceCount.value = sources.count;
    p.uSourceWidth.value = packed.width;
    const glossy = lighting.glossy, slots = p.uGlossy.value as Vector3[];
    p.uGlossyCount.value = glossy ? glossy.bands * glossy.bands : 0;
    if (glossy) for (let i = 0; i < glossy.bands * glossy.bands; i++) slots[i].set(glossy.coefficients[3 * i], glossy.coefficients[3 * i + 1], glossy.coefficients[3 * i + 2]);
    p.uFaceSize.value = size;
    const previous = renderer.getRenderTarget();
    const previousFace = renderer.getActiveCubeFace();
    const previousLevel = renderer.getActiveMipmapLevel();
    for (let face = 0; face < 6; face++) {
      p.uFace.value = face;
      renderer.setRenderTarget(target, face);
      renderer.render(this.scene, this.camera);
    }
    renderer.setRenderTarget(previous, previousFace, previousLevel);
  }

  private uploadLight(renderer: WebGLRenderer, cube: CubeMap): void {
    const faces = cubeFacesRGBA(cube);
    if (!this.light || this.lightSize !== cube.size) {
      this.lightSize = cube.size;
      this.light?.dispose();
      const linear = renderer.extensions.has('OES_texture_float_linear');
      const images = faces.map((data) => new DataTexture(data, cube.size, cube.size, RGBAFormat, FloatType));
      this.light = new CubeTexture(images as unknown as HTMLImageElement[], undefined, ClampToEdgeWrapping, ClampToEdgeWrapping,
        linear ? LinearFilter : NearestFilter, linear ? LinearFilter : NearestFilter, RGBAFormat, FloatType);
      this.light.generateMipmaps = false;
      this.light.flipY = false;
      this.lightUniforms.uSpecularLight.value = this.light;
    } else {
      (this.light.image as unknown as DataTexture[]).forEach((image, f) => { (image.image.data as Float32Array).set(faces[f]); });
    }
    this.light.needsUpdate = true;
  }

  dispose(): void {
    for (const target of this.targets.values()) target.dispose();
    this.sourcesTexture?.dispose();
    this.light?.dispose();
    this.prefilter.dispose();
  }
}
