// The status bar: one message (info, busy or error) and a progress bar with Cancel that appears
// only for work that lasts over half a second. Its space is always reserved (style.css). A
// message longer than its two lines opens in full on a click (and closes on another, or when the
// next message comes).

export type MessageKind = 'info' | 'busy' | 'error';

export interface ProgressTask {
  update(fraction: number): void;
  end(): void;
}

const SHOW_AFTER_MS = 500;

export class StatusBar {
  private cancel: (() => void) | null = null;
  private active = 0;

  constructor(
    private readonly message: HTMLElement,
    private readonly progress: HTMLElement,
    private readonly bar: HTMLProgressElement,
    cancelButton: HTMLButtonElement,
  ) {
    cancelButton.addEventListener('click', () => this.cancel?.());
    message.addEventListener('click', () => {
      if (message.classList.contains('clipped') || message.classList.contains('expanded')) message.classList.toggle('expanded');
    });
  }

  show(text: string, kind: MessageKind = 'info'): void {
    const { message } = this;
    message.textContent = text;
    message.title = text;
    message.className = `message ${kind}`;
    message.classList.toggle('clipped', message.scrollHeight > message.clientHeight + 1);
  }

  error(text: string): void {
    this.show(text, 'error');
  }

  /** Starts a progress display; `onCancel` runs when the user presses Cancel (or Esc). */
  begin(onCancel: (() => void) | null): ProgressTask {
    const id = ++this.active;
    this.cancel = onCancel;
    this.bar.value = 0;
    const timer = setTimeout(() => {
      if (this.active === id) {
        this.progress.classList.add('visible');
        this.progress.setAttribute('aria-hidden', 'false');
      }
    }, SHOW_AFTER_MS);
    return {
      update: (fraction) => {
        if (this.active === id) this.bar.value = Math.min(1, Math.max(0, fraction));
      },
      end: () => {
        clearTimeout(timer);
        if (this.active !== id) return;
        this.cancel = null;
        this.progress.classList.remove('visible');
        this.progress.setAttribute('aria-hidden', 'true');
      },
    };
  }

  /** Esc: cancels the running task, if there is one; returns whether it did. */
  cancelRunning(): boolean {
    if (!this.cancel) return false;
    this.cancel();
    return true;
  }
}
