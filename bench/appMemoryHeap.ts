// Where the page's ArrayBuffer memory is held: a V8 heap snapshot (CDP HeapProfiler) lists each
// backing store as a native "system / JSArrayBufferData" node of the store's byte size, owned by
// its ArrayBuffer through a `backing_store` edge. A breadth-first walk from the snapshot's root
// over strong edges gives each store a shortest retaining path, printed by edge names (object
// properties, closure variables), which names the app's field that keeps it alive.

import type { CDPSession } from 'playwright-core';

export interface HeldBuffer {
  bytes: number;
  /** The owner's class (Float32Array, …) where a typed array views it, else ArrayBuffer. */
  view: string;
  /** Edge names from the nearest named object down to the store, e.g. "DesignEngine.design.transfer". */
  path: string;
}

interface Snapshot {
  snapshot: { meta: { node_fields: string[]; node_types: [string[]]; edge_fields: string[]; edge_types: [string[]] } };
  nodes: number[];
  edges: number[];
  strings: string[];
}

export async function takeHeapSnapshot(cdp: CDPSession): Promise<Snapshot> {
  const chunks: string[] = [];
  const onChunk = (event: { chunk: string }) => chunks.push(event.chunk);
  cdp.on('HeapProfiler.addHeapSnapshotChunk', onChunk);
  try {
    await cdp.send('HeapProfiler.takeHeapSnapshot', { reportProgress: false });
  } finally {
    cdp.off('HeapProfiler.addHeapSnapshotChunk', onChunk);
  }
  return JSON.parse(chunks.join('')) as Snapshot;
}

/** Backing stores of at least `minBytes`, largest first, each with a retaining path. */
export function heldBuffers(snap: Snapshot, minBytes: number): HeldBuffer[] {
  const { meta } = snap.snapshot;
  const nodeFields = meta.node_fields.length, edgeFields = meta.edge_fields.length;
  const typeAt = meta.node_fields.indexOf('type'), nameAt = meta.node_fields.indexOf('name');
  const sizeAt = meta.node_fields.indexOf('self_size'), edgeCountAt = meta.node_fields.indexOf('edge_count');
  const nodeTypes = meta.node_types[0], edgeTypes = meta.edge_types[0];
  const { nodes, edges, strings } = snap;
  const nodeCount = nodes.length / nodeFields;
  const firstEdge = new Int32Array(nodeCount + 1);
  for (let n = 0; n < nodeCount; n++) firstEdge[n + 1] = firstEdge[n] + nodes[n * nodeFields + edgeCountAt] * edgeFields;
  const nodeName = (n: number) => strings[nodes[n * nodeFields + nameAt]];
  const nodeType = (n: number) => nodeTypes[nodes[n * nodeFields + typeAt]];
  const edgeName = (e: number) => {
    const type = edgeTypes[edges[e]];
    return type === 'element' || type === 'hidden' ? `[${edges[e + 1]}]` : strings[edges[e + 1]];
  };

  const closureName = (n: number): string | undefined => {
    for (let e = firstEdge[n]; e < firstEdge[n + 1]; e += edgeFields) {
      if (edgeName(e) === 'function') return nodeName(edges[e + 2] / nodeFields) || undefined;
    }
    return undefined;
  };

  // Shortest strong paths from the root (node 0).
  const parentEdge = new Int32Array(nodeCount).fill(-1);
  const parentNode = new Int32Array(nodeCount).fill(-1);
  const seen = new Uint8Array(nodeCount);
  const queue = new Int32Array(nodeCount);
  let head = 0, tail = 0;
  queue[tail++] = 0;
  seen[0] = 1;
  while (head < tail) {
    const n = queue[head++];
    for (let e = firstEdge[n]; e < firstEdge[n + 1]; e += edgeFields) {
      if (edgeTypes[edges[e]] === 'weak') continue;
      const to = edges[e + 2] / nodeFields;
      if (seen[to]) continue;
      seen[to] = 1;
      parentEdge[to] = e;
      parentNode[to] = n;
      queue[tail++] = to;
    }
  }

  const held: HeldBuffer[] = [];
  for (let n = 0; n < nodeCount; n++) {
    const bytes = nodes[n * nodeFields + sizeAt];
    if (bytes < minBytes || nodeType(n) !== 'native' || !nodeName(n).includes('JSArrayBufferData')) continue;
    // Walk up: store ← ArrayBuffer ← typed array ← … ← an object with a class name.
    const hops: string[] = [];
    let view = 'ArrayBuffer';
    let at = n;
    for (let depth = 0; depth < 12 && parentNode[at] >= 0; depth++) {
      const up = parentNode[at];
      const name = edgeName(parentEdge[at]).replace(/^(\d+ \/ )?part of key .* pair in WeakMap.*$/, '(value)');
      const upName = nodeName(up);
      if (/Array$/.test(upName) && upName !== 'Array' && view === 'ArrayBuffer' && name === 'buffer') view = upName;
      if (name !== 'backing_store' && name !== 'buffer') hops.unshift(name);
      at = up;
      if (upName === 'Generator') {
        // A suspended async function (or generator) keeps it in a local: name the function.
        const named = hops.filter((h) => h !== 'parameters_and_registers' && !/^\[?\d+\]?$/.test(h)); // register slots say nothing
        hops.splice(0, hops.length, `async ${closureName(up) ?? '?'}() local`, ...named);
        break;
      }
      const type = nodeType(up);
      if (type === 'object' && !/^(Object|Array|ArrayBuffer|Map|Set|system \/ .*)$/.test(upName) && !/Array$/.test(upName) && hops.length > 0) {
        hops.unshift(upName);
        break;
      }
    }
    const path = hops.join('.').replace('WeakMap.table.(value)', 'WeakMap.(value)');
    held.push({ bytes, view, path: path || '(no strong path: unreachable, awaiting GC)' });
  }
  return held.sort((a, b) => b.bytes - a.bytes);
}
