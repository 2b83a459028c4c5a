// Runs the shared contract smoke check (../shared/checks/contract-smoke.mjs) from the repository
// root, as the project's own gate on CONTRACT.md's command line.

import { describe, expect, it } from 'vitest';
import { spawnSync } from 'node:child_process';
import { existsSync } from 'node:fs';
import { resolve } from 'node:path';
import { fileURLToPath } from 'node:url';

const repoRoot = fileURLToPath(new URL('..', import.meta.url));
const script = resolve(repoRoot, '../shared/checks/contract-smoke.mjs');

describe('contract smoke check', () => {
  it('passes with 0 failed', () => {
    expect(existsSync(script), `${script} is missing`).toBe(true);
    const r = spawnSync(process.execPath, [script], { cwd: repoRoot, encoding: 'utf8', timeout: 300_000 });
    expect(r.status, r.stdout + r.stderr).toBe(0);
    expect(r.stdout).toMatch(/\b0 failed\b/);
    expect(r.stdout).not.toMatch(/^FAIL/m);
  });
});
