// A small notice over the viewport's bottom-left corner, not modal: the other designs autosaved in
// this browser that no open tab is editing, each with Restore. Restoring one puts it in this tab;
// the design the tab had stays autosaved (and is offered in its turn). Emits 'restore' (the
// design's id).

import { Emitter } from '../Emitter.ts';
import { describeDesign, type DesignInfo } from '../recentDesigns.ts';

const MAX_ROWS = 5;

export class RecoveryNotice extends Emitter<{ restore: string }> {
  private readonly root = document.createElement('section');
  /** The list the user dismissed: shown again only when it changes. */
  private dismissed = '';
  private shown = '';

  constructor(parent: HTMLElement) {
    super();
    this.root.className = 'recovery';
    this.root.setAttribute('aria-label', 'Autosaved designs');
    this.root.hidden = true;
    parent.append(this.root);
  }

  get open(): boolean {
    return !this.root.hidden;
  }

  /** Offers `designs` (newest first); none hides the notice. */
  show(designs: readonly DesignInfo[], now = Date.now()): void {
    const signature = designs.map((d) => `${d.id}@${d.savedAt}`).join(' ');
    if (designs.length === 0 || signature === this.dismissed) {
      this.root.hidden = true;
      return;
    }
    if (signature === this.shown && this.open) return;
    this.shown = signature;
    const title = document.createElement('p');
    title.className = 'title';
    title.textContent = `${designs.length === 1 ? '1 other design' : `${designs.length} other designs`} autosaved in this browser, open in no tab:`;
    const list = document.createElement('ul');
    for (const design of designs.slice(0, MAX_ROWS)) {
      const row = document.createElement('li');
      const what = document.createElement('span');
      what.textContent = describeDesign(design, now);
      const restore = document.createElement('button');
      restore.type = 'button';
      restore.textContent = 'Restore';
      restore.setAttribute('aria-label', `Restore ${what.textContent}`);
      restore.title = 'Restore: continue this design in this tab; the design this tab has now stays autosaved';
      restore.addEventListener('click', () => this.emit('restore', design.id));
      row.append(what, restore);
      list.append(row);
    }
    if (designs.length > MAX_ROWS) {
      const more = document.createElement('li');
      more.className = 'more';
      more.textContent = `and ${designs.length - MAX_ROWS} older`;
      list.append(more);
    }
    const dismiss = document.createElement('button');
    dismiss.type = 'button';
    dismiss.className = 'quiet';
    dismiss.textContent = 'Dismiss';
    dismiss.title = 'Dismiss: hide this list; the designs stay autosaved';
    dismiss.addEventListener('click', () => {
      this.dismissed = signature;
      this.root.hidden = true;
    });
    this.root.replaceChildren(title, list, dismiss);
    this.root.hidden = false;
  }
}
