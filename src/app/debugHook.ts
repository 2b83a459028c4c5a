// `window.__illumbrush`: a few read-outs for browser tests and the frame-time benchmark, nothing
// that changes the design. camera(): the orbit camera; project(points): page coordinates of model
// points; timeFrames(n): milliseconds per synchronous frame (render + corner, waited for);
// specular(): the last specular solve's figures; timeSpecularUpdates(n): a live update, timed;
// specularShading(on): draw with or without the highlight (the diffuse shading alone).

import { Vector3 } from 'three';
import type { Viewport } from '../render/Viewport.ts';
import type { DesignEngine } from './DesignEngine.ts';

export interface SpecularFigures {
  strokes: number;
  paintedVertices: number;
  lights: number;
  sources: number;
  faceSize: number;
  prefilterSize: number;
  /** CPU: design update + solve (ms). */
  solveMs: number;
  /** CPU side of the GPU upload and prefilter draws (ms). */
  uploadMs: number;
  fitMaxError: number;
  /** The live updates of the last highlight painted (ms each, CPU). */
  updates: number[];
}

/** The last specular solve's figures; `liveUpdates`: the painting's (Painting.ts). */
function specularFigures(engine: DesignEngine, viewport: Viewport, liveUpdates: readonly number[]): SpecularFigures | null {
  const lighting = engine.specularLighting;
  if (!lighting) return null;
  return {
    strokes: engine.state?.session.strokes.filter((s) => s.kind === 'specular').length ?? 0,
    paintedVertices: lighting.fit.constrained,
    lights: lighting.lightCount,
    sources: lighting.sources.count,
    faceSize: lighting.cube.size,
    prefilterSize: viewport.specular.prefilterSize,
    solveMs: liveUpdates.at(-1) ?? 0,
    uploadMs: viewport.specular.lastUploadMs,
    fitMaxError: lighting.fit.maxError,
    updates: [...liveUpdates],
  };
}

export function installDebugHook(viewport: Viewport, engine: DesignEngine, liveUpdates: readonly number[]): void {
  const { camera, controls, renderer, canvas } = viewport;
  const host = {
    camera, controls, renderer, canvas,
    /** Draws one frame now (model and corner sphere). */
    renderNow: () => viewport.renderNow(),
    /** Re-solves the specular light and prefilters it (what one live update does). */
    respecular: () => engine.solve({ diffuse: false, specular: true }),
    /** Shades with the specular light (when there is one) or without it. */
    specularShading: (on: boolean) => viewport.specular.setShading(on),
  };
  const point = new Vector3();
  (window as unknown as { __illumbrush: unknown }).__illumbrush = {
    camera: () => ({
      position: host.camera.position.toArray(),
      target: host.controls.target.toArray(),
      up: host.camera.up.toArray(),
      fov: host.camera.fov,
      flying: viewport.flight.flying,
    }),
    project: (points: number[][]) => {
      const rect = host.canvas.getBoundingClientRect();
      return points.map((p) => {
        point.set(p[0], p[1], p[2]).project(host.camera);
        return [rect.left + ((point.x + 1) / 2) * rect.width, rect.top + ((1 - point.y) / 2) * rect.height];
      });
    },
    /**
     * n frames drawn back to back, each waited for (a one-pixel read); optionally orbiting
     * `degrees` per frame; `specular: false` draws them without the specular shading.
     */
    timeFrames: (n: number, degrees = 0, specular = true) => {
      host.specularShading(specular);
      const gl = host.renderer.getContext();
      const pixel = new Uint8Array(4);
      // A one-pixel read waits for the frame to be drawn (more reliably than finish() over IPC).
      const wait = () => gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, pixel);
      const target = host.controls.target;
      const axis = new Vector3(0, 1, 0);
      const offset = new Vector3();
      host.renderNow();
      wait();
      const started = performance.now();
      for (let k = 0; k < n; k++) {
        if (degrees) {
          offset.copy(host.camera.position).sub(target).applyAxisAngle(axis, (degrees * Math.PI) / 180);
          host.camera.position.copy(target).add(offset);
          host.controls.update();
        }
        host.renderNow();
        wait();
      }
      const ms = (performance.now() - started) / n;
      host.specularShading(true);
      return ms;
    },
    specular: () => specularFigures(engine, viewport, liveUpdates),
    /** Shades with the specular light or without it (the diffuse shading alone), and draws a frame. */
    specularShading: (on: boolean) => {
      host.specularShading(on);
      host.renderNow();
    },
    /** n specular updates (solve + prefilter), each waited for: ms per update, GPU included. */
    timeSpecularUpdates: (n: number) => {
      const gl = host.renderer.getContext();
      const pixel = new Uint8Array(4);
      const wait = () => gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, pixel);
      wait();
      const started = performance.now();
      for (let k = 0; k < n; k++) {
        host.respecular();
        host.renderNow();
        wait();
      }
      return (performance.now() - started) / n;
    },
  };
}
