// `npm run bench`: every benchmark of the project, one after another, printing figures and
// ratios to their targets. Numbers depend on the machine; the machine is printed first.
import os from 'node:os';
import { prtBench } from './prt.ts';
import { solveBench } from './solve.ts';
import { specularBench } from './specular.ts';
import { coupledBench } from './coupled.ts';
import { environmentBench } from './environment.ts';
import { rotationBench } from './rotation.ts';
import { dragBench } from './drag.ts';
import { appMemoryBench } from './appMemory.ts';
import { frameTimeBench } from './frameTime.ts';

const log = (line: string) => console.log(line);
log(`# Illumination Brush benchmarks — ${new Date().toISOString()}`);
log(`# ${os.cpus()[0]?.model ?? 'unknown CPU'} × ${os.availableParallelism()}, ${(os.totalmem() / 2 ** 30).toFixed(0)} GiB, Node ${process.version}`);
const only = process.argv[2]; // e.g. `npm run bench -- prt`
const benches: [string, (log: (line: string) => void) => Promise<void>][] = [
  ['solve', solveBench],
  ['rotation', rotationBench],
  ['drag', dragBench],
  ['specular', specularBench],
  ['coupled', coupledBench],
  ['environment', environmentBench],
  ['prt', prtBench],
  ['frameTime', frameTimeBench], // Chromium, SwiftShader: CPU rendering
  ['appMemory', appMemoryBench], // builds the app and drives Chromium: a few minutes
];
for (const [name, bench] of benches) {
  if (only && only !== name) continue;
  log(`\n## ${name}`);
  await bench(log);
}
