// The specular half of a design (paper §3.1 "Specular Brush", §4.2): painted highlights →
// lights in a cube map whose shading from the painting eye is the painted colour.
//
// Every painted vertex i (nearest specular stroke wins, as for diffuse strokes), seen from its
// stroke's eye e_i, has μ_i = n·v and mirror direction r_i = 2μ_i n − v; in the design's frame
// ρ_i = R_s⁻¹ r_i, R_s the stroke's `rotation` (docs/contract.md: a stroke counts in the frame it was
// painted in, exactly as DiffuseDesign treats its rows). The shading of specularShading.ts is
//   S_i = k_s ⊙ g(μ_i) P(ρ_i),   P(ρ) = Σ_u K(ρ · d_u) E_u   (the source level's texel powers).
// A brushed stroke paints a region, not only its vertices (the paper back-projects the painted
// region into the cube map): where a face's corners reflect directions over half a cell apart (a
// curved surface), points inside the face join the constraints (placeFace), so the lights fill
// the face's mirror image, and a spread prior between the lights that the painted surface joins
// (lightSpread.ts) keeps them one light there instead of a few beads that only the painting eye
// sees as one highlight.
// The mirror directions are grouped into cells (mirrorCells.ts: a cube grid at 0.45 of the lobe's
// half-maximum angle h; inside the painted region — a coarse cell of 2 × 2 whose eight neighbours
// hold paint too — the four make one unit). Each unit c holds one light along ℓ_c (its centroid,
// or its outermost member at the painted region's edge) with intensity w_c (RGB): a unit of one
// point keeps that point's footprint light b̂ of lightFootprint.ts, a unit of many a bilinear
// light on the source level (bilinearSourceFootprint). And it is one row of the fit: its members'
// weights W_c = Σ g_i², their g²-weighted centroid ρ̄_c, and target τ_c = Σ g_i t_i / W_c
// (t_i = colour_i / k_s), so that
//   Σ_{i ∈ c} (g_i a(ρ_i)·w − t_i)² ≈ W_c (a(ρ̄_c)·w − τ_c)² + const,
// exact when a unit holds one point and to first order in its spread otherwise (the centroid
// cancels the linear term). a_d(ρ) = Σ_u p_du K(ρ · d_u), p_du the share of light d's power in
// source texel u. Per channel the intensities solve
//   min Σ_c W_c (a(ρ̄_c)·w − τ_c)² + wᵀ L w  subject to  w ≥ 0   (L the spread prior)
// on the n × n matrix A_cd = √W_c a_d(ρ̄_c) by Lawson–Hanson (nnls.ts), several variables entering
// per gradient (batch, lights closer than two half-maximum angles never together), stopping when
// no light left out would lower the fit at 1e-6 of the initial rate, with the normal matrix's
// entries kept between solves (GramCache) and rows in blocks of nearby directions so products
// skip what lies behind a light (K = 0 there). A sparse design (points 0.7 h apart or more, no
// face between them painted whole) is therefore exactly the one-light-per-painted-point solve of
// denseSpecularSolve.ts; a broad sheen of thousands of vertices costs what its units cost: n is at
// most the number of cells the strokes reach (about 1,900 for Phong 20; a broad 8,000-vertex sheen
// makes ~600 units), and memory is n² doubles for A. Where a non-negative exact solution exists
// and the prior joins none of its lights the fit is exact; otherwise it is the least-squares best
// with the prior, and solve().fit reports how close it came at every painted vertex
// (specularFit.ts).
//
// Incremental: a vertex that changes hands moves between cells; at the next solve only the units
// whose members changed (and the neighbours of cells that filled or emptied, whose lights may move
// to or from the edge) recompute their row and column of A — O(n · footprint) each — and the Gram
// cache gets a rank-two correction per changed row, so a painted segment costs that plus a
// warm-started NNLS, not a rebuild. A live update (`live`) goes further: it re-solves only the
// lights within LIVE_RADIUS of what changed, at most LIVE_LIT lit ones nearest it, the others
// held — block coordinate descent, exact for the block — and estimates the fit at the units; a
// live update that changes nothing returns the last result. The next full solve settles the whole.

import type { Stroke } from '../formats/Session.ts';
import type { Quaternion } from '../math/geometry.ts';
import type { TriangleMesh } from '../mesh/TriangleMesh.ts';
import { StrokeAssignment } from '../strokes/StrokeAssignment.ts';
import { StrokeError } from '../strokes/StrokeError.ts';
import { targetsOf, type PaintTargets } from '../strokes/paintTargets.ts';
import { createCubeMap, cubeTexelDirections, texelAngle } from './CubeMap.ts';
import { DEFAULT_SPECULAR_FACE_SIZE, type SpecularLobe, type SpecularMaterial } from './SpecularMaterial.ts';
import type { SpecularFit, SpecularLighting } from './SpecularLighting.ts';
import { kernelAt, lobeHalfMaxAngle, lobeKernel, viewScaleFunction, type LobeKernel } from './specularLobe.ts';
import { bilinearSourceFootprint, footprintRadius, lightFootprint, sourceFootprint, sourceLightPicture, type LightFootprint, type SourceFootprint } from './lightFootprint.ts';
import { recommendedFaceSize, sourceLevelSize, specularSources } from './specularSources.ts';
import { pointMirror, vertexMirror } from './specularShading.ts';
import { vertexFaces, type VertexFaces } from '../mesh/vertexFaces.ts';
import { isIdentityQuaternion } from '../rotation/quaternion.ts';
import { nnlsSystem } from './nnls.ts';
import { CELL_FRACTION, cellFaceSize, cellLightDirection, cellNeighbours, cellOfDirection, coarseCellOf, fineCellsOf } from './mirrorCells.ts';
import { GramCache } from './GramCache.ts';
import { LightSpread, SPREAD } from './lightSpread.ts';
import { evalSH } from '../sh/basis.ts';
import { fitOfShading, shadeDirections } from './specularFit.ts';
import { grewAlongPath, grewVertexList, sameGeometry } from '../strokes/strokeChanges.ts';

export interface SpecularDesignOptions {
  /** Smallest cube face size (default 128); sharp lobes get a larger one (recommendedFaceSize). */
  faceSize?: number;
}

export { DEFAULT_SPECULAR_FACE_SIZE };

/**
 * The units (rows) of the lights' problem as a coupled solve (coupledSolve.ts) sees them, in the
 * design's canonical order: unit p's g²-weighted mirror centroid ρ̄_p and √W_p.
 */
export interface SpecularCells {
  count: number;
  /** ρ̄_p, 3 per unit, design frame. */
  directions: Float64Array;
  /** √W_p. */
  roots: Float64Array;
}

/** What the rest of the environment adds to the lights' problem (coupledSolve.ts), per unit and light. */
export interface SpecularCoupling {
  /**
   * P_rest(ρ̄_p) per unit, RGB: the lobe's view of the rest of the light (∫ K(ρ̄_p · ω) L_rest(ω) dω),
   * which the lights' highlight need not supply, so it comes off the unit's target.
   */
  given: Float64Array;
  /** The same at any design-frame directions (3 per point), for the fit at every painted vertex. */
  givenAt(directions: Float64Array, count: number, out: Float64Array): void;
  /**
   * Per channel (null: nothing): Q, units × `rank` row-major, and f, one per light: the objective
   * gains ‖Qᵀw‖² − 2 f·w (the diffuse rows the lights also light), in the units' scale.
   */
  gram: ({ Q: Float64Array; rank: number; f: Float64Array } | null)[];
}

/** After a solve: each unit's target b_p = Σ g_i t_i / √W_p and the lights' part of it, (A w)_p, RGB. */
export interface SpecularCellSystem extends SpecularCells {
  targets: Float64Array;
  lit: Float64Array;
}

/** Variables entering per gradient evaluation: a sixteenth of the lights (at least one). */
const BATCH_FRACTION = 1 / 16;
/** Row blocks a cube face edge: K is 0 behind a light, so most products skip a third of the rows or more. */
const BLOCK_GRID = 3;
/**
 * The NNLS stops when no light left out would lower the objective at a rate above this fraction of
 * the largest at the start: past that, broad designs spend most of the solve swapping near-equal
 * neighbours for the last fraction of a percent of the fit (a broad 8,130-vertex sheen on the
 * bunny: at 1e-7 instead, rms error 0.017 % of the paint instead of 0.035 % for Phong 20, 0.380 %
 * instead of 0.382 % for GGX 0.45, in 30–40 % more time).
 */
const TOLERANCE = 1e-6;
/** A live update re-solves the lights within this many half-maximum angles of what changed… */
const LIVE_RADIUS = 2.5;
/** … with at most this many NNLS gradient evaluations. */
const LIVE_PASSES = 2;
/** … and at most this many of them lit (the rest held). */
const LIVE_LIT = 96;
/** Below this many lights a live update whose block is most of them re-solves them all. */
const SMALL_DESIGN = 128;
/** Lights entering together are at least this many half-maximum angles apart. */
const CONFLICT_ANGLE = 2;
/**
 * Across a painted face, mirror directions are sampled at most this many cells apart (a cell is
 * CELL_FRACTION of the half-maximum angle): under one, so no cell inside the face is skipped.
 */
const SAMPLE_SPACING = 0.5;
/** At most this many lattice steps along a face's edge (a mirror spread of 24 cells: a face across a crease). */
const MAX_FACE_STEPS = 48;
/** A stroke with fewer painted vertices than this per fine mirror cell they are in is sparse (settleFaces). */
const DENSE_VERTICES = 2;
/** A face's samples together weigh this many vertices (a closed triangle mesh has twice as many faces as vertices). */
const FACE_SHARE = 0.5;

/**
 * A face's lattice of `steps` steps an edge: the points (i, j), i, j ≥ 0, i + j ≤ steps, at
 * barycentric weights (1 − (i + j)/steps, i/steps, j/steps) of its corners a, b, c, row by row
 * (j, then i); (0, 0), (steps, 0) and (0, steps) are the corners.
 */
function latticeIndex(steps: number, i: number, j: number): number {
  return j * (steps + 1) - (j * (j - 1)) / 2 + i;
}

function latticeSize(steps: number): number {
  return ((steps + 1) * (steps + 2)) / 2;
}

/** A face that may hold samples (placeFace): its stroke, lattice size and, once built, its lattice. */
interface FaceSamples {
  owner: number;
  steps: number;
  lattice: FaceLattice | null;
}

/**
 * A face's lattice points grouped by fine cell (buildLattice): each group's mean mirror direction,
 * mean μ and share of the face's weight; the slot of each group that is a constraint now (−1: its
 * cell holds a painted vertex, which stands for it); and the pairs of fine cells the lattice joins
 * (min · 6M² + max).
 */
interface FaceLattice {
  cells: Int32Array;
  /** x, y, z, μ, share per group. */
  groups: Float64Array;
  slots: Int32Array;
  joins: number[];
}

function sameLobe(a: SpecularLobe, b: SpecularLobe): boolean {
  if (a.model !== b.model) return false;
  return a.model === 'phong' ? a.shininess === (b as typeof a).shininess : a.roughness === (b as typeof a).roughness;
}

export class SpecularDesign {
  private strokes: Stroke[] = [];
  private readonly assignment: StrokeAssignment;
  private material: SpecularMaterial;
  private readonly minimumFaceSize: number;
  private size = 0;
  private level = 0;
  private radius = 0;
  /** Fine and coarse mirror-cell grids (faces of cells × cells, coarse × coarse; cells = 2·coarse). */
  private cells = 2;
  private coarse = 1;
  private conflictCos = 1;
  private kernel: LobeKernel = () => 0;
  private viewScale: (mu: number) => number = () => 1;
  private levelDirections: Float64Array = new Float64Array(0);

  // Painted vertices that are constraints, in slots.
  private readonly slotOfVertex: Int32Array;
  /** The vertex of each slot, or −1 for a sample inside a painted face. */
  private vertexOfSlot = new Int32Array(0);
  /** Each slot's place in the canonical order: its vertex, or after every vertex by face and lattice point. */
  private orderOfSlot = new Float64Array(0);
  private readonly faces: VertexFaces;
  /** Each face one brushed stroke paints whole whose corners reflect over half a cell apart (placeFace). */
  private faceSamples = new Map<number, FaceSamples>();
  /** Painted vertices (not samples) per fine cell: a face's samples fill only the cells none is in. */
  private vertexCells = new Map<number, number>();
  /** The faces with a sample group in each fine cell, and those whose groups must be looked at again. */
  private facesOfCell = new Map<number, Set<number>>();
  private dirtyFaces = new Set<number>();
  /** The strokes (indices) whose faces hold samples (settleFaces). */
  private sparseStrokes = new Set<number>();
  /** Largest angle between neighbouring mirror directions across a painted face, before samples are put between. */
  private sampleSpacing = 0;
  private strokeOfSlot = new Int32Array(0);
  /** Fine mirror cell of each slot's direction (−1: none yet). */
  private fineOfSlot = new Int32Array(0);
  private rho = new Float64Array(0);
  private g = new Float64Array(0);
  private g2 = new Float64Array(0);
  private freeSlots: number[] = [];
  private painted = 0;
  /** 1 for painted vertices whose eye sees their back (no constraint). */
  private readonly unseen: Uint8Array;
  private readonly mirror = new Float64Array(3);

  // Mirror cells (mirrorCells.ts): painted slots per fine cell, painted count per coarse cell.
  private fineMembers = new Map<number, number[]>();
  private coarseCount = new Map<number, number>();
  /** Coarse cells whose units must be worked out again, and fine cells that filled or emptied. */
  private dirtyCoarse = new Set<number>();
  private flippedFine = new Set<number>();
  /** The units (rows and lights of the solve) standing for each coarse cell. */
  private unitsOfCoarse = new Map<number, number[]>();
  // Units, in slots: a fine cell, or a whole interior coarse cell (key 6·fine² + coarse index).
  private cellOfTexel = new Map<number, number>();
  private texelOfCell = new Int32Array(0);
  private members: number[][] = [];
  private cellWeight = new Float64Array(0);
  private rowDirection = new Float64Array(0);
  private lightDirection = new Float64Array(0);
  /** ρ̄·ℓ at or below which a row sees none of the light (its footprint is all behind). */
  private behind = new Float64Array(0);
  private footprints: (LightFootprint | null)[] = [];
  private sourceFootprints: (SourceFootprint | null)[] = [];
  /** 1: one painted point's footprint light; 2: a cell's bilinear light (0: none). */
  private lightKind = new Uint8Array(0);
  private weights = new Float64Array(0);
  private freeCells: number[] = [];
  private cellCount = 0;
  /** Cells whose members changed since the last solve. */
  private changed = new Set<number>();
  /** How many lights' footprints use each source texel, and the texels in use. */
  private sourceUse = new Int32Array(0);
  private sourceList = new Int32Array(0);
  /** The used source texels' directions, 3 each in sourceList's order, so fillRow's kernel reads them in sequence. */
  private sourceDirections = new Float64Array(0);
  private sourceListStale = true;
  private krow = new Float64Array(0);
  private sourceValues = new Float64Array(0);
  private packed = { light: new Float64Array(0), behind: new Float64Array(0), start: new Int32Array(1), texels: new Int32Array(0), fractions: new Float64Array(0) };

  // A over the cells in the matrix, in canonical order (by cell index): A[d·n + c] = A_cd.
  private order = new Int32Array(0);
  private position = new Int32Array(0);
  private A = new Float64Array(0);
  /** The buffer A was copied out of at the last structural change, reused by the next (every entry is rewritten). */
  private spareA = new Float64Array(0);
  private readonly gram = new GramCache();
  /** The spread prior between joined lights (lightSpread.ts), canonical positions; remade when A changes. */
  private spread = LightSpread.none;
  private spreadStale = true;
  /** Rows of A come in blocks of nearby directions (bucket of the unit's cell, BLOCK_GRID² a face): block k is rows bucketStart[k] … bucketStart[k+1]−1. */
  private bucketStart = new Int32Array(1);
  private bucketOfCell = new Int32Array(0);
  /** Per column (canonical position), the row blocks where it has an entry (ascending), and as a mask. */
  private columnBlocks: Int32Array[] = [];
  private columnMask = new Uint8Array(0);
  private readonly neighbours = new Int32Array(8);
  /** Directions (3 each) of the rows and lights that changed since the last solve, and the live block's reach. */
  private touched: number[] = [];
  /** The right-hand sides of the last solve (cellTargets), to tell a live update that changed nothing. */
  private solvedTargets: Float64Array = new Float64Array(0);
  /** The last solve's coupling (its lights' share of each unit's highlight excludes `given`). */
  private coupling: SpecularCoupling | null = null;
  /** The last solve's result (cleared by anything that changes the design), for a live update that changes nothing. */
  private last: SpecularLighting | null = null;
  private liveCos = 1;

  constructor(readonly mesh: TriangleMesh, material: SpecularMaterial, options: SpecularDesignOptions = {}) {
    this.assignment = new StrokeAssignment(mesh);
    this.slotOfVertex = new Int32Array(mesh.positions.length / 3).fill(-1);
    this.faces = vertexFaces(mesh);
    this.unseen = new Uint8Array(mesh.positions.length / 3);
    this.minimumFaceSize = options.faceSize ?? DEFAULT_SPECULAR_FACE_SIZE;
    this.material = { ...material, specular: [...material.specular] } as SpecularMaterial;
    this.configureLobe();
  }

  /** Face size of the cube for the current lobe (at least the requested size). */
  get faceSize(): number {
    return this.size;
  }

  /** Face size of the source level shading sums over (specularSources.ts). */
  get levelSize(): number {
    return this.level;
  }

  /** Painted vertices used as constraints (seen from their eye). */
  get paintedVertexCount(): number {
    return this.painted;
  }

  /** Cells of mirror directions the painted vertices occupy: the solve's unknowns (one light each). */
  get cellCountInUse(): number {
    return this.cellCount;
  }

  /** The specular strokes' painted vertices with their colours, in vertex order. */
  targets(): PaintTargets {
    return targetsOf(this.assignment.owner, this.strokes);
  }

  /**
   * Replaces every stroke (only specular ones are used): rebuilds assignment and cells — unless
   * only colours changed (a recoloured stroke), which needs no more than a new solve.
   */
  setStrokes(strokes: readonly Stroke[]): void {
    if (strokes.length === this.strokes.length && strokes.every((s, k) => sameGeometry(s, this.strokes[k]))) {
      this.strokes = [...strokes];
      return;
    }
    this.strokes = [...strokes];
    this.assignment.clear();
    this.reset();
    this.strokes.forEach((stroke, index) => {
      if (stroke.kind === 'specular') {
        this.checkEye(stroke);
        this.assignment.claim(index, stroke);
      }
    });
    const owner = this.assignment.owner;
    for (let v = 0; v < owner.length; v++) if (owner[v] >= 0) this.place(v);
  }

  /**
   * While a stroke is being drawn (as DiffuseDesign.updateLastStroke): a new id is appended;
   * a path that only grew visits its new segments, a vertex list that only grew claims its new
   * vertices; anything else rebuilds.
   */
  updateLastStroke(stroke: Stroke): void {
    const last = this.strokes.length - 1;
    const previous = last >= 0 ? this.strokes[last] : undefined;
    if (!previous || previous.id !== stroke.id) {
      this.strokes.push(stroke);
      if (stroke.kind === 'specular') this.claimIncrementally(this.strokes.length - 1, stroke, 0);
      return;
    }
    this.strokes[last] = stroke;
    if (stroke.kind !== 'specular' && previous.kind !== 'specular') return;
    if (sameGeometry(previous, stroke)) return; // recoloured: the solve reads the new colour
    if (grewAlongPath(previous, stroke)) this.claimIncrementally(last, stroke, previous.path!.length);
    else if (grewVertexList(previous, stroke)) this.claimIncrementally(last, stroke, 0);
    else this.setStrokes(this.strokes);
  }

  /** A new material: a new lobe rebuilds the lights; a new k_s only rescales the targets. */
  setMaterial(material: SpecularMaterial): void {
    const lobeChanged = !sameLobe(material, this.material);
    this.material = { ...material, specular: [...material.specular] } as SpecularMaterial;
    this.last = null;
    if (!lobeChanged) return;
    this.configureLobe();
    this.reset();
    const owner = this.assignment.owner;
    for (let v = 0; v < owner.length; v++) if (owner[v] >= 0) this.place(v);
  }

  /**
   * Solves the intensities and builds the cube; `rotation` is the session rotation. By default
   * the NNLS starts from the previous intensities (cheap while painting); `warmStart: false`
   * solves from scratch, exactly as a fresh design of the same strokes does (for exports that
   * must match the command line light for light — the fits agree to the NNLS's stopping
   * tolerance either way). `live`: a painting update (see the header), fit estimated.
   */
  solve(rotation: Quaternion, options: { warmStart?: boolean; live?: boolean; couple?: (cells: SpecularCells) => SpecularCoupling } = {}): SpecularLighting {
    const live = options.live === true;
    const warm = live || (options.warmStart ?? true);
    this.refresh(!warm);
    const n = this.order.length;
    const targets = this.cellTargets();
    // A live update re-solves only the lights near what changed (the others held), see liveBlock.
    // (A coupled solve's offsets move every target a little whenever the rest of the light moves;
    // they wait for the stroke's end, as the lights far from the change do.)
    const block = live ? this.liveBlock(targets) : null;
    this.touched = [];
    this.solvedTargets = targets;
    if (block?.length === 0 && !options.couple && this.last) return { ...this.last, rotation: [rotation[0], rotation[1], rotation[2], rotation[3]] };
    const cells = options.couple ? this.units() : null;
    const coupling = cells ? options.couple!(cells) : null;
    this.coupling = coupling;
    let offsetTargets = targets;
    if (cells && coupling) {
      offsetTargets = targets.slice();
      for (let p = 0; p < n; p++) for (let c = 0; c < 3; c++) offsetTargets[3 * p + c] -= cells.roots[p] * coupling.given[3 * p + c];
    }
    const ks = this.material.specular;
    const solution = new Float64Array(3 * n);
    let reference = -1;
    for (let c = 0; c < 3; c++) {
      if (!(ks[c] > 0)) continue;
      const scale = reference >= 0 && !coupling ? proportion(targets, reference, c, n) : -1;
      if (scale >= 0) {
        // Proportional targets (a grey or single-colour design) have proportional solutions.
        for (let p = 0; p < n; p++) solution[3 * p + c] = scale * solution[3 * p + reference];
        continue;
      }
      const x = block?.length === 0
        ? Float64Array.from({ length: n }, (_, p) => this.weights[3 * this.order[p] + c])
        : this.solveChannel(offsetTargets, c, warm, block, live ? LIVE_PASSES : undefined, coupling?.gram[c] ?? null);
      for (let p = 0; p < n; p++) solution[3 * p + c] = x[p];
      if (reference < 0) reference = c;
    }
    this.weights.fill(0);
    for (let p = 0; p < n; p++) for (let c = 0; c < 3; c++) this.weights[3 * this.order[p] + c] = solution[3 * p + c];

    // The cube: every light's footprint times its intensity; and the lights' source-level
    // powers in double precision, for the fit.
    const cube = createCubeMap(this.faceSize);
    const power = new Map<number, number>();
    const powers: number[] = [];
    let lightCount = 0;
    for (let p = 0; p < n; p++) {
      const wr = solution[3 * p], wg = solution[3 * p + 1], wb = solution[3 * p + 2];
      if (wr === 0 && wg === 0 && wb === 0) continue;
      lightCount++;
      const cell = this.order[p];
      const fp = this.lightFootprint(cell);
      for (let q = 0; q < fp.texels.length; q++) {
        const t = 3 * fp.texels[q], b = fp.radiance[q];
        cube.data[t] += wr * b;
        cube.data[t + 1] += wg * b;
        cube.data[t + 2] += wb * b;
      }
      const sfp = this.sourceFootprints[cell]!;
      for (let q = 0; q < sfp.texels.length; q++) {
        let at = power.get(sfp.texels[q]);
        if (at === undefined) { at = powers.length; power.set(sfp.texels[q], at); powers.push(0, 0, 0); }
        const share = sfp.fractions[q];
        powers[at] += wr * share;
        powers[at + 1] += wg * share;
        powers[at + 2] += wb * share;
      }
    }
    const material = { ...this.material, specular: [...ks] } as SpecularMaterial;
    const lighting: SpecularLighting = {
      cube,
      sources: specularSources(cube, material),
      material,
      rotation: [rotation[0], rotation[1], rotation[2], rotation[3]],
      lightCount,
      fit: this.fitOf(power, powers, live),
    };
    this.last = options.couple ? null : lighting;
    return lighting;
  }

  /** The units in canonical order (valid until the strokes or the lobe change). */
  units(): SpecularCells {
    const n = this.order.length;
    const directions = new Float64Array(3 * n), roots = new Float64Array(n);
    for (let p = 0; p < n; p++) {
      const cell = this.order[p];
      directions.set(this.rowDirection.subarray(3 * cell, 3 * cell + 3), 3 * p);
      roots[p] = Math.sqrt(this.cellWeight[cell]);
    }
    return { count: n, directions, roots };
  }

  /** After a solve: the units, their targets and what the lights give them (coupledSolve.ts). */
  cellSystem(): SpecularCellSystem {
    return { ...this.units(), targets: this.solvedTargets, lit: this.litUnits() };
  }

  /**
   * A w per channel, canonical order: what the lights give each unit, × √W — A's columns of the
   * lit lights over their nonzero row blocks (the other entries are 0).
   */
  private litUnits(): Float64Array {
    const n = this.order.length, A = this.A, start = this.bucketStart;
    const lit = new Float64Array(3 * n);
    for (let p = 0; p < n; p++) {
      const at = 3 * this.order[p];
      const wr = this.weights[at], wg = this.weights[at + 1], wb = this.weights[at + 2];
      if (wr === 0 && wg === 0 && wb === 0) continue;
      const col = p * n;
      for (const block of this.columnBlocks[p]) {
        for (let q = start[block]; q < start[block + 1]; q++) {
          const a = A[col + q];
          lit[3 * q] += a * wr; lit[3 * q + 1] += a * wg; lit[3 * q + 2] += a * wb;
        }
      }
    }
    return lit;
  }

  /**
   * Each light's SH projection per unit intensity, n × bands² row-major in canonical order: its
   * power at its source texels' centres (as the highlight sees it), Σ_u p_du Y(d_u), design frame.
   */
  lightProjections(bands: number): Float64Array {
    const n = this.order.length, k = bands * bands;
    const out = new Float64Array(n * k), y = new Float64Array(k), d = this.levelDirections;
    for (let p = 0; p < n; p++) {
      const { texels, fractions } = this.sourceFootprints[this.order[p]]!;
      for (let q = 0; q < texels.length; q++) {
        const t = 3 * texels[q];
        evalSH(bands, d[t], d[t + 1], d[t + 2], y);
        for (let i = 0; i < k; i++) out[p * k + i] += fractions[q] * y[i];
      }
    }
    return out;
  }

  /**
   * Light p's column of A (canonical positions, one value per unit: √W_q a_p(ρ̄_q)), for a solve
   * that poses the lights' problem jointly with others (coupledSolve.ts).
   */
  lightColumn(p: number): Float64Array {
    const n = this.order.length;
    return this.A.slice(p * n, p * n + n);
  }

  /**
   * Sets the intensities (RGB, canonical order) the next warm-started solve starts from — a joint
   * solve's answer, which that solve then confirms or improves.
   */
  setIntensities(values: Float64Array): void {
    const n = this.order.length;
    if (values.length !== 3 * n) throw new RangeError(`specular: ${values.length} intensities for ${n} lights`);
    this.last = null;
    for (let p = 0; p < n; p++) for (let c = 0; c < 3; c++) this.weights[3 * this.order[p] + c] = Math.max(0, values[3 * p + c]);
  }

  /** Each light's intensity (RGB) in canonical order, as last solved. */
  intensities(): Float64Array {
    const n = this.order.length, out = new Float64Array(3 * n);
    for (let p = 0; p < n; p++) out.set(this.weights.subarray(3 * this.order[p], 3 * this.order[p] + 3), 3 * p);
    return out;
  }

  // ---- internals ---------------------------------------------------------------------------

  private configureLobe(): void {
    const lobe = this.material;
    this.size = recommendedFaceSize(lobe, this.minimumFaceSize);
    this.level = sourceLevelSize(this.size, lobe);
    this.radius = footprintRadius(this.faceSize, lobe);
    this.kernel = lobeKernel(lobe);
    this.viewScale = viewScaleFunction(lobe);
    this.levelDirections = cubeTexelDirections(this.levelSize);
    this.coarse = cellFaceSize(lobe, 2 * CELL_FRACTION);
    this.cells = 2 * this.coarse;
    this.conflictCos = Math.cos(CONFLICT_ANGLE * lobeHalfMaxAngle(lobe));
    this.liveCos = Math.cos(Math.min(Math.PI, LIVE_RADIUS * lobeHalfMaxAngle(lobe)));
    this.sampleSpacing = SAMPLE_SPACING * CELL_FRACTION * lobeHalfMaxAngle(lobe);
    this.sourceUse = new Int32Array(6 * this.level * this.level);
    this.krow = new Float64Array(6 * this.level * this.level);
  }

  private checkEye(stroke: Stroke): void {
    if (!stroke.eye || stroke.eye.length !== 3 || !stroke.eye.every(Number.isFinite)) {
      throw new StrokeError(stroke.id, 'eye: a specular stroke needs the eye position it was painted from');
    }
  }

  private claimIncrementally(index: number, stroke: Stroke, fromPoint: number): void {
    this.checkEye(stroke);
    const changed: number[] = [];
    this.assignment.claim(index, stroke, (v) => { changed.push(v); }, fromPoint);
    for (const v of changed) this.place(v);
  }

  /** Forgets every painted vertex, cell and light (the assignment stays). */
  private reset(): void {
    this.last = null;
    this.slotOfVertex.fill(-1);
    this.faceSamples.clear();
    this.vertexCells.clear();
    this.facesOfCell.clear();
    this.dirtyFaces.clear();
    this.sparseStrokes.clear();
    this.unseen.fill(0);
    this.freeSlots = [];
    for (let s = this.vertexOfSlot.length - 1; s >= 0; s--) this.freeSlots.push(s);
    this.painted = 0;
    this.fineMembers.clear();
    this.coarseCount.clear();
    this.dirtyCoarse.clear();
    this.flippedFine.clear();
    this.unitsOfCoarse.clear();
    this.cellOfTexel.clear();
    this.members = this.members.map(() => []);
    this.footprints.fill(null);
    this.sourceFootprints.fill(null);
    this.lightKind.fill(0);
    this.weights.fill(0);
    this.freeCells = [];
    for (let c = this.texelOfCell.length - 1; c >= 0; c--) this.freeCells.push(c);
    this.cellCount = 0;
    this.changed.clear();
    this.sourceUse.fill(0);
    this.sourceListStale = true;
    this.order = new Int32Array(0);
    this.position.fill(-1);
    this.A = new Float64Array(0);
    this.gram.clear();
  }

  private growSlots(): void {
    const old = this.vertexOfSlot.length;
    const capacity = Math.max(64, 2 * old);
    const grow = <T extends Float64Array | Int32Array>(a: T, per: number): T => {
      const b = new (a.constructor as { new (n: number): T })(capacity * per);
      b.set(a);
      return b;
    };
    this.vertexOfSlot = grow(this.vertexOfSlot, 1);
    this.orderOfSlot = grow(this.orderOfSlot, 1);
    this.strokeOfSlot = grow(this.strokeOfSlot, 1);
    this.fineOfSlot = grow(this.fineOfSlot, 1);
    this.rho = grow(this.rho, 3);
    this.g = grow(this.g, 1);
    this.g2 = grow(this.g2, 1);
    for (let s = capacity - 1; s >= old; s--) this.freeSlots.push(s);
  }

  private growCells(): void {
    const old = this.texelOfCell.length;
    const capacity = Math.max(64, 2 * old);
    const grow = <T extends Float64Array | Int32Array>(a: T, per: number, fill = 0): T => {
      const b = new (a.constructor as { new (n: number): T })(capacity * per);
      if (fill !== 0) b.fill(fill);
      b.set(a);
      return b;
    };
    this.texelOfCell = grow(this.texelOfCell, 1);
    this.cellWeight = grow(this.cellWeight, 1);
    this.rowDirection = grow(this.rowDirection, 3);
    this.lightDirection = grow(this.lightDirection, 3);
    this.behind = grow(this.behind, 1);
    this.bucketOfCell = grow(this.bucketOfCell, 1);
    this.weights = grow(this.weights, 3);
    const kind = new Uint8Array(capacity);
    kind.set(this.lightKind);
    this.lightKind = kind;
    this.position = grow(this.position, 1, -1);
    for (let c = old; c < capacity; c++) {
      this.members.push([]);
      this.footprints.push(null);
      this.sourceFootprints.push(null);
    }
    for (let c = capacity - 1; c >= old; c--) this.freeCells.push(c);
  }

  /**
   * Vertex v's owner is (now) assignment.owner[v]: create, move or retire its constraint, and the
   * samples inside its faces.
   */
  private place(v: number): void {
    this.placeVertex(v);
    const { start, face } = this.faces;
    for (let k = start[v]; k < start[v + 1]; k++) this.placeFace(face[k]);
  }

  private placeVertex(v: number): void {
    const owner = this.assignment.owner[v];
    const had = this.slotOfVertex[v];
    this.unseen[v] = 0;
    if (owner < 0) {
      if (had >= 0) this.retire(had);
      return;
    }
    const stroke = this.strokes[owner];
    const rotation = stroke.rotation && !isIdentityQuaternion(stroke.rotation) ? stroke.rotation : null;
    const mu = vertexMirror(this.mesh, v, stroke.eye!, rotation, this.mirror);
    if (mu === 0) {
      if (had >= 0) this.retire(had);
      this.unseen[v] = 1;
      return;
    }
    let s = had;
    if (s < 0) {
      if (this.freeSlots.length === 0) this.growSlots();
      s = this.freeSlots.pop()!;
      this.slotOfVertex[v] = s;
      this.vertexOfSlot[s] = v;
      this.orderOfSlot[s] = v;
      this.fineOfSlot[s] = -1;
      this.painted++;
    }
    this.setSlot(s, owner, mu, 1);
  }

  /**
   * Face f, when one brushed stroke paints its three corners and their mirror directions are over
   * sampleSpacing apart, may hold samples (paper §4.2 back-projects the painted region, not its
   * vertices): which, settleFaces works out once the strokes are placed. A vertex list paints its
   * vertices, not a region: no samples.
   */
  private placeFace(f: number): void {
    const had = this.faceSamples.get(f);
    if (had) {
      this.dropLattice(f, had);
      this.faceSamples.delete(f);
    }
    const I = this.mesh.indices, a = I[3 * f], b = I[3 * f + 1], c = I[3 * f + 2];
    const sa = this.slotOfVertex[a], sb = this.slotOfVertex[b], sc = this.slotOfVertex[c];
    if (sa < 0 || sb < 0 || sc < 0 || a === b || b === c || a === c) return;
    const owner = this.strokeOfSlot[sa];
    if (this.strokeOfSlot[sb] !== owner || this.strokeOfSlot[sc] !== owner || !this.strokes[owner].path) return;
    const r = this.rho;
    const angle = (s: number, t: number) => Math.acos(Math.min(1, r[3 * s] * r[3 * t] + r[3 * s + 1] * r[3 * t + 1] + r[3 * s + 2] * r[3 * t + 2]));
    const steps = Math.min(MAX_FACE_STEPS, Math.ceil(Math.max(angle(sa, sb), angle(sb, sc), angle(sa, sc)) / this.sampleSpacing));
    if (steps < 2) return;
    this.faceSamples.set(f, { owner, steps, lattice: null });
    this.dirtyFaces.add(f);
  }

  /** Retires face f's samples and forgets its lattice. */
  private dropLattice(f: number, face: FaceSamples): void {
    if (!face.lattice) return;
    for (const s of face.lattice.slots) if (s >= 0) this.retire(s);
    for (const cell of face.lattice.cells) this.facesOfCell.get(cell)?.delete(f);
    face.lattice = null;
  }

  /**
   * Face f's lattice (latticeIndex), its points with interpolated positions and normals (as the
   * viewport shades) seen from the stroke's eye, grouped by the fine cell their mirror directions
   * fall in (those in a corner's cell left to the corner's row).
   */
  private buildLattice(f: number, face: FaceSamples): FaceLattice {
    const { owner, steps } = face;
    const I = this.mesh.indices, a = I[3 * f], b = I[3 * f + 1], c = I[3 * f + 2];
    const stroke = this.strokes[owner];
    const rotation = stroke.rotation && !isIdentityQuaternion(stroke.rotation) ? stroke.rotation : null;
    const { positions: p, normals: n } = this.mesh;
    // Each lattice point's fine cell (−1: the eye sees its back), and per cell its points' sums.
    const cellAt = new Int32Array(latticeSize(steps));
    const sums = new Map<number, number[]>(); // fine cell → [Σρx, Σρy, Σρz, Σμ, points]
    const cornerCells = [this.fineOfSlot[this.slotOfVertex[a]], this.fineOfSlot[this.slotOfVertex[b]], this.fineOfSlot[this.slotOfVertex[c]]];
    let points = 0;
    for (let j = 0, at = 0; j <= steps; j++) {
      for (let i = 0; i <= steps - j; i++, at++) {
        const corner = i === 0 && j === 0 ? 0 : i === steps ? 1 : j === steps ? 2 : -1;
        if (corner >= 0) { cellAt[at] = cornerCells[corner]; continue; }
        const wb = i / steps, wc = j / steps, wa = 1 - wb - wc;
        const mu = pointMirror(
          wa * p[3 * a] + wb * p[3 * b] + wc * p[3 * c], wa * p[3 * a + 1] + wb * p[3 * b + 1] + wc * p[3 * c + 1], wa * p[3 * a + 2] + wb * p[3 * b + 2] + wc * p[3 * c + 2],
          wa * n[3 * a] + wb * n[3 * b] + wc * n[3 * c], wa * n[3 * a + 1] + wb * n[3 * b + 1] + wc * n[3 * c + 1], wa * n[3 * a + 2] + wb * n[3 * b + 2] + wc * n[3 * c + 2],
          stroke.eye!, rotation, this.mirror);
        if (mu === 0) { cellAt[at] = -1; continue; }
        points++;
        const m = this.mirror, fine = cellOfDirection(this.cells, m[0], m[1], m[2]);
        cellAt[at] = fine;
        if (fine === cornerCells[0] || fine === cornerCells[1] || fine === cornerCells[2]) continue;
        const sum = sums.get(fine);
        if (sum) { sum[0] += m[0]; sum[1] += m[1]; sum[2] += m[2]; sum[3] += mu; sum[4]++; }
        else sums.set(fine, [m[0], m[1], m[2], mu, 1]);
      }
    }
    // The joins: distinct cells of the lattice's neighbouring points (its up-triangles' edges).
    const joins = new Set<number>();
    const cellCount = 6 * this.cells * this.cells;
    const join = (x: number, y: number) => { if (x >= 0 && y >= 0 && x !== y) joins.add(Math.min(x, y) * cellCount + Math.max(x, y)); };
    for (let j = 0; j < steps; j++) {
      for (let i = 0; i < steps - j; i++) {
        const x = cellAt[latticeIndex(steps, i, j)], y = cellAt[latticeIndex(steps, i + 1, j)], z = cellAt[latticeIndex(steps, i, j + 1)];
        join(x, y); join(x, z); join(y, z);
      }
    }
    const cells = Int32Array.from(sums.keys()).sort();
    const groups = new Float64Array(5 * cells.length);
    for (let k = 0; k < cells.length; k++) {
      const [x, y, z, mu, within] = sums.get(cells[k])!;
      const length = Math.hypot(x, y, z);
      groups.set([x / length, y / length, z / length, mu / within, (FACE_SHARE * within) / points], 5 * k);
      let faces = this.facesOfCell.get(cells[k]);
      if (!faces) this.facesOfCell.set(cells[k], (faces = new Set()));
      faces.add(f);
    }
    return { cells, groups, slots: new Int32Array(cells.length).fill(-1), joins: [...joins].sort((x, y) => x - y) };
  }

  /**
   * Which samples are constraints, once the strokes are placed. A stroke whose painted vertices
   * are sparse among the mirror cells they reach (under DENSE_VERTICES a cell) leaves holes in its
   * region's mirror image — beads, on a curved surface: there each group of a face's lattice whose
   * cell no painted vertex reflects into is a constraint (its mean direction, weighing its share
   * of FACE_SHARE of a vertex), so the holes fill and their lights tile the image: one highlight
   * from every eye. A densely painted stroke (a broad sheen) is solved from its vertices alone.
   * Both depend on what is painted, not on the order it was painted in.
   */
  private settleFaces(): void {
    // Each stroke's painted vertices and the fine cells they are in.
    const vertices = new Map<number, number>(), cells = new Map<number, Set<number>>();
    for (let v = 0; v < this.slotOfVertex.length; v++) {
      const s = this.slotOfVertex[v];
      if (s < 0) continue;
      const owner = this.strokeOfSlot[s];
      vertices.set(owner, (vertices.get(owner) ?? 0) + 1);
      let set = cells.get(owner);
      if (!set) cells.set(owner, (set = new Set()));
      set.add(this.fineOfSlot[s]);
    }
    const sparse = new Set<number>();
    for (const [owner, count] of vertices) if (count < DENSE_VERTICES * cells.get(owner)!.size) sparse.add(owner);
    const flipped = (owner: number) => sparse.has(owner) !== this.sparseStrokes.has(owner);
    if ([...sparse, ...this.sparseStrokes].some(flipped)) {
      for (const [f, face] of this.faceSamples) if (flipped(face.owner)) this.dirtyFaces.add(f);
    }
    this.sparseStrokes = sparse;
    const V = this.mesh.positions.length / 3, perFace = latticeSize(MAX_FACE_STEPS);
    for (const f of this.dirtyFaces) {
      const face = this.faceSamples.get(f);
      if (!face) continue;
      if (!sparse.has(face.owner)) { this.dropLattice(f, face); continue; }
      const lattice = (face.lattice ??= this.buildLattice(f, face));
      const { cells: groupCells, groups, slots } = lattice;
      for (let k = 0; k < groupCells.length; k++) {
        const wanted = !this.vertexCells.has(groupCells[k]);
        if (wanted === slots[k] >= 0) continue;
        if (!wanted) {
          this.retire(slots[k]);
          slots[k] = -1;
          continue;
        }
        if (this.freeSlots.length === 0) this.growSlots();
        const s = this.freeSlots.pop()!;
        this.vertexOfSlot[s] = -1;
        this.orderOfSlot[s] = V + f * perFace + k;
        this.fineOfSlot[s] = -1;
        this.mirror.set(groups.subarray(5 * k, 5 * k + 3));
        this.setSlot(s, face.owner, groups[5 * k + 3], groups[5 * k + 4]);
        slots[k] = s;
      }
    }
    this.dirtyFaces.clear();
  }

  /**
   * Slot s: stroke `owner`'s constraint at mirror direction this.mirror with μ = `mu`, weighing
   * `share` of a vertex (g and g² scaled by it: the row sums Σ g t and Σ g² of a weighted fit).
   */
  private setSlot(s: number, owner: number, mu: number, share: number): void {
    this.strokeOfSlot[s] = owner;
    this.rho.set(this.mirror, 3 * s);
    const g = this.viewScale(mu);
    this.g[s] = share * g;
    this.g2[s] = share * g * g;
    const fine = cellOfDirection(this.cells, this.mirror[0], this.mirror[1], this.mirror[2]);
    const before = this.fineOfSlot[s];
    if (before !== fine) {
      if (before >= 0) this.leaveFine(before, s);
      let list = this.fineMembers.get(fine);
      if (!list) {
        list = [];
        this.fineMembers.set(fine, list);
        this.flippedFine.add(fine);
      }
      list.push(s);
      this.fineOfSlot[s] = fine;
      if (this.vertexOfSlot[s] >= 0) this.countVertexCell(fine, 1);
      const coarse = coarseCellOf(this.cells, fine);
      const count = (this.coarseCount.get(coarse) ?? 0) + 1;
      this.coarseCount.set(coarse, count);
      if (count === 1) this.coarseFlipped(coarse);
    }
    this.dirtyCoarse.add(coarseCellOf(this.cells, fine));
  }

  /** A painted vertex enters (+1) or leaves (−1) fine cell `fine`: the faces with samples there look again when it fills or empties. */
  private countVertexCell(fine: number, change: number): void {
    const count = (this.vertexCells.get(fine) ?? 0) + change;
    if (count === 0) this.vertexCells.delete(fine);
    else this.vertexCells.set(fine, count);
    if (count === 0 || count === change) for (const f of this.facesOfCell.get(fine) ?? []) this.dirtyFaces.add(f);
  }

  /** Slot s leaves fine cell `fine`. */
  private leaveFine(fine: number, s: number): void {
    if (this.vertexOfSlot[s] >= 0) this.countVertexCell(fine, -1);
    const list = this.fineMembers.get(fine)!;
    const at = list.indexOf(s);
    list[at] = list[list.length - 1];
    list.pop();
    if (list.length === 0) {
      this.fineMembers.delete(fine);
      this.flippedFine.add(fine);
    }
    const coarse = coarseCellOf(this.cells, fine);
    const count = this.coarseCount.get(coarse)! - 1;
    if (count === 0) {
      this.coarseCount.delete(coarse);
      this.coarseFlipped(coarse);
    } else {
      this.coarseCount.set(coarse, count);
    }
    this.dirtyCoarse.add(coarse);
  }

  /** A coarse cell filled or emptied: it and its neighbours may change between interior and edge. */
  private coarseFlipped(coarse: number): void {
    this.dirtyCoarse.add(coarse);
    const count = cellNeighbours(this.coarse, coarse, this.neighbours);
    for (let k = 0; k < count; k++) this.dirtyCoarse.add(this.neighbours[k]);
  }

  private retire(s: number): void {
    this.leaveFine(this.fineOfSlot[s], s);
    const v = this.vertexOfSlot[s];
    if (v >= 0) {
      this.slotOfVertex[v] = -1;
      this.painted--;
    }
    this.fineOfSlot[s] = -1;
    this.freeSlots.push(s);
  }

  /** Whether a coarse cell and its eight neighbours all hold paint (an interior cell: one unit). */
  private interior(coarse: number): boolean {
    if (!this.coarseCount.has(coarse)) return false;
    const count = cellNeighbours(this.coarse, coarse, this.neighbours);
    if (count < 8) return false;
    for (let k = 0; k < count; k++) if (!this.coarseCount.has(this.neighbours[k])) return false;
    return true;
  }

  /** The unit of `key`, made if new. */
  private unitOf(key: number): number {
    let cell = this.cellOfTexel.get(key);
    if (cell === undefined) {
      if (this.freeCells.length === 0) this.growCells();
      cell = this.freeCells.pop()!;
      this.cellOfTexel.set(key, cell);
      this.texelOfCell[cell] = key;
      this.members[cell] = [];
      this.cellCount++;
      const fineCount = 6 * this.cells * this.cells;
      const centres = key < fineCount ? cubeTexelDirections(this.cells) : cubeTexelDirections(this.coarse);
      const t = 3 * (key < fineCount ? key : key - fineCount);
      this.bucketOfCell[cell] = cellOfDirection(BLOCK_GRID, centres[t], centres[t + 1], centres[t + 2]);
    }
    return cell;
  }

  /** Works out again the units of the coarse cells painting touched: their members, made or emptied. */
  private refreshUnits(): void {
    const children = new Int32Array(4);
    const fineCount = 6 * this.cells * this.cells;
    for (const coarse of this.dirtyCoarse) {
      const wanted: number[] = [];
      const n = fineCellsOf(this.coarse, coarse, children);
      if (this.interior(coarse)) {
        const unit = this.unitOf(fineCount + coarse);
        const list: number[] = [];
        for (let k = 0; k < n; k++) { const m = this.fineMembers.get(children[k]); if (m) for (const s of m) list.push(s); }
        this.members[unit] = list;
        wanted.push(unit);
      } else {
        for (let k = 0; k < n; k++) {
          const m = this.fineMembers.get(children[k]);
          if (!m) continue;
          const unit = this.unitOf(children[k]);
          this.members[unit] = m.slice();
          wanted.push(unit);
        }
      }
      for (const unit of this.unitsOfCoarse.get(coarse) ?? []) {
        if (!wanted.includes(unit)) { this.members[unit] = []; this.changed.add(unit); }
      }
      for (const unit of wanted) this.changed.add(unit);
      if (wanted.length > 0) this.unitsOfCoarse.set(coarse, wanted);
      else this.unitsOfCoarse.delete(coarse);
    }
    this.dirtyCoarse.clear();
  }

  /**
   * The light of `cell` along lightDirection: a lone painted point keeps the footprint light of
   * lightFootprint.ts exactly where it reflects (kind 1, as one light per painted point would);
   * a cell of several gets the bilinear source-level light (kind 2). Kind 0 removes the light.
   */
  private setLight(cell: number, kind: number): void {
    const old = this.sourceFootprints[cell];
    if (old) for (let q = 0; q < old.texels.length; q++) if (--this.sourceUse[old.texels[q]] === 0) this.sourceListStale = true;
    this.lightKind[cell] = kind;
    this.footprints[cell] = null;
    this.sourceFootprints[cell] = null;
    if (kind === 0) return;
    const lx = this.lightDirection[3 * cell], ly = this.lightDirection[3 * cell + 1], lz = this.lightDirection[3 * cell + 2];
    let source: SourceFootprint;
    if (kind === 1) {
      const footprint = lightFootprint(this.faceSize, lx, ly, lz, this.radius);
      this.footprints[cell] = footprint;
      source = sourceFootprint(footprint, this.faceSize, this.levelSize);
    } else {
      source = bilinearSourceFootprint(this.levelSize, lx, ly, lz);
    }
    this.sourceFootprints[cell] = source;
    const d = this.levelDirections;
    let widest = 1;
    for (let q = 0; q < source.texels.length; q++) {
      const t = source.texels[q];
      if (this.sourceUse[t]++ === 0) this.sourceListStale = true;
      widest = Math.min(widest, lx * d[3 * t] + ly * d[3 * t + 1] + lz * d[3 * t + 2]);
    }
    // The farthest source texel is at angle ε = acos(widest) from ℓ; a row at 90° + ε or more from
    // ℓ sees every one of them at or behind 90°, where K = 0. −sin ε = −√(1 − cos²ε), less a margin.
    this.behind[cell] = -Math.sqrt(Math.max(0, 1 - widest * widest)) - 1e-9;
  }

  /** The light's full-resolution picture (made when first needed, kept with the light). */
  private lightFootprint(cell: number): LightFootprint {
    let footprint = this.footprints[cell];
    if (!footprint) {
      const at = 3 * cell;
      const pictureRadius = Math.max(this.radius, 1.5 * texelAngle(this.levelSize));
      footprint = sourceLightPicture(this.sourceFootprints[cell]!, this.faceSize, this.levelSize,
        this.lightDirection[at], this.lightDirection[at + 1], this.lightDirection[at + 2], pictureRadius);
      this.footprints[cell] = footprint;
    }
    return footprint;
  }

  /**
   * Brings cells, lights and A up to date with the painted vertices. `cold`: forget cached Gram
   * entries, so the solve is the one a fresh design of the same strokes makes.
   */
  private refresh(cold: boolean): void {
    this.settleFaces();
    this.refreshUnits();
    const occupied = (texel: number) => this.fineMembers.has(texel);
    const fineCount = 6 * this.cells * this.cells;
    const removed: number[] = [];
    const created: number[] = [];
    const rows = new Set<number>();
    const lights = new Set<number>();
    for (const cell of this.changed) {
      const list = this.members[cell];
      if (list.length === 0) {
        removed.push(cell);
        continue;
      }
      // Members in vertex order, so sums and ties do not depend on the painting order.
      list.sort((a, b) => this.orderOfSlot[a] - this.orderOfSlot[b]);
      let w = 0, x = 0, y = 0, z = 0;
      for (const s of list) {
        const g2 = this.g2[s];
        w += g2;
        x += g2 * this.rho[3 * s]; y += g2 * this.rho[3 * s + 1]; z += g2 * this.rho[3 * s + 2];
      }
      const l = Math.hypot(x, y, z);
      this.cellWeight[cell] = w;
      this.rowDirection[3 * cell] = x / l; this.rowDirection[3 * cell + 1] = y / l; this.rowDirection[3 * cell + 2] = z / l;
      rows.add(cell);
      lights.add(cell);
      if (this.position[cell] < 0) created.push(cell);
    }
    this.changed.clear();
    // Fine cells that filled or emptied move their neighbours' edges.
    for (const fine of this.flippedFine) {
      const count = cellNeighbours(this.cells, fine, this.neighbours);
      for (let k = 0; k < count; k++) {
        const c = this.cellOfTexel.get(this.neighbours[k]);
        if (c !== undefined && this.members[c].length > 0) lights.add(c);
      }
    }
    this.flippedFine.clear();
    const columns = new Set<number>(created);
    const direction = new Float64Array(3);
    for (const cell of lights) {
      const key = this.texelOfCell[cell];
      if (key < fineCount) {
        cellLightDirection(this.cells, key, this.members[cell], this.rho, this.g2, occupied, this.neighbours, direction);
      } else {
        // An interior coarse cell: paint all round, its light at the centroid.
        direction[0] = this.rowDirection[3 * cell]; direction[1] = this.rowDirection[3 * cell + 1]; direction[2] = this.rowDirection[3 * cell + 2];
      }
      const at = 3 * cell;
      const kind = this.members[cell].length === 1 ? 1 : 2;
      if (this.lightKind[cell] === kind && direction[0] === this.lightDirection[at] && direction[1] === this.lightDirection[at + 1] && direction[2] === this.lightDirection[at + 2]) continue;
      this.lightDirection.set(direction, at);
      this.setLight(cell, kind);
      columns.add(cell);
    }
    // What a live update re-solves around: the rows and lights that changed, and the cells that went.
    const touched = this.touched, rd = this.rowDirection, ld = this.lightDirection;
    for (const cell of rows) touched.push(rd[3 * cell], rd[3 * cell + 1], rd[3 * cell + 2]);
    for (const cell of columns) touched.push(ld[3 * cell], ld[3 * cell + 1], ld[3 * cell + 2]);
    for (const cell of removed) touched.push(rd[3 * cell], rd[3 * cell + 1], rd[3 * cell + 2]);
    for (const cell of removed) {
      this.setLight(cell, 0);
      this.cellOfTexel.delete(this.texelOfCell[cell]);
      this.weights.fill(0, 3 * cell, 3 * cell + 3);
      this.cellCount--;
    }
    // The Gram cache is corrected row by row below: keep it to the lights that are on (the next
    // solve starts from them), so a correction costs |P|² a changed row.
    if (cold) this.gram.clear();
    else this.gram.retain((cell) => this.weights[3 * cell] > 0 || this.weights[3 * cell + 1] > 0 || this.weights[3 * cell + 2] > 0);
    this.updateMatrix(rows, columns, created, removed, cold);
    if (rows.size > 0 || columns.size > 0 || removed.length > 0) this.spreadStale = true;
    for (const cell of removed) this.freeCells.push(cell);
  }

  /**
   * Columns `columns` of A at the rows not in `skip` (those are filled whole by fillRow): per
   * light, K at each of its source texels against every row direction in one pass — the same
   * products and sums, in the same order, as fillRow's, so an entry does not depend on which
   * of the two wrote it.
   */
  private fillColumns(columns: Set<number>, skip: Set<number>, A: Float64Array, n: number): void {
    const order = this.order, rd = this.rowDirection, ld = this.lightDirection, dirs = this.levelDirections;
    const kept = new Int32Array(n);
    let m = 0;
    for (let q = 0; q < n; q++) if (!skip.has(order[q])) kept[m++] = q;
    if (m === 0) return;
    const rows = new Float64Array(3 * m), roots = new Float64Array(m);
    for (let i = 0; i < m; i++) {
      const r = order[kept[i]];
      rows[3 * i] = rd[3 * r]; rows[3 * i + 1] = rd[3 * r + 1]; rows[3 * i + 2] = rd[3 * r + 2];
      roots[i] = Math.sqrt(this.cellWeight[r]);
    }
    const sum = new Float64Array(m), values = new Float64Array(m);
    for (const cell of columns) {
      const { texels, fractions } = this.sourceFootprints[cell]!;
      sum.fill(0);
      for (let k = 0; k < texels.length; k++) {
        const t = 3 * texels[k], share = fractions[k];
        kernelAt(this.kernel, dirs[t], dirs[t + 1], dirs[t + 2], rows, null, 0, m, values);
        for (let i = 0; i < m; i++) sum[i] += share * values[i];
      }
      const lx = ld[3 * cell], ly = ld[3 * cell + 1], lz = ld[3 * cell + 2], behind = this.behind[cell];
      const col = this.position[cell] * n;
      for (let i = 0; i < m; i++) {
        // (as fillRow: a row behind the light sees none of it, K's tail there notwithstanding)
        A[col + kept[i]] = rows[3 * i] * lx + rows[3 * i + 1] * ly + rows[3 * i + 2] * lz <= behind ? 0 : roots[i] * sum[i];
      }
    }
  }

  /** Row r of A over every light, from K at each used source texel (the same sums as fillColumns). */
  private fillRow(r: number, A: Float64Array, n: number, at: number): void {
    if (this.sourceListStale) {
      let count = 0;
      for (let t = 0; t < this.sourceUse.length; t++) if (this.sourceUse[t] > 0) count++;
      this.sourceList = new Int32Array(count);
      this.sourceValues = new Float64Array(count);
      this.sourceDirections = new Float64Array(3 * count);
      count = 0;
      const dirs = this.levelDirections;
      for (let t = 0; t < this.sourceUse.length; t++) {
        if (this.sourceUse[t] === 0) continue;
        this.sourceDirections.set(dirs.subarray(3 * t, 3 * t + 3), 3 * count);
        this.sourceList[count++] = t;
      }
      this.sourceListStale = false;
    }
    const x = this.rowDirection[3 * r], y = this.rowDirection[3 * r + 1], z = this.rowDirection[3 * r + 2];
    const krow = this.krow, list = this.sourceList, values = this.sourceValues;
    kernelAt(this.kernel, x, y, z, this.sourceDirections, null, 0, list.length, values);
    for (let k = 0; k < list.length; k++) krow[list[k]] = values[k];
    const root = Math.sqrt(this.cellWeight[r]);
    const { light, behind, start, texels, fractions } = this.packed;
    for (let p = 0; p < n; p++) {
      if (x * light[3 * p] + y * light[3 * p + 1] + z * light[3 * p + 2] <= behind[p]) { A[p * n + at] = 0; continue; }
      let sum = 0;
      for (let q = start[p]; q < start[p + 1]; q++) sum += fractions[q] * krow[texels[q]];
      A[p * n + at] = root * sum;
    }
  }

  /** The lights' directions, cut-offs and source footprints in canonical order, for fillRow. */
  private packLights(): void {
    const n = this.order.length;
    const start = new Int32Array(n + 1);
    for (let p = 0; p < n; p++) start[p + 1] = start[p] + this.sourceFootprints[this.order[p]]!.texels.length;
    const texels = new Int32Array(start[n]), fractions = new Float64Array(start[n]);
    const light = new Float64Array(3 * n), behind = new Float64Array(n);
    for (let p = 0; p < n; p++) {
      const cell = this.order[p];
      const fp = this.sourceFootprints[cell]!;
      texels.set(fp.texels, start[p]);
      fractions.set(fp.fractions, start[p]);
      light[3 * p] = this.lightDirection[3 * cell]; light[3 * p + 1] = this.lightDirection[3 * cell + 1]; light[3 * p + 2] = this.lightDirection[3 * cell + 2];
      behind[p] = this.behind[cell];
    }
    this.packed = { light, behind, start, texels, fractions };
  }

  /**
   * New rows for `rows`, new columns for `columns` (lights that moved or appeared), cells
   * `created` and `removed`: A in the new canonical order, and the Gram cache corrected.
   */
  private updateMatrix(rows: Set<number>, columns: Set<number>, created: number[], removed: number[], cold: boolean): void {
    const oldOrder = this.order, oldN = oldOrder.length, oldA = this.A;
    const structural = created.length > 0 || removed.length > 0;
    let order = oldOrder;
    if (structural) {
      const live: number[] = [];
      for (const cell of this.cellOfTexel.values()) live.push(cell);
      live.sort((a, b) => this.bucketOfCell[a] - this.bucketOfCell[b] || this.texelOfCell[a] - this.texelOfCell[b]);
      order = Int32Array.from(live);
      const start = new Int32Array(6 * BLOCK_GRID * BLOCK_GRID + 1);
      for (const cell of live) start[this.bucketOfCell[cell] + 1]++;
      for (let k = 0; k + 1 < start.length; k++) start[k + 1] += start[k];
      this.bucketStart = start;
    }
    const n = order.length;
    // The Gram cache: correct it row by row where few rows changed, else start it afresh.
    const changedRows = rows.size + removed.length;
    const gramKeys = this.gram.members();
    // (a correction costs |keys|² a row, recomputing the entries about n·|keys|²/2)
    const correct = this.gram.size > 0 && changedRows > 0 && changedRows < n / 2;
    if (!correct && changedRows > 0) this.gram.clear();
    const corrected: number[] = correct ? [...rows, ...removed] : [];
    const before = corrected.map((cell) => this.gramRow(oldA, oldN, this.position, cell, gramKeys.keys));

    let A = oldA;
    if (structural) {
      if (this.spareA.length < n * n) this.spareA = new Float64Array(Math.ceil(1.25 * n * n));
      A = this.spareA.subarray(0, n * n);
      this.spareA = new Float64Array(oldA.buffer);
      const rowFrom = new Int32Array(n);
      for (let p = 0; p < n; p++) {
        const cell = order[p];
        rowFrom[p] = rows.has(cell) ? -1 : this.position[cell];
      }
      for (let p = 0; p < n; p++) {
        const cell = order[p];
        const from = this.position[cell];
        if (columns.has(cell) || from < 0) continue;
        const src = from * oldN, dst = p * n;
        for (let q = 0; q < n; q++) if (rowFrom[q] >= 0) A[dst + q] = oldA[src + rowFrom[q]];
      }
      for (const cell of removed) this.position[cell] = -1;
      for (let p = 0; p < n; p++) this.position[order[p]] = p;
      this.order = order;
      this.A = A;
    }
    // Changed columns, in the rows that keep theirs; then the changed rows, whole.
    if (columns.size > 0) this.fillColumns(columns, rows, A, n);
    if (rows.size > 0) this.packLights();
    for (const cell of rows) this.fillRow(cell, A, n, this.position[cell]);
    if (structural || cold) {
      this.refreshColumnBlocks(null);
    } else {
      this.refreshColumnBlocks(columns);
      // A changed row may put entries in blocks a column had none in (extra blocks only add zeros).
      const blocks = this.bucketStart.length - 1;
      for (const cell of rows) {
        const q = this.position[cell], block = this.bucketOfCell[cell];
        for (let p = 0; p < n; p++) {
          if (A[p * n + q] === 0 || this.columnMask[p * blocks + block]) continue;
          this.columnMask[p * blocks + block] = 1;
          this.columnBlocks[p] = Int32Array.from([...this.columnBlocks[p], block].sort((a, b) => a - b));
        }
      }
    }

    if (correct) this.gram.rowsUpdate(gramKeys.indices, before, corrected.map((cell) => this.gramRow(A, n, this.position, cell, gramKeys.keys)));
    for (const cell of columns) this.gram.invalidate(cell);
    for (const cell of removed) this.gram.release(cell);
  }

  /** Row `cell` of a matrix at the Gram keys' columns (0 where either is not in it). */
  private gramRow(A: Float64Array, n: number, position: Int32Array, cell: number, keys: Int32Array): Float64Array {
    const out = new Float64Array(keys.length);
    const r = position[cell];
    if (r < 0 || r >= n) return out;
    for (let k = 0; k < keys.length; k++) {
      const p = position[keys[k]];
      if (p >= 0 && p < n) out[k] = A[p * n + r];
    }
    return out;
  }

  /**
   * The spread prior's pairs (lightSpread.ts): the units of neighbouring lattice points (corners
   * and samples) of every face with samples, where they differ; λ from their columns of A. A face
   * whose corners reflect within half a cell of each other joins nothing: its corners' own rows
   * already fill the cells between, so a broad sheen on a gently curved surface is solved as
   * without the prior (and at its cost).
   */
  private spreadPrior(): LightSpread {
    if (!this.spreadStale) return this.spread;
    this.spreadStale = false;
    const n = this.order.length, A = this.A, start = this.bucketStart;
    const pairs = new Map<number, number>();
    const cellCount = 6 * this.cells * this.cells;
    const vertexUnits = new Map<number, boolean>();
    const holdsVertex = (unit: number): boolean => {
      let holds = vertexUnits.get(unit);
      if (holds === undefined) vertexUnits.set(unit, (holds = this.members[unit].some((s) => this.vertexOfSlot[s] >= 0)));
      return holds;
    };
    for (const { lattice } of this.faceSamples.values()) {
      if (!lattice) continue;
      for (const key of lattice.joins) {
        const x = Math.floor(key / cellCount), ux = this.unitOfFine(x), uy = this.unitOfFine(key - x * cellCount);
        // Two units that painted vertices are in are answered by their rows; the prior joins the lights of the holes.
        if (ux === undefined || uy === undefined || ux === uy || (holdsVertex(ux) && holdsVertex(uy))) continue;
        const p = this.position[ux], q = this.position[uy];
        pairs.set(Math.min(p, q) * n + Math.max(p, q), 0);
      }
    }
    if (pairs.size === 0) return (this.spread = LightSpread.none);
    const norms = new Map<number, number>();
    const norm = (p: number): number => {
      let g = norms.get(p);
      if (g === undefined) {
        g = 0;
        for (const block of this.columnBlocks[p]) for (let q = start[block]; q < start[block + 1]; q++) g += A[p * n + q] * A[p * n + q];
        norms.set(p, g);
      }
      return g;
    };
    for (const key of pairs.keys()) {
      const p = Math.floor(key / n);
      pairs.set(key, SPREAD * Math.sqrt(norm(p) * norm(key - p * n)));
    }
    return (this.spread = LightSpread.fromPairs(n, pairs));
  }

  /** The spread prior of the last solve (canonical positions), for a solve that poses the lights' problem jointly. */
  lightSpread(): LightSpread {
    return this.spreadPrior();
  }

  /** Per cell (canonical order) Σ g_i t_i / √W_c per channel, t_i = colour_i / k_s: the right-hand side. */
  private cellTargets(): Float64Array {
    const n = this.order.length;
    const ks = this.material.specular;
    const b = new Float64Array(3 * n);
    for (let p = 0; p < n; p++) {
      const cell = this.order[p];
      let r = 0, g = 0, bl = 0;
      for (const s of this.members[cell]) {
        const color = this.strokes[this.strokeOfSlot[s]].color;
        const gi = this.g[s];
        r += gi * color[0]; g += gi * color[1]; bl += gi * color[2];
      }
      const root = Math.sqrt(this.cellWeight[cell]);
      b[3 * p] = ks[0] > 0 ? r / ks[0] / root : 0;
      b[3 * p + 1] = ks[1] > 0 ? g / ks[1] / root : 0;
      b[3 * p + 2] = ks[2] > 0 ? bl / ks[2] / root : 0;
    }
    return b;
  }

  /** Nonzero row blocks of every column of A (see bucketStart), after A changed. */
  private refreshColumnBlocks(columns: Iterable<number> | null): void {
    const n = this.order.length, A = this.A, start = this.bucketStart, blocks = start.length - 1;
    if (this.columnMask.length < n * blocks) this.columnMask = new Uint8Array(Math.max(n * blocks, 2 * this.columnMask.length));
    const update = (p: number) => {
      const list: number[] = [];
      const col = p * n, mask = p * blocks;
      for (let k = 0; k < blocks; k++) {
        let any = 0;
        for (let q = start[k]; q < start[k + 1]; q++) if (A[col + q] !== 0) { any = 1; break; }
        this.columnMask[mask + k] = any;
        if (any) list.push(k);
      }
      this.columnBlocks[p] = Int32Array.from(list);
    };
    if (columns === null) {
      this.columnBlocks = new Array(n);
      for (let p = 0; p < n; p++) update(p);
    } else {
      for (const cell of columns) update(this.position[cell]);
    }
  }

  /**
   * The lights (canonical positions) a live update re-solves: those within LIVE_RADIUS half-maximum
   * angles of a row or light that changed since the last solve, nearest first, up to LIVE_LIT lit
   * ones — block coordinate descent, each update exact for its block given the other lights, the
   * stroke's end settling the whole. A warm block's cost is the cube of its lit lights (its
   * passive factor), so a broad lobe, near which most of the design lies, re-solves the part of
   * it nearest the change, which moves most. Empty when nothing changed (a path point inside
   * what the stroke already painted); null (all of them) when only targets changed (a recolour
   * changes every one) or when the block would be most of a small design.
   */
  private liveBlock(targets: Float64Array): Int32Array | null {
    const n = this.order.length;
    const touched = this.touched;
    if (touched.length === 0) return sameValues(targets, this.solvedTargets) ? new Int32Array(0) : null;
    const cos = this.liveCos, l = this.lightDirection, order = this.order, weights = this.weights;
    const isLit = (p: number) => {
      const c = 3 * order[p];
      return weights[c] > 0 || weights[c + 1] > 0 || weights[c + 2] > 0;
    };
    const nearness = (p: number, stopAt: number) => {
      const c = 3 * order[p];
      let best = -2;
      for (let k = 0; k < touched.length && best <= stopAt; k += 3) best = Math.max(best, l[c] * touched[k] + l[c + 1] * touched[k + 1] + l[c + 2] * touched[k + 2]);
      return best;
    };
    // Which lights are near (stopping at the first change near enough), then — only when more
    // than LIVE_LIT of them are lit — how near, to keep the nearest.
    const chosen: number[] = [];
    let lit = 0;
    for (let p = 0; p < n; p++) {
      if (nearness(p, cos) <= cos) continue;
      chosen.push(p);
      if (isLit(p)) lit++;
    }
    if (n < SMALL_DESIGN && chosen.length > n / 2) return null;
    if (lit <= LIVE_LIT) return Int32Array.from(chosen);
    const nearest = new Float64Array(n);
    for (const p of chosen) nearest[p] = nearness(p, Infinity);
    chosen.sort((a, b) => nearest[b] - nearest[a] || a - b);
    let count = 0;
    for (lit = 0; count < chosen.length && lit < LIVE_LIT;) if (isLit(chosen[count++])) lit++;
    return Int32Array.from(chosen.slice(0, count)).sort();
  }

  /**
   * The NNLS of one channel over the lights of `block` (canonical positions; null: all), the
   * others held at their last intensities (their light taken off the targets); `passes` caps the
   * gradient evaluations (the iterate is feasible and optimal on its passive set, and the next
   * update goes on from it).
   */
  private solveChannel(targets: Float64Array, channel: number, warm: boolean, block: Int32Array | null, passes: number | undefined,
    extra: { Q: Float64Array; rank: number; f: Float64Array } | null): Float64Array {
    const n = this.order.length, A = this.A, order = this.order, gram = this.gram;
    const start = this.bucketStart, columnBlocks = this.columnBlocks;
    const vars = block ?? Int32Array.from({ length: n }, (_, p) => p);
    const m = vars.length;
    // Each column's nonzero row blocks, runs of adjacent blocks merged: [first, end) row ranges
    // (the same rows in the same order as the block lists, in fewer and longer loops).
    const ranges = new Array<Int32Array>(n);
    for (let p = 0; p < n; p++) ranges[p] = rowRanges(columnBlocks[p], start);
    const previous = new Float64Array(n);
    if (warm) for (let p = 0; p < n; p++) previous[p] = this.weights[3 * order[p] + channel];
    const b = new Float64Array(n);
    for (let p = 0; p < n; p++) b[p] = targets[3 * p + channel];
    if (block) {
      const inBlock = new Uint8Array(n);
      for (const p of block) inBlock[p] = 1;
      for (let p = 0; p < n; p++) {
        const xp = previous[p];
        if (inBlock[p] || xp === 0) continue;
        const col = p * n, list = ranges[p];
        for (let k = 0; k < list.length; k += 2) {
          const end = list[k + 1];
          for (let q = list[k]; q < end; q++) b[q] -= A[col + q] * xp;
        }
      }
    }
    const f = new Float64Array(m);
    for (let i = 0; i < m; i++) f[i] = rangeDot(A, vars[i] * n, b, ranges[vars[i]]);
    // The coupling's low-rank term ‖Qᵀw‖² − 2 f·w: its f, less what the held lights give (Qᵀ w_held).
    const rank = extra ? extra.rank : 0, Q = extra ? extra.Q : null;
    const held = new Float64Array(rank), lit = new Float64Array(rank), fExtra = new Float64Array(Q ? m : 0);
    if (extra && Q) {
      const inBlock = new Uint8Array(n);
      for (const p of vars) inBlock[p] = 1;
      for (let p = 0; p < n; p++) {
        if (inBlock[p] || previous[p] === 0) continue;
        for (let k = 0; k < rank; k++) held[k] += Q[p * rank + k] * previous[p];
      }
      for (let i = 0; i < m; i++) {
        const p = vars[i];
        let s = extra.f[p];
        for (let k = 0; k < rank; k++) s -= Q[p * rank + k] * held[k];
        fExtra[i] = s;
        f[i] += s;
      }
    }
    // The spread prior wᵀ L w (lightSpread.ts): held lights pull on their joined neighbours in the block.
    const spread = this.spreadPrior();
    const spreads = !spread.empty;
    const indexOf = new Int32Array(spreads ? n : 0).fill(-1);
    const heldPull = new Float64Array(spreads ? m : 0);
    if (spreads) {
      for (let i = 0; i < m; i++) indexOf[vars[i]] = i;
      for (let i = 0; i < m; i++) {
        for (let k = spread.start[vars[i]]; k < spread.start[vars[i] + 1]; k++) {
          const q = spread.neighbour[k];
          if (indexOf[q] < 0) heldPull[i] += spread.weight[k] * previous[q];
        }
        f[i] += heldPull[i];
      }
    }
    const lowRank = (pi: number, pj: number): number => {
      let s = 0;
      for (let k = 0; k < rank; k++) s += Q![pi * rank + k] * Q![pj * rank + k];
      return s;
    };
    const initial = new Float64Array(m);
    for (let i = 0; i < m; i++) initial[i] = previous[vars[i]];
    // Keep the Gram cache to the lights that start passive and a margin for those that enter.
    let passive = 0;
    for (let p = 0; p < n; p++) if (previous[p] > 0) passive++;
    if (gram.size > 2 * passive + 256) gram.retain((cell) => this.weights[3 * cell + channel] > 0);
    const residual = new Float64Array(n);
    const l = this.lightDirection, cos = this.conflictCos;
    let fMax = 0;
    for (let i = 0; i < m; i++) fMax = Math.max(fMax, Math.abs(f[i]));
    const { x } = nnlsSystem({
      n: m,
      f,
      entry(i, j) {
        const pi = vars[i], pj = vars[j];
        const ci = order[pi], cj = order[pj];
        const prior = spreads ? spread.entry(pi, pj) : 0;
        const cached = gram.get(ci, cj);
        if (cached !== undefined) return prior + (Q ? cached + lowRank(pi, pj) : cached);
        // Only rows where both columns have entries (K is 0 behind each light): the overlaps of
        // their row ranges, which are whole blocks, so these are the blocks both list.
        let sum = 0;
        const a = pi * n, c = pj * n, ri = ranges[pi], rj = ranges[pj];
        for (let u = 0, v = 0; u < ri.length && v < rj.length;) {
          const first = ri[u] > rj[v] ? ri[u] : rj[v];
          const end = ri[u + 1] < rj[v + 1] ? ri[u + 1] : rj[v + 1];
          for (let q = first; q < end; q++) sum += A[a + q] * A[c + q];
          if (ri[u + 1] < rj[v + 1]) u += 2; else v += 2;
        }
        gram.set(ci, cj, sum);
        return prior + (Q ? sum + lowRank(pi, pj) : sum);
      },
      gradient(x, w) {
        residual.set(b);
        for (let i = 0; i < m; i++) {
          const xi = x[i];
          if (xi === 0) continue;
          const col = vars[i] * n, list = ranges[vars[i]];
          for (let k = 0; k < list.length; k += 2) {
            const end = list[k + 1];
            for (let q = list[k]; q < end; q++) residual[q] -= A[col + q] * xi;
          }
        }
        for (let i = 0; i < m; i++) w[i] = rangeDot(A, vars[i] * n, residual, ranges[vars[i]]);
        if (Q) {
          lit.fill(0);
          for (let i = 0; i < m; i++) {
            const xi = x[i];
            if (xi === 0) continue;
            for (let k = 0; k < rank; k++) lit[k] += Q[vars[i] * rank + k] * xi;
          }
          for (let i = 0; i < m; i++) {
            let s = fExtra[i];
            for (let k = 0; k < rank; k++) s -= Q[vars[i] * rank + k] * lit[k];
            w[i] += s;
          }
        }
        if (spreads) {
          for (let i = 0; i < m; i++) {
            const p = vars[i];
            let s = heldPull[i] - spread.diagonal[p] * x[i];
            for (let k = spread.start[p]; k < spread.start[p + 1]; k++) {
              const j = indexOf[spread.neighbour[k]];
              if (j >= 0) s += spread.weight[k] * x[j];
            }
            w[i] += s;
          }
        }
      },
      conflicts(i, j) {
        const a = 3 * order[vars[i]], c = 3 * order[vars[j]];
        return l[a] * l[c] + l[a + 1] * l[c + 1] + l[a + 2] * l[c + 2] > cos;
      },
    }, { initial, batch: Math.max(1, Math.round(m * BATCH_FRACTION)), tolerance: TOLERANCE * fMax, maxIterations: passes });
    const out = previous;
    for (let i = 0; i < m; i++) out[vars[i]] = x[i];
    return out;
  }

  /**
   * The fit at every painted vertex, in vertex order. `estimated`: each vertex is shaded at its
   * cell's centroid (exact for a cell of one point, to first order in the cell's spread
   * otherwise) — the shading of n cells instead of every painted vertex, for live updates.
   */
  private fitOf(power: Map<number, number>, powers: number[], estimated: boolean): SpecularFit {
    const count = this.painted;
    const rho = new Float64Array(3 * count), g = new Float64Array(count), color = new Float64Array(3 * count);
    const slots = new Int32Array(count);
    let k = 0;
    for (let v = 0; v < this.slotOfVertex.length; v++) {
      const s = this.slotOfVertex[v];
      if (s < 0) continue;
      slots[k] = s;
      rho[3 * k] = this.rho[3 * s]; rho[3 * k + 1] = this.rho[3 * s + 1]; rho[3 * k + 2] = this.rho[3 * s + 2];
      g[k] = this.g[s];
      color.set(this.strokes[this.strokeOfSlot[s]].color, 3 * k);
      k++;
    }
    const shaded = new Float64Array(3 * count);
    if (estimated) {
      // At the cells' centroids, as the solve sees them: (A w)_p / √W_p — a fraction of the kernel
      // sums shadeDirections would evaluate.
      const n = this.order.length;
      const atCells = this.litUnits();
      for (let q = 0; q < n; q++) {
        const root = Math.sqrt(this.cellWeight[this.order[q]]);
        for (let c = 0; c < 3; c++) atCells[3 * q + c] = root > 0 ? atCells[3 * q + c] / root : 0;
      }
      if (this.coupling) for (let k = 0; k < 3 * n; k++) atCells[k] += this.coupling.given[k];
      for (let i = 0; i < count; i++) {
        const unit = this.unitOfSlot(slots[i]);
        const p = 3 * this.position[unit];
        shaded[3 * i] = atCells[p]; shaded[3 * i + 1] = atCells[p + 1]; shaded[3 * i + 2] = atCells[p + 2];
      }
    } else {
      const directions = new Float64Array(3 * power.size);
      const d = this.levelDirections;
      for (const [t, at] of power) {
        directions[at] = d[3 * t]; directions[at + 1] = d[3 * t + 1]; directions[at + 2] = d[3 * t + 2];
      }
      const sources = { count: power.size, directions, power: Float64Array.from(powers) };
      shadeDirections(rho, count, sources, this.kernel, shaded);
      if (this.coupling) {
        const given = new Float64Array(3 * count);
        this.coupling.givenAt(rho, count, given);
        for (let k = 0; k < 3 * count; k++) shaded[k] += given[k];
      }
    }
    let unseen = 0;
    for (let v = 0; v < this.unseen.length; v++) unseen += this.unseen[v];
    const fit: SpecularFit = { constrained: count, unseen, ...fitOfShading({ count, rho, g, color }, shaded, this.material.specular) };
    if (estimated) fit.estimated = true;
    return fit;
  }

  /** The unit (cell) painted slot s counts in. */
  private unitOfSlot(s: number): number {
    return this.unitOfFine(this.fineOfSlot[s]);
  }

  /** The unit (cell) of the painted points in fine cell `fine`. */
  private unitOfFine(fine: number): number {
    const unit = this.cellOfTexel.get(fine);
    return unit !== undefined ? unit : this.cellOfTexel.get(6 * this.cells * this.cells + coarseCellOf(this.cells, fine))!;
  }

}

function sameValues(a: Float64Array, b: Float64Array): boolean {
  if (a.length !== b.length) return false;
  for (let k = 0; k < a.length; k++) if (a[k] !== b[k]) return false;
  return true;
}

/** λ ≥ 0 with targets[·, c] = λ · targets[·, ref] to 1e-12, or −1 if the channels differ. */
function proportion(targets: Float64Array, ref: number, c: number, k: number): number {
  let lambda = NaN;
  for (let a = 0; a < k; a++) {
    const r = targets[3 * a + ref], t = targets[3 * a + c];
    if (Number.isNaN(lambda) && r !== 0) lambda = t / r;
  }
  if (!(lambda >= 0)) return -1;
  for (let a = 0; a < k; a++) {
    const r = targets[3 * a + ref], t = targets[3 * a + c];
    if (Math.abs(t - lambda * r) > 1e-12 * Math.max(Math.abs(t), Math.abs(r))) return -1;
  }
  return lambda;
}

/** The rows of the listed blocks (ascending) as [first, end) ranges, adjacent blocks merged. */
function rowRanges(list: Int32Array, start: Int32Array): Int32Array {
  const out: number[] = [];
  for (let k = 0; k < list.length; k++) {
    const first = start[list[k]], end = start[list[k] + 1];
    if (first === end) continue;
    if (out.length > 0 && out[out.length - 1] === first) out[out.length - 1] = end;
    else out.push(first, end);
  }
  return Int32Array.from(out);
}

/** Σ over the row ranges of a[ao + q] · b[q]. */
function rangeDot(a: Float64Array, ao: number, b: Float64Array, ranges: Int32Array): number {
  let sum = 0;
  for (let k = 0; k < ranges.length; k += 2) {
    const end = ranges[k + 1];
    for (let q = ranges[k]; q < end; q++) sum += a[ao + q] * b[q];
  }
  return sum;
}
