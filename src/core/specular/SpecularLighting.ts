import type { Quaternion } from '../math/geometry.ts';
import type { CubeMap } from './CubeMap.ts';
import type { SpecularMaterial } from './SpecularMaterial.ts';
import type { SpecularSources } from './specularSources.ts';
import type { GlossySH } from './lobeBandFactors.ts';

/** How well the solved light reproduces the painted highlights, seen from their painting eyes. */
export interface SpecularFit {
  /** Painted vertices that are constraints (seen from their eye: n·v > 0). */
  constrained: number;
  /** Painted vertices left out because their eye sees their back (n·v ≤ 0). */
  unseen: number;
  /** Root mean square of (shaded − painted) over constrained vertices and channels (radiance). */
  rmsError: number;
  /** Largest |shaded − painted| (radiance). */
  maxError: number;
  /** Largest shaded − painted (how far a highlight exceeds its painted colour; ≥ 0). */
  maxExcess: number;
  /**
   * True when the errors were estimated (a live update: each vertex shaded at its cell of mirror
   * directions, SpecularDesign.ts) rather than shaded at every painted vertex.
   */
  estimated?: boolean;
}

/** The specular half of a design, as the viewport and the exports use it. */
export interface SpecularLighting {
  /** Radiance in the design's frame (full resolution). */
  cube: CubeMap;
  /** Its source level for `material`'s lobe: what shading sums over (specularSources). */
  sources: SpecularSources;
  material: SpecularMaterial;
  /** The session rotation: the shown lighting is L′(ω) = L(R⁻¹ω). */
  rotation: Quaternion;
  /** Lights with non-zero intensity. */
  lightCount: number;
  fit: SpecularFit;
  /**
   * The lobe's view of the rest of the environment (a coupled design's SH part), as SH in the
   * design frame: coefficient-major RGB K̂ₗ cᵢ (lobeBandFactors.ts), so the highlight along r_d
   * adds Σᵢ glossyᵢ Yᵢ(r_d) to the sources' sum. Absent: the lights alone.
   */
  glossy?: GlossySH;
  /**
   * A base environment's own highlight: its map's sources for the lobe (baseHighlight.ts, design
   * frame), summed as the lights' are. Absent: no base.
   */
  base?: SpecularSources;
}
