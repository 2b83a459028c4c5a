/** SH lighting as the design produces it: what lighting.json holds. */
export interface DesignLighting {
  /** Bands actually used (after adaptation). */
  bands: number;
  /** bands²·3 values, coefficient-major RGB [r₀, g₀, b₀, r₁, …]: incident radiance L(ω) = Σ cᵢ Yᵢ(ω). */
  coefficients: Float64Array;
}
