/** A number as a GLSL float literal with full precision ("3" → "3.0"; GLSL needs the point). */
export function glslFloat(x: number): string {
  if (!Number.isFinite(x)) throw new RangeError(`glsl: cannot write ${x} as a float literal`);
  const s = String(x);
  return /[.eE]/.test(s) ? s : `${s}.0`;
}
