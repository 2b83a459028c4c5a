// Resident memory of the browser's processes, read from Linux /proc: the processes are found as
// descendants of a root pid (this Node process: playwright-core spawns Chromium as its child), and
// each is classified by its `--type=` switch (none: the browser process itself). VmRSS is what is
// resident now, VmHWM the kernel's per-process high-water mark of it; Pss (smaps_rollup) splits
// shared pages among the processes that map them, so the Pss of all processes adds up without
// double counting the Chromium binary or shared-memory buffers.

import { readFileSync, readdirSync } from 'node:fs';

export interface ProcessMemory {
  pid: number;
  /** browser, renderer, gpu-process, utility:<sub-type>, zygote, … */
  kind: string;
  rss: number;
  hwm: number;
  rssAnon: number;
  rssShmem: number;
  /**
   * max(VmHWM, highest VmRSS sampled): the kernel raises VmHWM only when memory is unmapped, so a
   * peak that Chromium's allocator gives back by madvise (PartitionAlloc decommit) can escape it.
   */
  peak: number;
}

const KIB = 1024;

function readText(path: string): string | null {
  try {
    return readFileSync(path, 'latin1');
  } catch {
    return null; // the process exited between listing and reading
  }
}

/** pid → parent pid for every process visible in /proc. */
function parentTable(): Map<number, number> {
  const parents = new Map<number, number>();
  for (const name of readdirSync('/proc')) {
    if (!/^\d+$/.test(name)) continue;
    const stat = readText(`/proc/${name}/stat`);
    if (!stat) continue;
    // Fields after the parenthesised command name (which may itself contain spaces or parens).
    const rest = stat.slice(stat.lastIndexOf(')') + 2).split(' ');
    parents.set(Number(name), Number(rest[1]));
  }
  return parents;
}

/** Descendants of `root` (not root itself) whose command line names chromium. */
export function chromiumDescendants(root: number): { pid: number; kind: string }[] {
  const parents = parentTable();
  const children = new Map<number, number[]>();
  for (const [pid, parent] of parents) {
    if (!children.has(parent)) children.set(parent, []);
    children.get(parent)!.push(pid);
  }
  const found: { pid: number; kind: string }[] = [];
  const stack = [...(children.get(root) ?? [])];
  while (stack.length > 0) {
    const pid = stack.pop()!;
    stack.push(...(children.get(pid) ?? []));
    // Chromium rewrites its process title, so the arguments may be joined by spaces, not NULs.
    const argv = (readText(`/proc/${pid}/cmdline`) ?? '').split(/[\0 ]/);
    if (!argv[0] || !/chrom/i.test(argv[0])) continue;
    const type = argv.find((a) => a.startsWith('--type='))?.slice('--type='.length);
    const subType = argv.find((a) => a.startsWith('--utility-sub-type='))?.slice('--utility-sub-type='.length);
    const kind = !type ? 'browser' : type === 'utility' && subType ? `utility:${subType.replace(/\.mojom\.\w+$/, '')}` : type;
    found.push({ pid, kind });
  }
  return found.sort((a, b) => a.pid - b.pid);
}

function statusField(status: string, field: string): number {
  const match = new RegExp(`^${field}:\\s+(\\d+) kB`, 'm').exec(status);
  return match ? Number(match[1]) * KIB : 0;
}

export function processMemory(pid: number, kind: string): ProcessMemory | null {
  const status = readText(`/proc/${pid}/status`);
  if (!status) return null;
  return {
    pid, kind,
    rss: statusField(status, 'VmRSS'),
    hwm: statusField(status, 'VmHWM'),
    rssAnon: statusField(status, 'RssAnon'),
    rssShmem: statusField(status, 'RssShmem'),
    peak: Math.max(statusField(status, 'VmHWM'), statusField(status, 'VmRSS')),
  };
}

/** Proportional set size in bytes, or null when unreadable. */
export function processPss(pid: number): number | null {
  const rollup = readText(`/proc/${pid}/smaps_rollup`);
  if (!rollup) return null;
  const match = /^Pss:\s+(\d+) kB/m.exec(rollup);
  return match ? Number(match[1]) * KIB : null;
}

/**
 * Samples every `intervalMs` the summed VmRSS (and RssAnon) of the root's Chromium descendants
 * (in total and per kind), keeping the highest sums seen, and remembers each process's last VmHWM (a process
 * that exits keeps the high-water mark it had).
 */
export class ChromiumMemorySampler {
  peakTotalRss = 0;
  /** Highest Σ RssAnon: private memory, without the shared binary and shared-memory buffers. */
  peakTotalAnon = 0;
  readonly peakRssByKind = new Map<string, number>();
  readonly lastSeen = new Map<number, ProcessMemory>();
  private timer: ReturnType<typeof setInterval> | null = null;

  constructor(private readonly root: number) {}

  start(intervalMs = 200): void {
    this.sample();
    this.timer = setInterval(() => this.sample(), intervalMs);
  }

  stop(): void {
    if (this.timer) clearInterval(this.timer);
    this.timer = null;
    this.sample();
  }

  /** Current memory of every live Chromium process. */
  sample(): ProcessMemory[] {
    const now: ProcessMemory[] = [];
    for (const { pid, kind } of chromiumDescendants(this.root)) {
      const m = processMemory(pid, kind);
      if (!m) continue;
      m.peak = Math.max(m.peak, this.lastSeen.get(pid)?.peak ?? 0);
      now.push(m);
      this.lastSeen.set(pid, m);
    }
    const total = now.reduce((s, m) => s + m.rss, 0);
    this.peakTotalRss = Math.max(this.peakTotalRss, total);
    this.peakTotalAnon = Math.max(this.peakTotalAnon, now.reduce((s, m) => s + m.rssAnon, 0));
    const byKind = new Map<string, number>();
    for (const m of now) byKind.set(m.kind, (byKind.get(m.kind) ?? 0) + m.rss);
    for (const [kind, rss] of byKind) this.peakRssByKind.set(kind, Math.max(this.peakRssByKind.get(kind) ?? 0, rss));
    return now;
  }

  /** Every process seen so far, with its latest reading (VmHWM and sampled peak included). */
  seen(): ProcessMemory[] {
    return [...this.lastSeen.values()];
  }
}
