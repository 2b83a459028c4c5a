// Writing results: directories are created; a path that cannot be a directory is bad input.

import { mkdir, writeFile } from 'node:fs/promises';
import { dirname } from 'node:path';
import { CliError } from './CliError.ts';
import { describeFsError } from './loadInput.ts';

export async function ensureDirectory(dir: string, option: string): Promise<void> {
  try {
    await mkdir(dir, { recursive: true });
  } catch (err) {
    const code = (err as NodeJS.ErrnoException)?.code;
    if (code === 'EEXIST' || code === 'ENOTDIR') throw new CliError(`${option} "${dir}": not a directory`);
    throw new CliError(`${option} "${dir}": cannot create (${describeFsError(err)})`);
  }
}

export async function writeOutputFile(path: string, data: string | Uint8Array): Promise<void> {
  await mkdir(dirname(path), { recursive: true });
  await writeFile(path, data);
}

/** JSON as the project writes its output files: compact, one trailing newline. */
export function jsonText(value: unknown): string {
  return JSON.stringify(value) + '\n';
}
