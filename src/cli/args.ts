// Argument parsing for exactly the commands of docs/contract.md. Values may follow their option
// ("--out DIR") or be attached ("--out=DIR"); a value may start with "-" (e.g. "--eye -1,2,3").

import { CliError } from './CliError.ts';
import type { Vec3 } from '../core/math/geometry.ts';
import { IMAGE_FORMATS, type ImageFormat } from '../core/export/imageFiles.ts';
import { ENVIRONMENT_LAYOUTS, type EnvironmentLayout } from '../core/export/environmentImages.ts';

export const DEFAULT_WIDTH = 512;
export const MAX_WIDTH = 16384;

export type Command =
  | { command: 'help' }
  | { command: 'solve'; session: string; out: string; width: number | undefined; formats: ImageFormat[]; layouts: EnvironmentLayout[] }
  | { command: 'shade'; session: string; out: string; eye: Vec3 };

const OPTIONS: Record<'solve' | 'shade', readonly string[]> = {
  solve: ['--out', '--width', '--format', '--layout'],
  shade: ['--out', '--eye'],
};

function parseWidth(text: string): number {
  const w = /^\d+$/.test(text) ? Number(text) : NaN;
  if (!Number.isInteger(w) || w < 2 || w % 2 !== 0 || w > MAX_WIDTH) {
    throw new CliError(`--width: expected an even whole number from 2 to ${MAX_WIDTH} (the height is half of it), got "${text}"`);
  }
  return w;
}

/** A comma list of `allowed` names, each once. */
function parseList<T extends string>(option: string, text: string, allowed: readonly T[]): T[] {
  const names = text.split(',').map((p) => p.trim());
  const out: T[] = [];
  for (const name of names) {
    if (!(allowed as readonly string[]).includes(name)) throw new CliError(`${option}: expected a comma list of ${allowed.join(', ')}, got "${name}" in "${text}"`);
    if (!out.includes(name as T)) out.push(name as T);
  }
  return out;
}

function parseEye(text: string): Vec3 {
  const parts = text.split(',');
  const values = parts.map((p) => (p.trim() === '' ? NaN : Number(p)));
  if (values.length !== 3 || !values.every(Number.isFinite)) {
    throw new CliError(`--eye: expected three numbers X,Y,Z (e.g. --eye 0,1,4), got "${text}"`);
  }
  return [values[0], values[1], values[2]];
}

export function parseArgs(argv: readonly string[]): Command {
  if (argv.length === 0) throw new CliError('missing command: expected "solve" or "shade" (see --help)');
  if (argv.includes('--help') || argv.includes('-h') || argv[0] === 'help') return { command: 'help' };
  const [command, ...rest] = argv;
  if (command !== 'solve' && command !== 'shade') {
    throw new CliError(`unknown command "${command}": expected "solve" or "shade" (see --help)`);
  }
  const allowed = OPTIONS[command];
  const values = new Map<string, string>();
  const positional: string[] = [];
  for (let k = 0; k < rest.length; k++) {
    const arg = rest[k];
    if (arg.startsWith('--')) {
      const eq = arg.indexOf('=');
      const name = eq >= 0 ? arg.slice(0, eq) : arg;
      if (!allowed.includes(name)) throw new CliError(`${command}: unknown option "${name}" (expected ${allowed.join(', ')})`);
      let value: string | undefined;
      if (eq >= 0) value = arg.slice(eq + 1);
      else if (k + 1 < rest.length) value = rest[++k];
      if (value === undefined || value === '') throw new CliError(`${command}: option ${name} needs a value`);
      if (values.has(name)) throw new CliError(`${command}: option ${name} is given twice`);
      values.set(name, value);
    } else if (arg.startsWith('-') && arg.length > 1) {
      throw new CliError(`${command}: unknown option "${arg}" (expected ${allowed.join(', ')})`);
    } else {
      positional.push(arg);
    }
  }
  if (positional.length === 0) throw new CliError(`${command}: missing the SESSION file argument`);
  if (positional.length > 1) throw new CliError(`${command}: expected one SESSION file, got ${positional.length} arguments (${positional.join(' ')})`);
  const out = values.get('--out');
  if (out === undefined) throw new CliError(`${command}: missing --out ${command === 'solve' ? 'DIR' : 'FILE.json'}`);
  if (command === 'solve') {
    const width = values.has('--width') ? parseWidth(values.get('--width')!) : undefined; // (default: the base environment's, or DEFAULT_WIDTH)
    // The contract's files (lat-long Radiance HDR) are always written; these add to them.
    const formats = parseList('--format', values.get('--format') ?? 'hdr', IMAGE_FORMATS);
    const layouts = parseList('--layout', values.get('--layout') ?? 'latlong', ENVIRONMENT_LAYOUTS);
    if (!formats.includes('hdr')) formats.unshift('hdr');
    if (!layouts.includes('latlong')) layouts.unshift('latlong');
    return { command, session: positional[0], out, width, formats, layouts };
  }
  const eye = values.get('--eye');
  if (eye === undefined) throw new CliError('shade: missing --eye X,Y,Z');
  return { command, session: positional[0], out, eye: parseEye(eye) };
}
