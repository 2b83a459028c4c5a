// The design as docs/contract.md's session file describes it, once parsed and validated.
// Colours are linear RGB target radiance (docs/conventions.md); vectors are plain tuples.

import type { Vec3, Quaternion, SurfacePoint } from '../math/geometry.ts';

export type { Vec3, Quaternion, SurfacePoint };

export interface Stroke {
  id: string;
  kind: 'diffuse' | 'specular';
  /** Target outgoing radiance, linear RGB, unbounded. */
  color: Vec3;
  /** Painted vertices named directly … */
  vertices?: number[];
  /** … or a surface path with a brush radius in model units. */
  path?: SurfacePoint[];
  radius?: number;
  /** Specular strokes: the eye position they were painted from. */
  eye?: Vec3;
  /** Lighting rotation current when the stroke was painted (default identity). */
  rotation?: Quaternion;
  /** Fields this version does not know, written back unchanged. */
  extra?: Record<string, unknown>;
}

export interface Material {
  albedo: Vec3;
  specular: Vec3;
  shininess: number;
  extra?: Record<string, unknown>;
}

export interface TransferSettings {
  shadows: boolean;
  samples: number;
  bounces: number;
  extra?: Record<string, unknown>;
}

export interface SolverSettings {
  /** Largest number of SH bands allowed (1…8). */
  bands: number;
  nonNegative: boolean;
  adaptive: boolean;
  /**
   * One environment lights both brushes' paint, as a path tracer renders it (coupledSolve.ts);
   * false: the paper's independent diffuse and specular solves (two maps). Absent: true.
   */
  coupled?: boolean;
  extra?: Record<string, unknown>;
}

/** Whether a session's solve is coupled (`solver.coupled`, true when absent). */
export function isCoupled(solver: SolverSettings): boolean {
  return solver.coupled !== false;
}

/** The photograph behind the model (docs/contract.md `background`). */
export interface Background {
  /** Path relative to the session file. */
  image: string;
  /** EV: the plate's radiance is its linear pixel value × 2^exposure. */
  exposure: number;
  extra?: Record<string, unknown>;
}

/** A captured environment that is the design's base lighting (docs/contract.md `environment`). */
export interface EnvironmentSettings {
  /** Path relative to the session file: a lat-long Radiance HDR or OpenEXR. */
  image: string;
  /** The map's radiance × strength is the base light (≥ 0, default 1). */
  strength: number;
  extra?: Record<string, unknown>;
}

/** The view the app opens in (docs/contract.md `camera`). */
export interface CameraSettings {
  position: Vec3;
  target: Vec3;
  /** Vertical field of view, degrees (of the plate's frame when there is one). */
  fov: number;
  extra?: Record<string, unknown>;
}

/**
 * The shadow catcher's ground (docs/contract.md `ground`, this project's addition): a plane under
 * the model at `height` above its lowest point (model units), its normal +Y turned by `roll` about
 * Z and then `pitch` about X (degrees), through the point under the model's centre.
 */
export interface GroundSettings {
  shadowCatcher: boolean;
  height: number;
  pitch: number;
  roll: number;
  extra?: Record<string, unknown>;
}

/** The ground's tilt is at most this far from level (degrees) in a session. */
export const MAX_GROUND_TILT = 80;

/** The vertical field of view the app opens with when a session names none (degrees). */
export const DEFAULT_FOV = 35;

export interface Session {
  /** Path relative to the session file, or "builtin:NAME". */
  mesh: string;
  material: Material;
  transfer: TransferSettings;
  solver: SolverSettings;
  rotation: Quaternion;
  strokes: Stroke[];
  environment?: EnvironmentSettings;
  background?: Background;
  camera?: CameraSettings;
  ground?: GroundSettings;
  /** Top-level fields this version does not know, written back unchanged. */
  extra?: Record<string, unknown>;
}

export const SESSION_FORMAT = 'illumination-brush-session';
export const SESSION_VERSION = 1;

export function defaultSession(mesh = 'builtin:bunny'): Session {
  return {
    mesh,
    material: { albedo: [0.8, 0.8, 0.8], specular: [0.5, 0.5, 0.5], shininess: 20 },
    transfer: { shadows: true, samples: 1024, bounces: 0 },
    solver: { bands: 3, nonNegative: true, adaptive: true, coupled: true },
    rotation: [0, 0, 0, 1],
    strokes: [],
  };
}
