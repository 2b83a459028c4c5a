// Strokes as objects, the DOM-free parts: the picked colour kept on a stroke (strokeUi.ts), which
// stroke a click selects (strokePicking.ts), and where a press grabs a path (StrokeDrag.nearestEdge).
import { describe, expect, test } from 'vitest';
import type { Stroke } from '../src/core/formats/Session.ts';
import { parseSession, serializeSession } from '../src/core/formats/sessionFile.ts';
import { planeGrid } from '../src/core/mesh/primitives.ts';
import { diffusePaintTargets } from '../src/core/strokes/paintTargets.ts';
import { surfacePointPosition } from '../src/core/strokes/surfacePoint.ts';
import { targetRadianceFromPick } from '../src/core/color/colorPick.ts';
import { isHidden, recoloured, relativeIntensity, renamed, strokeUi, visibleStrokes, withHidden, withPickedColor } from '../src/app/strokeUi.ts';
import { strokeIndexAt } from '../src/app/strokePicking.ts';
import { nearestEdge } from '../src/app/tools/StrokeDrag.ts';

const base: Stroke = { id: 's1', kind: 'diffuse', color: [0, 0, 0], vertices: [0], extra: { layer: 'kept' } };

describe('strokeUi', () => {
  test('a painted stroke keeps its picked colour; recolouring keeps its exposure and other extra fields', () => {
    const painted = withPickedColor(base, '#FF8000', 1.5, 1);
    expect(painted.color).toEqual(targetRadianceFromPick('#ff8000', 1, 1.5));
    expect(painted.extra).toEqual({ layer: 'kept', ui: { hex: '#ff8000', intensity: 1.5, exposure: 1 } });
    expect(base.extra).toEqual({ layer: 'kept' }); // untouched
    const green = recoloured(painted, { hex: '#20ff40' });
    expect(green.color).toEqual(targetRadianceFromPick('#20ff40', 1, 1.5));
    expect(strokeUi(green)).toMatchObject({ hex: '#20ff40', intensity: 1.5, exposure: 1 });
    // Intensity relative to the picked colour: 1.5 / 2^1.
    expect(relativeIntensity(green)).toBeCloseTo(0.75, 12);
    // Survives the session file.
    const session = parseSession(serializeSession({ ...parseSession('{"format":"illumination-brush-session","version":1,"mesh":"builtin:bunny"}', 'x'), strokes: [green] }), 'y');
    expect(strokeUi(session.strokes[0])).toEqual(strokeUi(green));
  });

  test('a stroke from a file without ui fields shows its colour normalised and its brightest channel as intensity', () => {
    const ui = strokeUi({ ...base, color: [2, 1, 0] });
    expect(ui.hex).toBe('#ffbc00'); // sRGB of (1, 0.5, 0)
    expect(ui.intensity).toBe(2);
    expect(ui.name).toBe('s1');
    // Recolouring only the intensity keeps the hue (to the hex's 8 bits).
    const brighter = recoloured({ ...base, color: [2, 1, 0] }, { intensity: 4 });
    expect(brighter.color[0]).toBeCloseTo(4, 12);
    expect(brighter.color[1] / brighter.color[0]).toBeCloseTo(0.5, 2);
  });

  test('names and hiding: set, cleared back to nothing, and hidden strokes are left out of the solve', () => {
    const named = renamed(base, '  Key  ');
    expect(strokeUi(named).name).toBe('Key');
    expect(renamed(named, '').extra).toEqual({ layer: 'kept' });
    expect(renamed(named, 's1').extra).toEqual({ layer: 'kept' });
    const hidden = withHidden(named, true);
    expect(isHidden(hidden)).toBe(true);
    expect(withHidden(hidden, false).extra).toEqual({ layer: 'kept', ui: { name: 'Key' } });
    const plain: Stroke = { id: 'p', kind: 'diffuse', color: [1, 1, 1], vertices: [1] };
    expect(withHidden(withHidden(plain, true), false)).toEqual(plain);
    expect(visibleStrokes([hidden, plain]).map((s) => s.id)).toEqual(['p']);
  });
});

describe('picking strokes', () => {
  // A 2 × 2 grid of 20 × 20 cells in the xz plane (planeGrid): cell edge 0.1.
  const mesh = planeGrid(2, 20);
  const faceAt = (x: number, z: number) => {
    for (let f = 0; f < mesh.indices.length / 3; f++) {
      const p = [0, 1, 2].map((k) => mesh.indices[3 * f + k]).map((v) => [mesh.positions[3 * v], mesh.positions[3 * v + 2]]);
      const d = (a: number[], b: number[], c: number[]) => (a[0] - c[0]) * (b[1] - c[1]) - (b[0] - c[0]) * (a[1] - c[1]);
      const s1 = d([x, z], p[0], p[1]), s2 = d([x, z], p[1], p[2]), s3 = d([x, z], p[2], p[0]);
      if ((s1 >= 0 && s2 >= 0 && s3 >= 0) || (s1 <= 0 && s2 <= 0 && s3 <= 0)) {
        // Barycentric weights of (x, z) in that triangle.
        const area = d(p[0], p[1], p[2]);
        const w0 = d([x, z], p[1], p[2]) / area, w1 = d(p[0], [x, z], p[2]) / area;
        return { face: f, bary: [w0, w1, 1 - w0 - w1] as [number, number, number] };
      }
    }
    throw new Error(`no face at ${x}, ${z}`);
  };
  const vertexNear = (x: number, z: number) => {
    let best = 0, bestD = Infinity;
    for (let v = 0; v < mesh.positions.length / 3; v++) {
      const d = Math.hypot(mesh.positions[3 * v] - x, mesh.positions[3 * v + 2] - z);
      if (d < bestD) { bestD = d; best = v; }
    }
    return best;
  };
  const left: Stroke = { id: 'left', kind: 'diffuse', color: [1, 0, 0], path: [faceAt(-0.5, -0.5), faceAt(-0.5, 0.5)], radius: 0.12 };
  const right: Stroke = { id: 'right', kind: 'diffuse', color: [0, 0, 1], vertices: [vertexNear(0.5, 0)] };
  const targets = diffusePaintTargets(mesh, [left, right]);

  test('a click on a stroke selects it, beside it selects nothing', () => {
    expect(strokeIndexAt(mesh, targets, faceAt(-0.5, 0.1))).toBe(0);
    expect(strokeIndexAt(mesh, targets, faceAt(-0.47, -0.3))).toBe(0);
    expect(strokeIndexAt(mesh, targets, faceAt(0.51, 0.02))).toBe(1); // a one-vertex stroke can be hit
    expect(strokeIndexAt(mesh, targets, faceAt(0.2, 0))).toBe(-1);
    expect(strokeIndexAt(mesh, targets, faceAt(0.5, 0.4))).toBe(-1);
    expect(strokeIndexAt(mesh, diffusePaintTargets(mesh, []), faceAt(-0.5, 0))).toBe(-1);
  });

  test('the nearest painted vertex decides where strokes meet', () => {
    const a: Stroke = { id: 'a', kind: 'diffuse', color: [1, 0, 0], path: [faceAt(-0.3, 0)], radius: 0.25 };
    const b: Stroke = { id: 'b', kind: 'diffuse', color: [0, 1, 0], path: [faceAt(0.3, 0)], radius: 0.25 };
    const both = diffusePaintTargets(mesh, [a, b]);
    expect(strokeIndexAt(mesh, both, faceAt(-0.12, 0.01))).toBe(0);
    expect(strokeIndexAt(mesh, both, faceAt(0.12, 0.01))).toBe(1);
  });

  test('a press grabs the path edge (and fraction along it) nearest to it', () => {
    const path = [faceAt(-0.6, 0), faceAt(-0.2, 0), faceAt(0.2, 0.4)];
    const stroke: Stroke = { id: 'p', kind: 'diffuse', color: [1, 1, 1], path, radius: 0.1 };
    const at = (x: number, z: number) => Array.from(surfacePointPosition(mesh, faceAt(x, z)));
    const first = nearestEdge(mesh, stroke, at(-0.5, 0.02));
    expect(first.edge).toBe(0);
    expect(first.fraction).toBeCloseTo(0.25, 6);
    const second = nearestEdge(mesh, stroke, at(0, 0.2));
    expect(second.edge).toBe(1);
    expect(second.fraction).toBeCloseTo(0.5, 6);
    expect(nearestEdge(mesh, { ...stroke, path: [path[0]] }, at(0, 0))).toEqual({ edge: 0, fraction: 0 });
  });
});
