// The base environment in the highlights: its map resampled into a cube (BaseEnvironment.cube)
// and taken to the source level of the lobe (specularSources.ts), so a highlight sums the
// base's texels through the same lobe as the painted lights' — the full map prefiltered, not its
// 8-band projection (which rings negative under a studio's softboxes). The gain's correction is
// seen through its SH projection (coupledSolve.ts); the base's own highlight is this.

import type { BaseEnvironment } from './BaseEnvironment.ts';
import { specularSources, type SpecularSources } from '../specular/specularSources.ts';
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
