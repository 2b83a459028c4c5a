// The coupled solve: one environment L = L_SH + L_lights that both brushes' paint asks of, as a
// path tracer renders it — the paper's two solves (§4.1 diffuse SH, §4.2 specular lights) made
// one problem. Per channel, in radiance units (α the albedo, κ = k_s):
//   E(c, w) = Σ_diffuse α² (T_j · (c + P w) − t_j)²  +  Σ_units κ² (A_p w + √W_p Ĝ_p · c − b_p)²
//             + κ² wᵀ L w   (the spread prior between a painted region's lights, lightSpread.ts)
// with c the SH coefficients (L_SH ≥ 0 on the constraint directions) and w ≥ 0 the lights'
// intensities. T_j is a diffuse-painted vertex's shadowed transfer row and t_j its colour / α
// (DiffuseDesign's normal equations); P w is the lights' SH projection (SpecularDesign
// lightProjections: the diffuse light the lights give goes through the same transfer); A_p w is a
// unit's highlight from the lights and Ĝ_p · c the lobe's view of L_SH at its mirror centroid
// (lobeBandFactors.ts, Funk–Hecke), b_p its painted highlight / κ (SpecularDesign.ts's units).
// L = L_SH + L_lights is then ≥ 0 everywhere.
//
// Solved in rounds of two steps. The SH step minimises E over c with w held (the dual active-set
// QP of LightingSolver, on the diffuse normal equations plus the units' rows); the light step over
// w with c held (SpecularDesign's NNLS, given the lobe's view of L_SH to take off its targets and
// the diffuse rows as a low-rank term of its normal matrix). Each is exact for its block and
// warm-started, so E falls monotonically — block coordinate descent, which converges to the joint
// minimum (Tseng, "Convergence of a block coordinate descent method", JOTA 2001) but slowly where
// the lights' diffuse light and the SH part can stand in for each other (hundreds of rounds on a
// broad design). So a live update runs one such round, and a full solve, after BLOCK_ROUNDS of
// them have found which lights are lit, makes its SH step the joint QP over [c; w_lit]
// (jointStep: the exact minimum with the unlit lights at zero), which the light step then
// confirms — or lets more lights in, and the next joint step takes them: a few rounds in all,
// checked against the joint QP over every light in test/coupled-solve.test.ts.
//
// With no diffuse paint the SH part is the default light, held (as the uncoupled solve shows it):
// the lights then make the highlights over it.
//
// Over a base environment (BaseEnvironment.ts) c is the SH correction Γ γ to the base's projection
// C₀, γ the gain field's (g = 1 + γ): the diffuse equations are those of the correction
// (DiffuseDesign.correctionEquations, with its least-change prior), each QP step solves in γ (gainField.ts: H → Γ H Γ on the SH
// block), γ ≥ −1 on the constraint directions, all bands kept; with no diffuse paint γ = 0. The
// highlights see the base's own map prefiltered for the lobe (baseHighlight.ts) and the
// correction through the lobe's view of c (its detail beyond the bands is not in them). The SH
// part returned is C₀ + c, and the gain with it.

import type { SolverSettings } from '../formats/Session.ts';
import type { Quaternion } from '../math/geometry.ts';
import type { DesignLighting } from './DesignLighting.ts';
import type { DiffuseDesign } from './DiffuseDesign.ts';
import { defaultLighting } from './shading.ts';
import { isIdentityQuaternion } from '../rotation/quaternion.ts';
import { rotateLighting } from './lightingRotation.ts';
import type { SpecularDesign, SpecularCells, SpecularCellSystem, SpecularCoupling } from '../specular/SpecularDesign.ts';
import type { SpecularLighting } from '../specular/SpecularLighting.ts';
import type { LightSpread } from '../specular/lightSpread.ts';
import { lobeKernel, type LobeKernel } from '../specular/specularLobe.ts';
import { lobeBandFactors, lobeViewOfSH } from '../specular/lobeBandFactors.ts';
import { LightingSolver, RIDGE } from '../solve/LightingSolver.ts';
import { DualActiveSetQP } from '../solve/activeSetQP.ts';
import { constraintMatrix } from '../solve/constraintDirections.ts';
import { NormalEquations } from '../solve/NormalEquations.ts';
import { adaptiveBands, numericalRank } from '../solve/adaptiveBands.ts';
import { choleskyFactor } from '../solve/cholesky.ts';
import { evalSH } from '../sh/basis.ts';
import { congruence, gramBlock, gramTimes } from '../environment/gainField.ts';
import { baseSpecularSources } from '../environment/baseHighlight.ts';
import { prefilteredRadiance, type SpecularSources } from '../specular/specularSources.ts';
import type { SpecularMaterial } from '../specular/SpecularMaterial.ts';

/** A full solve stops when a round lowers E by less than this fraction of E (or of E's scale). */
const TOLERANCE = 1e-6;
/** Rounds a full solve may take. */
const MAX_ROUNDS = 50;
/** Block rounds before the joint QP takes over (they find which lights are lit). */
const BLOCK_ROUNDS = 3;

export interface CoupledLighting {
  /** The SH part of L (design frame, or rotated when asked), at the bands the solve used. */
  sh: DesignLighting;
  /** All of L's diffuse light: the SH part plus the lights' SH projection, at the equations' bands. */
  diffuse: DesignLighting;
  /** Over a base: the gain correction γ (design frame; g = 1 + γ, BaseEnvironment.ts); else absent. */
  gain?: DesignLighting;
  /** The lights (their fit includes the lobe's view of the SH part). */
  specular: SpecularLighting;
  rounds: number;
  converged: boolean;
  /** E at the answer, all channels (radiance²). */
  objective: number;
}

export interface CoupledSolveOptions {
  /** A painting update: one round, the lights' live step (SpecularDesign.solve `live`). */
  live?: boolean;
  /** Start from the previous answer (default true); false solves from nothing. */
  warmStart?: boolean;
  maxRounds?: number;
}

/** The problem's fixed parts for one solve: the diffuse normal equations and the material. */
interface Problem {
  ne: NormalEquations;
  /** bands² of the equations. */
  n: number;
  bands: number;
  /** K̂ₗ of the lobe (lobeBandFactors). */
  factors: Float64Array;
  albedo: readonly number[];
  ks: readonly number[];
  settings: SolverSettings;
  /** The base's map as the lobe's sources (baseHighlight.ts, design frame); null without a base. */
  baseSources: SpecularSources | null;
  kernel: LobeKernel;
  /** Γ per channel at n coefficients (gainField.ts); null without a base. */
  grams: Float64Array[] | null;
}

/** The lights as the design last solved them: its units' system, intensities and SH projections. */
interface LightState {
  system: SpecularCellSystem;
  /** RGB intensities, canonical order. */
  w: Float64Array;
  /** The spread prior between joined lights (lightSpread.ts), part of the lights' objective. */
  spread: LightSpread;
  /** units.count × n (SpecularDesign.lightProjections). */
  projections: Float64Array;
}

export class CoupledSolver {
  private readonly shSolvers = [new LightingSolver(), new LightingSolver(), new LightingSolver()];
  /** The last SH part, design frame, coefficient-major RGB at `n` coefficients. */
  private sh: Float64Array | null = null;
  /** The gain the last QP step found (over a base), coefficient-major RGB at `n` coefficients. */
  private gain = new Float64Array(0);

  /** Solves L for the two designs' paint; `rotation` is the session rotation the answer is shown with. */
  solve(diffuse: DiffuseDesign, specular: SpecularDesign, material: SpecularMaterial, settings: SolverSettings, rotation: Quaternion, options: CoupledSolveOptions = {}): CoupledLighting {
    const live = options.live === true;
    const warm = live || (options.warmStart ?? true);
    const base = diffuse.base;
    const ne = diffuse.correctionEquations(settings) ?? diffuse.normalEquations(settings);
    const n = ne.n, bands = Math.round(Math.sqrt(n));
    const problem: Problem = { ne, n, bands, factors: lobeBandFactors(lobeKernel(material), bands), albedo: diffuse.surfaceAlbedo, ks: material.specular, settings, baseSources: base ? baseSpecularSources(base, material) : null, kernel: lobeKernel(material), grams: base ? [0, 1, 2].map((ch) => gramBlock(base, ch, n)) : null };
    this.gain = new Float64Array(3 * n);
    const fixedSH = ne.rows === 0;
    let c = warm && this.sh?.length === 3 * n ? this.sh : null;
    if (fixedSH || !c) c = fixedSH && !base ? padded(defaultLighting(), n) : new Float64Array(3 * n);
    if (!warm) for (const s of this.shSolvers) s.reset();

    // A factor F Fᵀ = H_d of the diffuse rows, for their low-rank term in the lights' problem.
    const F = fixedSH ? null : gramFactor(ne.H, n);
    // The lights as the design last solved them (the first SH step's view of them); each light
    // step makes them anew, its units' projections taken when it asks for the coupling.
    let projections = specular.lightProjections(bands);
    const snapshot = (): LightState => ({ system: specular.cellSystem(), w: specular.intensities(), spread: specular.lightSpread(), projections });
    let lights = snapshot();
    const couple = (cells: SpecularCells): SpecularCoupling => {
      projections = specular.lightProjections(bands);
      return this.coupling(problem, cells, projections, c!, F);
    };

    // Rounds of an SH step then a light step. From nothing (warmStart false) the first round is the
    // light step alone, with no SH light, so a cold solve depends on nothing solved before it.
    let lighting: SpecularLighting | null = null;
    let objective = Infinity, first = Infinity, rounds = 0, converged = false;
    const maxRounds = live ? 1 : (options.maxRounds ?? MAX_ROUNDS);
    while (rounds < maxRounds) {
      // Past the first BLOCK_ROUNDS, the SH step is the joint QP over the SH part and the lit
      // lights (jointStep), which the light step then confirms or corrects (lights entering).
      if (!fixedSH && (warm || rounds > 0)) c = !live && rounds >= BLOCK_ROUNDS ? this.jointStep(problem, lights, specular) : this.shStep(problem, lights);
      lighting = specular.solve(rotation, { live, warmStart: warm || rounds > 0, couple });
      lights = snapshot();
      rounds++;
      const next = this.objective(problem, c, lights);
      const drop = objective - next;
      objective = next;
      if (rounds === 1) first = next;
      // Converged: a round gains less than TOLERANCE of E, or E is at rounding level of where it began.
      if (fixedSH || Math.abs(drop) <= TOLERANCE * next || next <= 1e-14 * first) { converged = true; break; }
    }
    this.sh = c;

    const shPart: DesignLighting = { bands, coefficients: c.slice() };
    if (base) for (let k = 0; k < 3 * n; k++) shPart.coefficients[k] += base.sh[k];
    const total = lightsProjection(lights, n);
    for (let k = 0; k < 3 * n; k++) total[k] += shPart.coefficients[k];
    const turn = (l: DesignLighting) => (isIdentityQuaternion(rotation) ? l : rotateLighting(l, rotation));
    // The highlight sees the SH part too: its lobe view, K̂ₗ cᵢ, rides with the lights (design frame).
    const glossy = new Float64Array(3 * n);
    for (let l = 0, i = 0; l < bands; l++) for (; i < (l + 1) * (l + 1); i++) for (let ch = 0; ch < 3; ch++) glossy[3 * i + ch] = problem.factors[l] * c[3 * i + ch];
    const specularLighting: SpecularLighting = { ...lighting!, glossy: { bands, coefficients: glossy }, ...(problem.baseSources ? { base: problem.baseSources } : {}) };
    const gain = base ? { gain: { bands, coefficients: this.gain.slice() } } : {};
    return { sh: turn(shPart), diffuse: turn({ bands, coefficients: total }), specular: specularLighting, rounds, converged, objective, ...gain };
  }

  /** Forget the warm start (the next solve starts from nothing). */
  reset(): void {
    this.sh = null;
    for (const s of this.shSolvers) s.reset();
  }

  /** What the SH part c adds to the lights' problem (SpecularDesign's coupling). */
  private coupling(problem: Problem, cells: SpecularCells, projections: Float64Array, c: Float64Array, F: Float64Array | null): SpecularCoupling {
    const { ne, n, bands, factors, albedo, ks } = problem, count = cells.count;
    const given = new Float64Array(3 * count);
    const givenAt = (directions: Float64Array, points: number, out: Float64Array) => {
      lobeViewOfSH(factors, c, bands, directions, points, out);
      addBaseHighlight(problem, directions, points, out);
    };
    givenAt(cells.directions, count, given);
    const gram: SpecularCoupling['gram'] = [null, null, null];
    if (F) {
      for (let ch = 0; ch < 3; ch++) {
        if (!(ks[ch] > 0) || !(albedo[ch] > 0)) continue;
        const s = albedo[ch] / ks[ch];
        // Q = s P F (units × n); f = s² Pᵀ (rhs_d − H_d c).
        const Q = new Float64Array(count * n), f = new Float64Array(count);
        const residual = new Float64Array(n);
        for (let i = 0; i < n; i++) {
          let v = ne.rhs[ch * n + i];
          for (let j = 0; j < n; j++) v -= ne.H[i * n + j] * c[3 * j + ch];
          residual[i] = v;
        }
        for (let p = 0; p < count; p++) {
          let fp = 0;
          for (let i = 0; i < n; i++) fp += projections[p * n + i] * residual[i];
          f[p] = s * s * fp;
          for (let k = 0; k < n; k++) {
            let q = 0;
            for (let i = k; i < n; i++) q += projections[p * n + i] * F[i * n + k];
            Q[p * n + k] = s * q;
          }
        }
        gram[ch] = { Q, rank: n, f };
      }
    }
    return {
      given,
      givenAt,
      gram,
    };
  }

  /** The SH part minimising E with the lights held: per channel, the diffuse rows plus the units' rows. */
  private shStep(problem: Problem, lights: LightState): Float64Array {
    const { ne, n, albedo, ks, settings } = problem, { system } = lights, count = system.count;
    const rows = unitRows(system, problem.factors, problem.bands, n);
    const used = bandsToUse(problem, rows, count);
    const lightsSH = lightsProjection(lights, n);
    const baseSeen = seenOfBase(problem, system);
    const c = new Float64Array(3 * n);
    for (let ch = 0; ch < 3; ch++) {
      const a2 = albedo[ch] * albedo[ch], k2 = ks[ch] * ks[ch];
      const channel = new NormalEquations(n);
      for (let k = 0; k < n * n; k++) channel.H[k] = a2 * ne.H[k];
      addOuterProducts(channel.H, rows, count, n, k2);
      // Diffuse: α² (rhs_d − H_d P w); units: κ² Σ_p row_p (b_p − (A w)_p).
      for (let i = 0; i < n; i++) {
        let v = ne.rhs[ch * n + i];
        for (let j = 0; j < n; j++) v -= ne.H[i * n + j] * lightsSH[3 * j + ch];
        let u = 0;
        for (let p = 0; p < count; p++) u += rows[p * n + i] * (system.targets[3 * p + ch] - system.lit[3 * p + ch] - baseSeen[3 * p + ch]);
        channel.rhs[ch * n + i] = a2 * v + k2 * u;
      }
      channel.rows = ne.rows + count;
      const gram = problem.grams?.[ch];
      if (gram) {
        // In the gain's coefficients γ (c = Γ γ), γ ≥ −1.
        channel.H.set(congruence(gram, channel.H, n));
        channel.rhs.set(gramTimes(gram, n, channel.rhs, n, 1, ch * n), ch * n);
      }
      const result = this.shSolvers[ch].solve(channel, { maxBands: used, nonNegative: settings.nonNegative, adaptive: false, floor: gram ? -1 : 0 });
      if (gram) {
        const correction = gramTimes(gram, n, result.coefficients, used * used, 3, ch);
        for (let i = 0; i < n; i++) c[3 * i + ch] = correction[i];
        for (let i = 0; i < used * used; i++) this.gain[3 * i + ch] = result.coefficients[3 * i + ch];
      } else {
        for (let i = 0; i < used * used; i++) c[3 * i + ch] = result.coefficients[3 * i + ch];
      }
    }
    return c;
  }

  /**
   * The joint minimum of E over the SH part and the lights lit now (the others held at zero), per
   * channel one QP by the dual active-set method: variables [c; w_lit], constraints L_SH ≥ 0 on
   * the constraint directions and w ≥ 0, normal matrix
   *   [α² H_d + κ² GᵀG,   α² H_d Pᵀ + κ² Gᵀ A;   ·,   α² P H_d Pᵀ + κ² (AᵀA + L)]
   * (G the units' SH rows, A the lights' columns, P their SH projections, L the spread prior). Sets the lights'
   * intensities to its answer and returns the SH part.
   */
  private jointStep(problem: Problem, lights: LightState, specular: SpecularDesign): Float64Array {
    const { ne, n, albedo, ks } = problem, { system, w: w0, projections } = lights, count = system.count;
    const lit: number[] = [];
    for (let p = 0; p < count; p++) if (w0[3 * p] > 0 || w0[3 * p + 1] > 0 || w0[3 * p + 2] > 0) lit.push(p);
    const columns = lit.map((p) => specular.lightColumn(p));
    const spread = specular.lightSpread();
    const G = unitRows(system, problem.factors, problem.bands, n);
    const used = bandsToUse(problem, G, count);
    const nc = used * used, k = lit.length;
    // Channel-free blocks: GᵀG, GᵀA, AᵀA, H_d Pᵀ, P H_d Pᵀ.
    const GtG = new Float64Array(nc * nc);
    addOuterProducts(GtG, restrict(G, count, n, nc), count, nc, 1);
    const GtA = new Float64Array(nc * k), AtA = new Float64Array(k * k), HdPt = new Float64Array(nc * k), PHdPt = new Float64Array(k * k);
    // H_d P_j for each lit light (n values each).
    const HdP = new Float64Array(k * n);
    for (let j = 0; j < k; j++) {
      const pj = lit[j] * n;
      for (let i = 0; i < n; i++) {
        let h = 0;
        for (let l = 0; l < n; l++) h += ne.H[i * n + l] * projections[pj + l];
        HdP[j * n + i] = h;
      }
    }
    for (let j = 0; j < k; j++) {
      const a = columns[j];
      for (let i = 0; i < nc; i++) {
        let s = 0;
        for (let q = 0; q < count; q++) s += G[q * n + i] * a[q];
        GtA[i * k + j] = s;
        HdPt[i * k + j] = HdP[j * n + i];
      }
      for (let m = 0; m <= j; m++) {
        const b = columns[m], pm = lit[m] * n;
        let s = 0, h = 0;
        for (let q = 0; q < count; q++) s += a[q] * b[q];
        for (let i = 0; i < n; i++) h += projections[pm + i] * HdP[j * n + i];
        AtA[j * k + m] = AtA[m * k + j] = s;
        PHdPt[j * k + m] = PHdPt[m * k + j] = h;
      }
    }
    const { A: directions, m } = constraintMatrix(used);
    const c = new Float64Array(3 * n), w = new Float64Array(3 * count);
    const baseSeen = seenOfBase(problem, system);
    for (let ch = 0; ch < 3; ch++) {
      const a2 = albedo[ch] * albedo[ch], k2 = ks[ch] * ks[ch];
      const kw = ks[ch] > 0 ? k : 0, N = nc + kw; // no highlight in this channel: no lights in it either
      const H = new Float64Array(N * N), g = new Float64Array(N);
      for (let i = 0; i < nc; i++) {
        for (let j = 0; j < nc; j++) H[i * N + j] = a2 * ne.H[i * n + j] + k2 * GtG[i * nc + j];
        for (let j = 0; j < kw; j++) H[i * N + nc + j] = H[(nc + j) * N + i] = a2 * HdPt[i * k + j] + k2 * GtA[i * k + j];
        let gb = 0;
        for (let q = 0; q < count; q++) gb += G[q * n + i] * (system.targets[3 * q + ch] - baseSeen[3 * q + ch]);
        g[i] = a2 * ne.rhs[ch * n + i] + k2 * gb;
      }
      for (let j = 0; j < kw; j++) {
        for (let l = 0; l < kw; l++) H[(nc + j) * N + nc + l] = a2 * PHdPt[j * k + l] + k2 * (AtA[j * k + l] + spread.entry(lit[j], lit[l]));
        let pr = 0, ab = 0;
        for (let i = 0; i < n; i++) pr += projections[lit[j] * n + i] * ne.rhs[ch * n + i];
        for (let q = 0; q < count; q++) ab += columns[j][q] * (system.targets[3 * q + ch] - baseSeen[3 * q + ch]);
        g[nc + j] = a2 * pr + k2 * ab;
      }
      const gram = problem.grams?.[ch];
      if (gram) toGain(gram, H, g, N, nc);
      const x = solveNonNegativeQP(H, g, N, directions, m, nc, gram ? -1 : 0);
      if (gram) {
        const correction = gramTimes(gram, nc, x, nc);
        for (let i = 0; i < nc; i++) { c[3 * i + ch] = correction[i]; this.gain[3 * i + ch] = x[i]; }
      } else {
        for (let i = 0; i < nc; i++) c[3 * i + ch] = x[i];
      }
      for (let j = 0; j < kw; j++) w[3 * lit[j] + ch] = x[nc + j];
    }
    specular.setIntensities(w);
    return c;
  }

  /** E(c, w) for the lights as last solved, all channels. */
  private objective(problem: Problem, c: Float64Array, lights: LightState): number {
    const { ne, n, albedo, ks } = problem, { system } = lights, count = system.count;
    const given = new Float64Array(3 * count);
    lobeViewOfSH(problem.factors, c, problem.bands, system.directions, count, given);
    addBaseHighlight(problem, system.directions, count, given);
    const x = lightsProjection(lights, n);
    for (let k = 0; k < 3 * n; k++) x[k] += c[k];
    let total = 0;
    for (let ch = 0; ch < 3; ch++) {
      if (ne.rows > 0) {
        let quadratic = 0, linear = 0;
        for (let i = 0; i < n; i++) {
          let hx = 0;
          for (let j = 0; j < n; j++) hx += ne.H[i * n + j] * x[3 * j + ch];
          quadratic += x[3 * i + ch] * hx;
          linear += x[3 * i + ch] * ne.rhs[ch * n + i];
        }
        total += albedo[ch] * albedo[ch] * Math.max(0, quadratic - 2 * linear + ne.bb[ch]);
      }
      if (ks[ch] > 0) {
        for (let p = 0; p < count; p++) {
          const r = system.lit[3 * p + ch] + system.roots[p] * given[3 * p + ch] - system.targets[3 * p + ch];
          total += ks[ch] * ks[ch] * r * r;
        }
        total += ks[ch] * ks[ch] * lights.spread.energy(lights.w, 3, ch);
      }
    }
    return total;
  }
}

/** out += the base's own highlight (its map prefiltered for the lobe) along each of `count` directions. */
function addBaseHighlight(problem: Problem, directions: Float64Array, count: number, out: Float64Array): void {
  const sources = problem.baseSources;
  if (!sources) return;
  const value = new Float64Array(3);
  for (let p = 0; p < count; p++) {
    prefilteredRadiance(sources, problem.kernel, directions[3 * p], directions[3 * p + 1], directions[3 * p + 2], value);
    for (let ch = 0; ch < 3; ch++) out[3 * p + ch] += value[ch];
  }
}

/** Per unit and channel, √W_p × the base's highlight at its mirror centroid (as the units' rows weigh it); zero without a base. */
function seenOfBase(problem: Problem, units: SpecularCells): Float64Array {
  const out = new Float64Array(3 * units.count);
  addBaseHighlight(problem, units.directions, units.count, out);
  for (let p = 0; p < units.count; p++) for (let ch = 0; ch < 3; ch++) out[3 * p + ch] *= units.roots[p];
  return out;
}

/** The lights' SH projection Σ_p P_p w_p, coefficient-major RGB at n coefficients. */
function lightsProjection(lights: LightState, n: number): Float64Array {
  const { projections, w } = lights, out = new Float64Array(3 * n);
  for (let p = 0; p < projections.length / n; p++) {
    for (let i = 0; i < n; i++) for (let ch = 0; ch < 3; ch++) out[3 * i + ch] += projections[p * n + i] * w[3 * p + ch];
  }
  return out;
}

/** The SH part's band count: as the uncoupled solve adapts it, on all the rows it answers to. */
function bandsToUse(problem: Problem, unitRowsOf: Float64Array, count: number): number {
  const { ne, n, bands, settings } = problem;
  if (!settings.adaptive || problem.grams) return bands; // (a gain keeps every band: Γ mixes them)
  const combined = ne.H.slice();
  addOuterProducts(combined, unitRowsOf, count, n, 1);
  return adaptiveBands(numericalRank(combined, n), bands);
}

/** Each unit's SH row √W_p Ĝ_p, Ĝ_p,i = K̂_l(i) Y_i(ρ̄_p): units.count × n. */
function unitRows(units: SpecularCells, factors: Float64Array, bands: number, n: number): Float64Array {
  const rows = new Float64Array(units.count * n), y = new Float64Array(n);
  for (let p = 0; p < units.count; p++) {
    evalSH(bands, units.directions[3 * p], units.directions[3 * p + 1], units.directions[3 * p + 2], y);
    for (let l = 0, i = 0; l < bands; l++) for (; i < (l + 1) * (l + 1); i++) rows[p * n + i] = units.roots[p] * factors[l] * y[i];
  }
  return rows;
}

/** The first `width` values of each of `count` rows of length n. */
function restrict(rows: Float64Array, count: number, n: number, width: number): Float64Array {
  const out = new Float64Array(count * width);
  for (let p = 0; p < count; p++) out.set(rows.subarray(p * n, p * n + width), p * width);
  return out;
}

/**
 * The joint problem (N × N, its first nc variables the SH block) in the gain's coefficients:
 * with x = diag(Γ, I) x′, H ← diag(Γ, I) H diag(Γ, I) and g ← diag(Γ, I) g, in place.
 */
function toGain(gram: Float64Array, H: Float64Array, g: Float64Array, N: number, nc: number): void {
  const block = new Float64Array(nc * nc);
  for (let i = 0; i < nc; i++) for (let j = 0; j < nc; j++) block[i * nc + j] = H[i * N + j];
  const inGain = congruence(gram, block, nc);
  for (let i = 0; i < nc; i++) for (let j = 0; j < nc; j++) H[i * N + j] = inGain[i * nc + j];
  for (let j = nc; j < N; j++) {
    const column = gramTimes(gram, nc, H, nc, N, j); // Γ H_cw, column j
    for (let i = 0; i < nc; i++) H[i * N + j] = H[j * N + i] = column[i];
  }
  g.set(gramTimes(gram, nc, g, nc), 0);
}

/**
 * min ½xᵀHx − gᵀx subject to L_SH ≥ floor (≤ 0) on the constraint directions (`directions`, m × nc,
 * on the first nc variables) and the rest ≥ 0, by the dual active-set QP on the problem scaled as
 * LightingSolver scales its own (H by its mean diagonal, a ridge of RIDGE, g by its largest entry).
 */
function solveNonNegativeQP(H: Float64Array, g: Float64Array, N: number, directions: Float64Array, m: number, nc: number, floor = 0): Float64Array {
  let trace = 0, gMax = 0;
  for (let i = 0; i < N; i++) { trace += H[i * N + i]; gMax = Math.max(gMax, Math.abs(g[i])); }
  const x = new Float64Array(N);
  if (!(trace > 0) || gMax === 0) return x;
  const scaleH = trace / N;
  const Hs = new Float64Array(N * N), gs = new Float64Array(N);
  for (let i = 0; i < N; i++) {
    for (let j = 0; j < N; j++) Hs[i * N + j] = H[i * N + j] / scaleH;
    Hs[i * N + i] += RIDGE;
    gs[i] = g[i] / gMax;
  }
  const C = new Float64Array((m + N - nc) * N);
  for (let j = 0; j < m; j++) for (let i = 0; i < nc; i++) C[j * N + i] = directions[j * nc + i];
  for (let j = nc; j < N; j++) C[(m + j - nc) * N + j] = 1;
  let lower: Float64Array | undefined;
  if (floor < 0) {
    lower = new Float64Array(m + N - nc); // (the lights' rows stay at w ≥ 0)
    lower.fill(floor * (scaleH / gMax), 0, m);
  }
  const qp = new DualActiveSetQP(N);
  qp.setHessian(Hs);
  const result = qp.solve(gs, C, m + N - nc, { lower });
  for (let i = 0; i < N; i++) x[i] = result.x[i] * (gMax / scaleH);
  for (let i = nc; i < N; i++) x[i] = Math.max(0, x[i]);
  return x;
}

/** H += scale · Σ_p r_p r_pᵀ over `count` rows of length n. */
function addOuterProducts(H: Float64Array, rows: Float64Array, count: number, n: number, scale: number): void {
  for (let p = 0; p < count; p++) {
    for (let i = 0; i < n; i++) {
      const v = scale * rows[p * n + i];
      if (v === 0) continue;
      for (let j = 0; j < n; j++) H[i * n + j] += v * rows[p * n + j];
    }
  }
}

/**
 * Lower-triangular F with F Fᵀ = H (Cholesky), H symmetric positive semi-definite: with few
 * painted vertices H is singular, so a ridge of 1e-12 of its mean diagonal is added (a change
 * far below the solve's own ridge, LightingSolver RIDGE).
 */
function gramFactor(H: Float64Array, n: number): Float64Array {
  let trace = 0;
  for (let i = 0; i < n; i++) trace += H[i * n + i];
  const F = new Float64Array(n * n), shifted = H.slice();
  for (let ridge = 1e-12; ridge < 1; ridge *= 100) {
    for (let i = 0; i < n; i++) shifted[i * n + i] = H[i * n + i] + ridge * (trace / n);
    if (choleskyFactor(shifted, n, F)) return F;
  }
  throw new Error('coupled solve: the diffuse normal matrix has no factor');
}

/** A lighting's coefficients, coefficient-major RGB, padded with zeros to n coefficients. */
function padded(lighting: DesignLighting, n: number): Float64Array {
  const out = new Float64Array(3 * n);
  out.set(lighting.coefficients.subarray(0, Math.min(lighting.coefficients.length, 3 * n)));
  return out;
}
