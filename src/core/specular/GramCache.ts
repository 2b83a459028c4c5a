// Entries H_ij = a_i · a_j of the normal matrix of a least-squares problem whose columns a_i are
// keyed by stable ids, computed once and kept while the problem changes a little between
// solves. A warm-started NNLS refactors H on its passive set at every solve; forming that from
// the columns costs m·|P|² (m rows), this cache makes it |P|² lookups plus, per changed row r
// (a_ri old → new), the rank-two correction H_ij += new_i new_j − old_i old_j to every entry kept,
// and per changed column the loss of that column's entries.

export class GramCache {
  /** Gram index of each key (−1: none), and the key of each Gram index (−1: free). */
  private indexOf = new Int32Array(0);
  private keyOf = new Int32Array(0);
  private free: number[] = [];
  private capacity = 0;
  private used = 0;
  /** H between Gram indices a, b at a·capacity + b (both halves kept), valid where `known`. */
  private H = new Float64Array(0);
  private known = new Uint8Array(0);

  /** Keys in use with a Gram index. */
  get size(): number {
    return this.used;
  }

  /** The cached H between two keys, or undefined. */
  get(i: number, j: number): number | undefined {
    const a = i < this.indexOf.length ? this.indexOf[i] : -1, b = j < this.indexOf.length ? this.indexOf[j] : -1;
    if (a < 0 || b < 0 || !this.known[a * this.capacity + b]) return undefined;
    return this.H[a * this.capacity + b];
  }

  set(i: number, j: number, value: number): void {
    const a = this.assign(i), b = this.assign(j);
    const c = this.capacity;
    this.H[a * c + b] = value;
    this.H[b * c + a] = value;
    this.known[a * c + b] = 1;
    this.known[b * c + a] = 1;
  }

  /** Column `key` changed: forget its entries. */
  invalidate(key: number): void {
    const a = key < this.indexOf.length ? this.indexOf[key] : -1;
    if (a < 0) return;
    const c = this.capacity;
    this.known.fill(0, a * c, (a + 1) * c);
    for (let b = 0; b < c; b++) this.known[b * c + a] = 0;
  }

  /** Forgets `key` altogether (its column is gone). */
  release(key: number): void {
    const a = key < this.indexOf.length ? this.indexOf[key] : -1;
    if (a < 0) return;
    this.invalidate(key);
    this.indexOf[key] = -1;
    this.keyOf[a] = -1;
    this.free.push(a);
    this.used--;
  }

  /** Forgets every key not in `keep`. */
  retain(keep: (key: number) => boolean): void {
    for (let a = 0; a < this.capacity; a++) {
      const key = this.keyOf[a];
      if (key >= 0 && !keep(key)) this.release(key);
    }
  }

  clear(): void {
    this.known.fill(0);
    this.indexOf.fill(-1);
    this.keyOf.fill(-1);
    this.free = [];
    for (let a = this.capacity - 1; a >= 0; a--) this.free.push(a);
    this.used = 0;
  }

  /** The keys with a Gram index, and their indices (for rowUpdate's value arrays). */
  members(): { keys: Int32Array; indices: Int32Array } {
    const keys = new Int32Array(this.used), indices = new Int32Array(this.used);
    let k = 0;
    for (let a = 0; a < this.capacity; a++) if (this.keyOf[a] >= 0) { keys[k] = this.keyOf[a]; indices[k++] = a; }
    return { keys, indices };
  }

  /**
   * Rows of the problem changed: `before[r][k]` and `after[r][k]` are row r's entries in the
   * columns of members().keys[k]. Every known entry gets Σ_r new_ri new_rj − old_ri old_rj.
   */
  rowsUpdate(indices: Int32Array, before: readonly Float64Array[], after: readonly Float64Array[]): void {
    const rows = before.length, m = indices.length;
    if (rows === 0) return;
    // Column-major copies (a key's entries in the changed rows side by side, for contiguous sums),
    // keeping only the keys some changed row touches: the others' entries do not change.
    const active: number[] = [];
    const newRows = new Float64Array(m * rows), oldRows = new Float64Array(m * rows);
    for (let k = 0; k < m; k++) {
      let any = false;
      const at = active.length * rows;
      for (let r = 0; r < rows; r++) {
        const o = before[r][k], a = after[r][k];
        oldRows[at + r] = o;
        newRows[at + r] = a;
        if (o !== 0 || a !== 0) any = true;
      }
      if (any) active.push(k);
    }
    const c = this.capacity, H = this.H, known = this.known;
    // H and `known` are symmetric: each pair once, both halves written.
    for (let u = 0; u < active.length; u++) {
      const a = indices[active[u]], au = u * rows;
      for (let v = u; v < active.length; v++) {
        const b = indices[active[v]];
        if (!known[a * c + b]) continue;
        const bv = v * rows;
        let sum = 0;
        for (let r = 0; r < rows; r++) sum += newRows[au + r] * newRows[bv + r] - oldRows[au + r] * oldRows[bv + r];
        H[a * c + b] += sum;
        if (a !== b) H[b * c + a] += sum;
      }
    }
  }

  private assign(key: number): number {
    if (key >= this.indexOf.length) {
      const grown = new Int32Array(Math.max(16, 2 * key + 2)).fill(-1);
      grown.set(this.indexOf);
      this.indexOf = grown;
    }
    let a = this.indexOf[key];
    if (a >= 0) return a;
    if (this.free.length === 0) this.grow();
    a = this.free.pop()!;
    this.indexOf[key] = a;
    this.keyOf[a] = key;
    this.used++;
    return a;
  }

  private grow(): void {
    const old = this.capacity;
    const c = Math.max(64, 2 * old);
    const H = new Float64Array(c * c), known = new Uint8Array(c * c);
    for (let a = 0; a < old; a++) {
      H.set(this.H.subarray(a * old, (a + 1) * old), a * c);
      known.set(this.known.subarray(a * old, (a + 1) * old), a * c);
    }
    const keyOf = new Int32Array(c).fill(-1);
    keyOf.set(this.keyOf);
    this.H = H;
    this.known = known;
    this.keyOf = keyOf;
    for (let a = c - 1; a >= old; a--) this.free.push(a);
    this.capacity = c;
  }
}
