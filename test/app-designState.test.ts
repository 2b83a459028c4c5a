import { describe, expect, test } from 'vitest';
import { freshStrokeId, transferCovers, transferOptionsOf } from '../src/app/DesignState.ts';
import { defaultSession, type Stroke } from '../src/core/formats/Session.ts';

const stroke = (id: string): Stroke => ({ id, kind: 'diffuse', color: [1, 1, 1], vertices: [0] });

describe('design state helpers', () => {
  test('fresh stroke ids never repeat one in use, whatever the session named its strokes', () => {
    expect(freshStrokeId([])).toBe('s1');
    expect(freshStrokeId([stroke('s1')])).toBe('s2');
    expect(freshStrokeId([stroke('s2'), stroke('s3')])).toBe('s4');
    expect(freshStrokeId([stroke('a'), stroke('s3'), stroke('s4')])).toBe('s5');
  });

  test('transfer is computed at the solver bands with the session sampling', () => {
    const session = defaultSession();
    session.solver.bands = 5;
    session.transfer.samples = 256;
    session.transfer.shadows = false;
    expect(transferOptionsOf(session)).toEqual({ bands: 5, samples: 256, shadows: false });
  });

  test('more bands serve fewer; other samples, shadows or seed do not', () => {
    const have = { bands: 5, samples: 256, shadows: true };
    expect(transferCovers(have, { bands: 3, samples: 256, shadows: true })).toBe(true);
    expect(transferCovers(have, { bands: 5, samples: 256, shadows: true })).toBe(true);
    expect(transferCovers(have, { bands: 6, samples: 256, shadows: true })).toBe(false);
    expect(transferCovers(have, { bands: 3, samples: 1024, shadows: true })).toBe(false);
    expect(transferCovers(have, { bands: 3, samples: 256, shadows: false })).toBe(false);
    expect(transferCovers(have, { bands: 3, samples: 256, shadows: true, seed: 1 })).toBe(false);
  });
});
