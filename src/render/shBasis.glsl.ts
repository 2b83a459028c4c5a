// GLSL for the real SH basis of docs/conventions.md, generated as straight-line code that repeats,
// step for step, the recurrence `evalSH` (src/core/sh/basis.ts) runs on the CPU (Sloan, JCGT 2013):
//   Yₗᵐ = √2 Kₗᵐ Re((x+iy)^m) P̂ₗᵐ(z),  Yₗ⁻ᵐ = √2 Kₗᵐ Im((x+iy)^m) P̂ₗᵐ(z),  Yₗ⁰ = Kₗ⁰ P̂ₗ⁰(z),
//   P̂ₘᵐ = (2m − 1)!!,  P̂ₘ₊₁ᵐ = (2m + 1) z P̂ₘᵐ,  P̂ₗᵐ = ((2l − 1) z P̂ₗ₋₁ᵐ − (l + m − 1) P̂ₗ₋₂ᵐ) / (l − m).
// test/app-shBasisGlsl.test.ts runs the generated code (it is also valid JavaScript once `float`
// reads `let`) against evalSH, so the corner sphere and the exported environment agree.

import { MAX_SH_BANDS } from '../core/sh/basis.ts';
import { glslFloat } from './glslFloat.ts';

/**
 * Kₗᵐ = √((2l+1)/(4π) · (l−m)!/(l+m)!), times √2 for m > 0: the normalisation of docs/conventions.md
 * (basis.ts keeps its own table private; the test above pins the two together).
 */
export function shNormalisation(l: number, m: number): number {
  let ratio = 1; // (l − m)! / (l + m)!
  for (let k = l - m + 1; k <= l + m; k++) ratio /= k;
  const k = Math.sqrt(((2 * l + 1) / (4 * Math.PI)) * ratio);
  return m === 0 ? k : Math.SQRT2 * k;
}

/** The body of `shBasis`: statements over `d` (unit direction) writing Y[0 … bands² − 1]. */
export function shBasisBody(bands: number): string[] {
  if (!Number.isInteger(bands) || bands < 1 || bands > MAX_SH_BANDS) throw new RangeError(`shBasis: bands must be 1…${MAX_SH_BANDS}, got ${bands}`);
  const lines = ['float x = d.x;', 'float y = d.y;', 'float z = d.z;'];
  let doubleFactorial = 1; // (2m − 1)!!
  for (let m = 0; m < bands; m++) {
    if (m === 0) lines.push('float c0 = 1.0;', 'float s0 = 0.0;');
    else {
      // (x + iy)^m = (x + iy)^(m−1) · (x + iy)
      lines.push(`float c${m} = c${m - 1} * x - s${m - 1} * y;`, `float s${m} = c${m - 1} * y + s${m - 1} * x;`);
      doubleFactorial *= 2 * m - 1;
    }
    for (let l = m; l < bands; l++) {
      const p = `p${l}_${m}`;
      if (l === m) lines.push(`float ${p} = ${glslFloat(doubleFactorial)};`);
      else if (l === m + 1) lines.push(`float ${p} = ${glslFloat(2 * m + 1)} * z * p${m}_${m};`);
      else {
        const a = (2 * l - 1) / (l - m);
        const b = (l + m - 1) / (l - m);
        lines.push(`float ${p} = ${glslFloat(a)} * z * p${l - 1}_${m} - ${glslFloat(b)} * p${l - 2}_${m};`);
      }
      const k = glslFloat(shNormalisation(l, m));
      const centre = l * l + l;
      if (m === 0) lines.push(`Y[${centre}] = ${k} * ${p};`);
      else lines.push(`Y[${centre + m}] = ${k} * ${p} * c${m};`, `Y[${centre - m}] = ${k} * ${p} * s${m};`);
    }
  }
  return lines;
}

/** `void shBasis(vec3 d, out float Y[bands²])`: the SH basis at a unit direction. */
export function shBasisGlsl(bands: number): string {
  const n = bands * bands;
  return `void shBasis(vec3 d, out float Y[${n}]) {\n  ${shBasisBody(bands).join('\n  ')}\n}\n`;
}
