// The 3D view: a WebGL2 renderer drawing the model with the PRT material, the corner sphere over
// the bottom-right corner, and the brush cursor; an orbit camera; rendering on demand.
// Mouse (OrbitControls): right-drag or Alt+left-drag orbits, middle-drag or Shift+right-drag pans,
// the wheel zooms; a left-drag without Alt belongs to the active tool (see DiffuseBrushTool).
// The specular light (SpecularCubeTexture.ts) is shared by the model's material and the corner
// sphere; a camera flight (CameraFlight.ts) takes the camera back to a specular stroke's view.
// While tracing (setTracing), the model is drawn by the path-traced preview (PathTracedPreview.ts)
// instead, a tile a frame, frames coming until it has MAX_TRACED_SAMPLES samples.

import {
  Box3, BufferAttribute, BufferGeometry, Color, FloatType, LinearSRGBColorSpace, MOUSE, Mesh, PerspectiveCamera, Scene, Sphere, UnsignedByteType, Vector3, WebGLRenderTarget, WebGLRenderer,
} from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';
import type { TriangleMesh } from '../core/mesh/TriangleMesh.ts';
import { PrtMaterial } from './PrtMaterial.ts';
import { CornerSphere } from './CornerSphere.ts';
import { BrushCursor } from './BrushCursor.ts';
import { StrokeOverlay } from './StrokeOverlay.ts';
import { SurfacePicker } from './SurfacePicker.ts';
import { FRAMING_DIRECTION, FRAMING_MARGIN } from './framing.ts';
import { SpecularCubeTexture } from './SpecularCubeTexture.ts';
import { CameraFlight } from './CameraFlight.ts';
import { FrameBatch } from './FrameBatch.ts';
import type { PathTracedPreview } from './PathTracedPreview.ts';
import type { SpecularLighting } from '../core/specular/SpecularLighting.ts';
import type { Quaternion } from '../core/math/geometry.ts';
import type { PaintingView } from '../core/strokes/paintingView.ts';
import type { RGBImage } from '../core/specular/cubeLayouts.ts';
import { DEFAULT_FOV } from '../core/formats/Session.ts';
import { plateFrame, viewFieldOfView, type Rect } from '../core/compositing/plateFrame.ts';
import { BackgroundPlate } from './BackgroundPlate.ts';
import { ShadowCatcherMesh } from './ShadowCatcherMesh.ts';

/** Background, as the sRGB code values the page's CSS uses for the viewport (#2a2d33). */
export const VIEWPORT_BACKGROUND_SRGB = [0x2a, 0x2d, 0x33] as const;

/** Samples per pixel at which the path-traced preview stops (noise well under the display's steps). */
export const MAX_TRACED_SAMPLES = 1024;

export interface ModelView {
  geometry: BufferGeometry;
  picker: SurfacePicker;
  overlay: StrokeOverlay;
  /** Bounding-sphere radius: the model's size, for brush radius and camera distances. */
  size: number;
}

export interface CameraPose {
  position: [number, number, number];
  target: [number, number, number];
}

export class Viewport {
  readonly renderer: WebGLRenderer;
  readonly camera = new PerspectiveCamera(DEFAULT_FOV, 1, 0.01, 100);
  readonly controls: OrbitControls;
  readonly specular = new SpecularCubeTexture();
  readonly material = new PrtMaterial(this.specular.uniforms);
  readonly corner = new CornerSphere(this.specular.lightUniforms);
  readonly flight: CameraFlight;
  readonly cursor = new BrushCursor();
  /** The photograph behind the model (setPlate), drawn into its frame before the model. */
  readonly plate = new BackgroundPlate();
  /** Vertical field of view, degrees: of the plate's frame when there is a plate, else of the view. */
  private frameFov = DEFAULT_FOV;
  /** The ground that catches the model's shadow on the plate (setShadowCatcher), or none. */
  private catcher: ShadowCatcherMesh | null = null;
  private readonly scene = new Scene();
  private model: { mesh: Mesh; view: ModelView } | null = null;
  private readonly frame = new FrameBatch(() => this.render());
  private traced: PathTracedPreview | null = null;
  private tracing = false;
  private width = 1;
  private height = 1;
  /** Called after every frame drawn (the app uses it to refresh the panorama lazily, tests to wait). */
  onRendered: (() => void) | null = null;

  constructor(readonly canvas: HTMLCanvasElement) {
    // preserveDrawingBuffer: the canvas can be read back (screenshots, pixel checks) at any time.
    this.renderer = new WebGLRenderer({ canvas, antialias: true, preserveDrawingBuffer: true });
    this.material.maxTextureSize = this.renderer.capabilities.maxTextureSize;
    // The shaders write display-encoded values themselves (displayTransform.glsl.ts).
    this.renderer.outputColorSpace = LinearSRGBColorSpace;
    const [r, g, b] = VIEWPORT_BACKGROUND_SRGB;
    // With a linear output, the clear colour's linear components are written as they are.
    this.renderer.setClearColor(new Color().setRGB(r / 255, g / 255, b / 255, LinearSRGBColorSpace));
    this.renderer.setPixelRatio(Math.min(window.devicePixelRatio || 1, 2));
    this.scene.add(this.cursor.object);

    this.controls = new OrbitControls(this.camera, canvas);
    this.controls.mouseButtons = { LEFT: MOUSE.ROTATE, MIDDLE: MOUSE.PAN, RIGHT: MOUSE.ROTATE };
    this.controls.enableDamping = false;
    this.controls.zoomToCursor = true;
    this.controls.addEventListener('change', () => this.requestRender());
    // OrbitControls writes `cursor: auto` on the canvas when it connects; the stylesheet's cursors
    // (crosshair to paint, grab over a stroke or the corner sphere) need it gone.
    canvas.style.removeProperty('cursor');
    this.flight = new CameraFlight(this.camera, this.controls);

    new ResizeObserver(() => this.resize()).observe(canvas);
    this.resize();
  }

  /** Replaces the model; its transfer, lighting and marks are set separately. */
  setModel(mesh: TriangleMesh): ModelView {
    if (this.model) {
      this.scene.remove(this.model.mesh);
      this.model.view.geometry.dispose();
    }
    const geometry = new BufferGeometry();
    geometry.setAttribute('position', new BufferAttribute(mesh.positions, 3));
    geometry.setAttribute('normal', new BufferAttribute(mesh.normals, 3)); // the specular shading's
    geometry.setIndex(new BufferAttribute(mesh.indices, 1));
    geometry.computeBoundingSphere();
    const vertexCount = mesh.positions.length / 3;
    const overlay = new StrokeOverlay(geometry, vertexCount);
    const picker = new SurfacePicker(geometry);
    const object = new Mesh(geometry, this.material);
    object.frustumCulled = false;
    this.scene.add(object);
    const view = { geometry, picker, overlay, size: geometry.boundingSphere!.radius };
    this.model = { mesh: object, view };
    this.requestRender();
    return view;
  }

  /** Frames the camera on the model's bounding box, seen from the front and a little above. */
  frameModel(): void {
    if (!this.model) return;
    const box = new Box3().setFromBufferAttribute(this.model.view.geometry.getAttribute('position') as BufferAttribute);
    const sphere = box.getBoundingSphere(new Sphere());
    const radius = Math.max(sphere.radius, 1e-6);
    const distance = (FRAMING_MARGIN * radius) / Math.sin((this.camera.fov * Math.PI) / 360);
    const direction = new Vector3(...FRAMING_DIRECTION).normalize();
    this.setPose({
      target: [sphere.center.x, sphere.center.y, sphere.center.z],
      position: sphere.center.clone().addScaledVector(direction, distance).toArray() as [number, number, number],
    });
  }

  getPose(): CameraPose {
    return {
      position: this.camera.position.toArray() as [number, number, number],
      target: this.controls.target.toArray() as [number, number, number],
    };
  }

  setPose(pose: CameraPose): void {
    this.camera.position.fromArray(pose.position);
    this.controls.target.fromArray(pose.target);
    const radius = this.model?.view.size ?? 1;
    this.controls.minDistance = radius * 0.05;
    this.controls.maxDistance = radius * 40;
    this.controls.update();
    this.requestRender();
  }

  /** The camera now, as the view a stroke started now is painted from. */
  paintingView(): PaintingView {
    return this.flight.current();
  }

  /** Flies the camera to `view` (CameraFlight); resolves true when there. */
  flyTo(view: PaintingView): Promise<boolean> {
    return this.flight.flyTo(view);
  }

  /** Shows a solved specular light (null: none); `preview` prefilters coarsely (live painting). */
  setSpecular(lighting: SpecularLighting | null, options: { preview?: boolean } = {}): void {
    this.specular.update(this.renderer, lighting, options);
    this.requestRender();
  }

  /** Turns the shown specular light (the cube stays in the design frame; only its lookup turns). */
  setSpecularRotation(rotation: Quaternion): void {
    this.specular.setRotation(rotation);
    this.requestRender();
  }

  /**
   * The path-traced preview, loaded and made on first use (three-gpu-pathtracer is a chunk of its
   * own, fetched then; its shaders compile at the first sample).
   */
  async pathTraced(): Promise<PathTracedPreview> {
    if (!this.traced) {
      const { PathTracedPreview } = await import('./PathTracedPreview.ts');
      this.traced ??= new PathTracedPreview(this.renderer);
    }
    return this.traced;
  }

  /** The path-traced preview if it has been made (pathTraced). */
  get tracedPreview(): PathTracedPreview | null {
    return this.traced;
  }

  /** Shows the path-traced preview in place of the real-time model (true), or the real-time view. */
  setTracing(on: boolean): void {
    this.tracing = on && this.traced !== null;
    this.requestRender();
  }

  /** Draws a frame now (the benchmark times it); normally frames come from requestRender. */
  renderNow(): void {
    this.render();
  }

  /** Normalised device coordinates of a client (CSS pixel) position. */
  toNdc(clientX: number, clientY: number): [number, number] {
    const rect = this.canvas.getBoundingClientRect();
    return [((clientX - rect.left) / rect.width) * 2 - 1, -((clientY - rect.top) / rect.height) * 2 + 1];
  }

  /** The corner sphere's normalised coordinates of a client position (CornerSphere.normalisedPoint). */
  cornerPoint(clientX: number, clientY: number, anywhere = false): [number, number] | null {
    const rect = this.canvas.getBoundingClientRect();
    return CornerSphere.normalisedPoint(clientX, clientY, { left: rect.left, top: rect.top, width: this.width, height: this.height }, anywhere);
  }

  /** Shows a photograph behind the model (linear RGB, row 0 at the top; null: none), fitted whole (plateFrame.ts). */
  setPlate(image: RGBImage | null): void {
    if (image === this.plate.image) return;
    this.plate.setImage(image);
    this.updateProjection();
  }

  /** Shows a shadow-catching ground (shadowCatcher.ts; null: none), over the plate only. */
  setShadowCatcher(ground: TriangleMesh | null): void {
    if (this.catcher) {
      this.scene.remove(this.catcher.mesh);
      this.catcher.dispose();
      this.catcher = null;
    }
    if (ground) {
      this.catcher = new ShadowCatcherMesh(ground);
      this.scene.add(this.catcher.mesh);
    }
    this.requestRender();
  }

  /** The ground's shadow ratio per vertex (RGB), as shadowRatio gives it. */
  setShadowRatio(ratio: Float32Array): void {
    this.catcher?.setRatio(ratio);
    this.requestRender();
  }

  /** The catcher shows the plate within `frame` (drawing-buffer pixels, bottom-left origin); hidden without a plate. */
  private placeCatcher(frame: readonly [number, number, number, number]): void {
    if (!this.catcher) return;
    const { plate } = this;
    this.catcher.mesh.visible = plate.texture !== null;
    this.catcher.setPlate(plate.texture, plate.plateGain, plate.exposureGain, frame);
  }

  /** The vertical field of view (degrees): of the plate's frame when there is a plate, else of the view. */
  get fieldOfView(): number {
    return this.frameFov;
  }

  set fieldOfView(degrees: number) {
    this.frameFov = degrees;
    this.updateProjection();
  }

  /** Where the plate's frame is in the view (CSS pixels from the canvas's top-left), or null without a plate. */
  plateRect(): Rect | null {
    const image = this.plate.image;
    return image ? plateFrame(this.width, this.height, image.width, image.height) : null;
  }

  /** The plate pixel (x right, y down, fractional) under a client position, and plate pixels per CSS pixel; null off the plate. */
  platePoint(clientX: number, clientY: number): { x: number; y: number; scale: number } | null {
    const frame = this.plateRect(), image = this.plate.image;
    if (!frame || !image) return null;
    const rect = this.canvas.getBoundingClientRect();
    const scale = image.width / frame.width;
    const x = (clientX - rect.left - frame.x) * scale, y = (clientY - rect.top - frame.y) * scale;
    return x >= 0 && y >= 0 && x < image.width && y < image.height ? { x, y, scale } : null;
  }

  /**
   * The composite at the plate's resolution, as the view shows it through the plate's frame (no
   * brush outline, no stroke marks): display-encoded RGBA bytes, row 0 at the top. `withPlate`
   * false: the model alone, alpha 0 where it is not. Null without a plate.
   */
  composite(withPlate: boolean): { width: number; height: number; data: Uint8ClampedArray<ArrayBuffer> } | null {
    const rendered = this.renderComposite(withPlate, false);
    if (!rendered) return null;
    const { width, height, pixels } = rendered;
    return { width, height, data: new Uint8ClampedArray(pixels.buffer as ArrayBuffer) };
  }

  /**
   * The composite with the plate as linear radiance (the plate's × 2^background exposure, the
   * model's own; no display exposure or encoding), row 0 at the top, for an EXR. Null without a plate.
   */
  linearComposite(): RGBImage | null {
    const rendered = this.renderComposite(true, true);
    if (!rendered) return null;
    const { width, height, pixels } = rendered;
    const data = new Float32Array(3 * width * height);
    for (let i = 0; i < width * height; i++) for (let c = 0; c < 3; c++) data[3 * i + c] = pixels[4 * i + c];
    return { width, height, data };
  }

  /** The composite rendered off-screen: RGBA, row 0 at the top, bytes or (linear) floats. */
  private renderComposite(withPlate: boolean, linear: boolean): { width: number; height: number; pixels: Uint8Array | Float32Array } | null {
    const image = this.plate.image;
    if (!image) return null;
    const { width, height } = image;
    const { renderer } = this;
    const target = new WebGLRenderTarget(width, height, { type: linear ? FloatType : UnsignedByteType, samples: 4 });
    const camera = this.camera.clone();
    camera.aspect = width / height;
    camera.fov = this.frameFov; // the plate's frame is the whole picture
    camera.updateProjectionMatrix();
    const cursorShown = this.cursor.object.visible;
    this.cursor.object.visible = false;
    const marks = this.material.showStrokes;
    this.material.setShowStrokes(false);
    const linearMaterials = [this.material, this.catcher?.material].filter((m) => m !== undefined);
    const setLinear = (on: boolean) => {
      this.plate.setLinearOutput(on);
      for (const material of linearMaterials) material.uniforms.uLinearOutput.value = on;
    };
    setLinear(linear);
    const clear = renderer.getClearColor(new Color()), clearAlpha = renderer.getClearAlpha();
    try {
      renderer.setRenderTarget(target);
      renderer.setClearColor(clear, withPlate ? 1 : 0);
      renderer.autoClear = false;
      renderer.clear();
      if (withPlate) this.plate.draw(renderer);
      renderer.clearDepth();
      this.placeCatcher([0, 0, width, height]);
      if (this.catcher) this.catcher.mesh.visible &&= withPlate;
      renderer.render(this.scene, camera);
      const bottomUp = linear ? new Float32Array(4 * width * height) : new Uint8Array(4 * width * height);
      renderer.readRenderTargetPixels(target, 0, 0, width, height, bottomUp);
      const pixels = linear ? new Float32Array(4 * width * height) : new Uint8Array(4 * width * height);
      for (let y = 0; y < height; y++) pixels.set(bottomUp.subarray(4 * width * (height - 1 - y), 4 * width * (height - y)), 4 * width * y);
      return { width, height, pixels };
    } finally {
      renderer.autoClear = true;
      renderer.setRenderTarget(null);
      renderer.setClearColor(clear, clearAlpha);
      this.cursor.object.visible = cursorShown;
      this.material.setShowStrokes(marks);
      setLinear(false);
      target.dispose();
      this.requestRender();
    }
  }

  /** The GPU's largest texture side (a plate is shrunk to it). */
  get maxTextureSize(): number {
    return this.renderer.capabilities.maxTextureSize;
  }

  /** Draws on the next animation frame (once, however many ask before it). */
  requestRender(): void {
    this.frame.request();
  }

  private render(): void {
    this.fitClipPlanes();
    this.renderer.setViewport(0, 0, this.width, this.height);
    if (this.tracing && this.traced) {
      // The traced model over the plate and its shadow catcher as the real-time view draws them.
      const { renderer, traced } = this;
      if (traced.samples < MAX_TRACED_SAMPLES) {
        traced.sample();
        this.requestRender();
      }
      renderer.setViewport(0, 0, this.width, this.height);
      renderer.autoClear = false;
      renderer.clear();
      if (this.plate.image) {
        this.drawPlate();
        if (this.catcher?.mesh.visible) renderer.render(this.catcher.mesh, this.camera);
      }
      traced.draw();
      renderer.autoClear = true;
    } else if (this.plate.image) {
      // The plate into its frame, then the model over it (and over the bars beside it).
      const { renderer } = this;
      renderer.autoClear = false;
      renderer.clear();
      this.drawPlate();
      renderer.render(this.scene, this.camera);
      renderer.autoClear = true;
    } else {
      if (this.catcher) this.catcher.mesh.visible = false;
      this.renderer.render(this.scene, this.camera);
    }
    this.corner.render(this.renderer, this.camera, this.width, this.height);
    this.onRendered?.();
  }

  /** The plate into its frame (the bars beside it left as cleared) and the catcher placed to show it; depth cleared for the model. */
  private drawPlate(): void {
    const { renderer } = this;
    const frame = this.plateRect()!;
    renderer.setViewport(frame.x, this.height - frame.y - frame.height, frame.width, frame.height);
    this.plate.draw(renderer);
    renderer.setViewport(0, 0, this.width, this.height);
    renderer.clearDepth();
    const ratio = renderer.getPixelRatio();
    this.placeCatcher([frame.x * ratio, (this.height - frame.y - frame.height) * ratio, frame.width * ratio, frame.height * ratio]);
  }

  /** Near/far tight around the model wherever the camera has zoomed to (depth precision). */
  private fitClipPlanes(): void {
    const radius = this.model?.view.size ?? 1;
    const centre = this.model?.view.geometry.boundingSphere?.center ?? this.controls.target;
    const distance = this.camera.position.distanceTo(centre);
    this.camera.near = Math.max(distance - 4 * radius, distance * 1e-3, 1e-6);
    this.camera.far = distance + 4 * radius;
    this.camera.updateProjectionMatrix();
  }

  private resize(): void {
    const width = Math.max(1, this.canvas.clientWidth);
    const height = Math.max(1, this.canvas.clientHeight);
    if (width === this.width && height === this.height) return;
    this.width = width;
    this.height = height;
    this.renderer.setSize(width, height, false);
    this.updateProjection();
  }

  /** The camera's aspect and field of view for the view's size, and the plate's frame in it (plateFrame.ts). */
  private updateProjection(): void {
    const frame = this.plateRect();
    this.camera.aspect = this.width / this.height;
    this.camera.fov = frame ? viewFieldOfView(this.frameFov, this.height, frame.height) : this.frameFov;
    this.camera.updateProjectionMatrix();
    this.requestRender();
  }
}
