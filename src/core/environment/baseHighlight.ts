// The base environment in the highlights: its map resampled into a cube (BaseEnvironment.cube)
// and taken to the source level of the lobe (specularSources.ts), so a highlight sums the
// base's texels through the same lobe as the painted lights' — the full map prefiltered, not its
// 8-band projection (which rings negative under a studio's softboxes). The gain's correction is
// seen through its SH projection (coupledSolve.ts); the base's own highlight is this.

import type { BaseEnvironment } from './BaseEnvironment.ts';
import { prefilteredRadiance, specularSources, type SpecularSources } from '../specular/specularSources.ts';
import { lobeKernel } from '../specular/specularLobe.ts';
import type { SpecularCells, SpecularCoupling } from '../specular/SpecularDesign.ts';
import type { SpecularLobe } from '../specular/SpecularMaterial.ts';

const cache = new WeakMap<BaseEnvironment, Map<string, SpecularSources>>();

/** The base's sources for `lobe` (design frame), made once per base and lobe. */
export function baseSpecularSources(base: BaseEnvironment, lobe: SpecularLobe): SpecularSources {
  let byLobe = cache.get(base);
  if (!byLobe) cache.set(base, (byLobe = new Map()));
  const key = JSON.stringify(lobe);
  let sources = byLobe.get(key);
  if (!sources) {
    sources = specularSources(base.cube, lobe);
    byLobe.set(key, sources);
  }
  return sources;
}

/**
 * The base as the rest of the light for the lights' own solve (SpecularDesign.solve `couple`,
 * with `solver.coupled: false`): each unit's target less the base's highlight there, so the
 * painted highlight is the base's and the lights' together.
 */
export function baseCoupling(base: BaseEnvironment, lobe: SpecularLobe): (cells: SpecularCells) => SpecularCoupling {
  const sources = baseSpecularSources(base, lobe), kernel = lobeKernel(lobe);
  const givenAt = (directions: Float64Array, count: number, out: Float64Array) => {
    const value = new Float64Array(3);
    for (let p = 0; p < count; p++) {
      prefilteredRadiance(sources, kernel, directions[3 * p], directions[3 * p + 1], directions[3 * p + 2], value);
      out.set(value, 3 * p);
    }
  };
  return (cells) => {
    const given = new Float64Array(3 * cells.count);
    givenAt(cells.directions, cells.count, given);
    return { given, givenAt, gram: [null, null, null] };
  };
}
