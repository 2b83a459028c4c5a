// Progress of long steps on stderr (docs/contract.md): rewritten in place on a terminal, a few
// plain lines otherwise (logs, test harnesses).

export interface Progress {
  update(fraction: number): void;
  done(): void;
}

export function stderrProgress(label: string): Progress {
  const tty = process.stderr.isTTY === true;
  const start = performance.now();
  let lastShown = -1;
  const show = (percent: number) => {
    if (tty) process.stderr.write(`\r${label} ${percent}%`);
    else process.stderr.write(`${label} ${percent}%\n`);
  };
  show(0);
  lastShown = 0;
  return {
    update(fraction) {
      const percent = Math.floor(Math.max(0, Math.min(1, fraction)) * 100);
      const step = tty ? 1 : 25; // a line per quarter when not on a terminal
      if (percent >= lastShown + step && percent < 100) {
        lastShown = percent - (percent % step);
        show(lastShown);
      }
    },
    done() {
      const seconds = ((performance.now() - start) / 1000).toFixed(1);
      process.stderr.write(`${tty ? '\r' : ''}${label} 100% (${seconds} s)\n`);
    },
  };
}

/** One informational line on stderr. */
export function note(message: string): void {
  process.stderr.write(`illumbrush: ${message}\n`);
}
