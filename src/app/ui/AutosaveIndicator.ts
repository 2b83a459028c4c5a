// A mark in the status bar, beside the message, for as long as autosave is failing: the message
// says it once, the mark stays (its tooltip repeats why) until saving works again.

export class AutosaveIndicator {
  private readonly mark = document.createElement('span');
  private readonly problems = new Map<string, string>();

  constructor(message: HTMLElement) {
    this.mark.className = 'autosave-off';
    this.mark.id = 'autosave-off';
    this.mark.hidden = true;
    message.after(this.mark);
  }

  /** Sets or clears (null) the problem of one part of the autosave ('design', 'model'). */
  set(part: string, problem: string | null): void {
    if (problem === null) this.problems.delete(part);
    else this.problems.set(part, problem);
    this.mark.hidden = this.problems.size === 0;
    this.mark.textContent = this.problems.has('design') ? 'Not autosaved' : 'Model not kept';
    this.mark.title = [...this.problems.values()].join('\n');
  }
}
