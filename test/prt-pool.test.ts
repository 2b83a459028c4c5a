// NodeTransferPool: real worker threads give exactly computeTransfer's output, report progress,
// cancel with an AbortError, and survive for the next job.
import { afterAll, describe, expect, test } from 'vitest';
import { readFileSync } from 'node:fs';
import { parseOBJ } from '../src/core/mesh/obj.ts';
import { icosphere } from '../src/core/mesh/primitives.ts';
import { computeTransfer } from '../src/core/prt/computeTransfer.ts';
import { chunkSize } from '../src/core/prt/TransferScheduler.ts';
import { NodeTransferPool } from '../src/workers/NodeTransferPool.ts';
import { fixturePath } from './fixtures/fixturePath.ts';

const dataDir = fixturePath('meshes/');
const bunny = parseOBJ(readFileSync(dataDir + 'stanford-bunny.obj', 'utf8'), 'stanford-bunny.obj');
const torus = parseOBJ(readFileSync(dataDir + 'torus.obj', 'utf8'), 'torus.obj');

const pool = new NodeTransferPool(2);
afterAll(() => pool.dispose());

function sameBits(a: Float32Array, b: Float32Array): boolean {
  return a.length === b.length && Buffer.from(a.buffer, a.byteOffset, a.byteLength).equals(Buffer.from(b.buffer, b.byteOffset, b.byteLength));
}

describe('NodeTransferPool', () => {
  test('2 threads give bit-identical output to single-thread computeTransfer (torus and bunny)', async () => {
    const torusOptions = { bands: 4, samples: 96, shadows: true, seed: 7 };
    const fractions: number[] = [];
    const fromPool = await pool.compute(torus, torusOptions, { onProgress: (f) => fractions.push(f) });
    expect(sameBits(fromPool, computeTransfer(torus, torusOptions))).toBe(true);
    // Dynamic scheduling in several chunks, progress increasing to 1.
    expect(fractions.length).toBe(Math.ceil(2304 / chunkSize(2304, 96, 2)));
    expect(fractions.length).toBeGreaterThanOrEqual(16);
    for (let i = 1; i < fractions.length; i++) expect(fractions[i]).toBeGreaterThan(fractions[i - 1]);
    expect(fractions[fractions.length - 1]).toBe(1);

    const bunnyOptions = { bands: 3, samples: 12, shadows: true };
    const bunnyPool = await pool.compute(bunny, bunnyOptions);
    expect(sameBits(bunnyPool, computeTransfer(bunny, bunnyOptions))).toBe(true);
    // Unreferenced vertices stay zero through the pool as well.
    let zeroRows = 0;
    for (let v = 0; v < 35947; v++) if (bunny.normals[3 * v] === 0 && bunny.normals[3 * v + 1] === 0 && bunny.normals[3 * v + 2] === 0 && bunnyPool[9 * v] === 0) zeroRows++;
    expect(zeroRows).toBe(1113);
  });

  test('cancelling rejects with an AbortError promptly; the pool works afterwards', async () => {
    const controller = new AbortController();
    const started = performance.now();
    let progressCalls = 0;
    const job = pool.compute(bunny, { bands: 3, samples: 4096, shadows: true }, {
      signal: controller.signal,
      onProgress: () => { if (++progressCalls === 1) controller.abort(); },
    });
    await expect(job).rejects.toMatchObject({ name: 'AbortError' });
    // The whole job would take minutes on two cores; it stops after the first chunk.
    expect(performance.now() - started).toBeLessThan(15000);
    expect(progressCalls).toBe(1);

    const already = new AbortController();
    already.abort();
    await expect(pool.compute(torus, { bands: 2, samples: 8, shadows: true }, { signal: already.signal })).rejects.toMatchObject({ name: 'AbortError' });

    const mesh = icosphere(2);
    const options = { bands: 3, samples: 64, shadows: true };
    expect(sameBits(await pool.compute(mesh, options), computeTransfer(mesh, options))).toBe(true);
  });

  test('queued jobs run in order; bad options reject with a prt: error; disposed pools reject', async () => {
    const a = pool.compute(torus, { bands: 2, samples: 16, shadows: false });
    const b = pool.compute(torus, { bands: 3, samples: 16, shadows: true });
    const [ta, tb] = await Promise.all([a, b]);
    expect(ta.length).toBe(2304 * 4);
    expect(tb.length).toBe(2304 * 9);
    expect(sameBits(tb, computeTransfer(torus, { bands: 3, samples: 16, shadows: true }))).toBe(true);
    await expect(pool.compute(torus, { bands: 9, samples: 16, shadows: true })).rejects.toThrow(/prt: bands must be an integer 1…8/);
    // An error inside a worker (here: the hierarchy build refusing a bad index) rejects the job
    // with the worker's message, and the pool recovers.
    const broken = { positions: new Float32Array(9), normals: new Float32Array([0, 0, 1, 0, 0, 1, 0, 0, 1]), indices: new Uint32Array([0, 1, 7]) };
    await expect(pool.compute(broken, { bands: 2, samples: 4, shadows: true })).rejects.toThrow(/prt: triangle 0 refers to vertex 7, but the mesh has 3/);
    expect(sameBits(await pool.compute(torus, { bands: 2, samples: 8, shadows: true }), computeTransfer(torus, { bands: 2, samples: 8, shadows: true }))).toBe(true);
    const other = new NodeTransferPool(1);
    other.dispose();
    await expect(other.compute(torus, { bands: 2, samples: 4, shadows: false })).rejects.toThrow(/prt: the transfer pool has been disposed/);
  });
});
