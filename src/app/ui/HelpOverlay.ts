// The "?" overlay: every keyboard shortcut and mouse gesture, from one table.

import { shortcutText } from './dom.ts';

export const SHORTCUTS: readonly [keys: string, what: string][] = [
  ['B', 'Diffuse brush'],
  ['S', 'Specular brush: paint a highlight as seen from the current view'],
  ['V', 'Select stroke'],
  ['R', 'Rotate lighting'],
  ['[  ]', 'Smaller / larger brush'],
  ['I', 'Pick color: the next click on the photograph or the model sets the brush colour to the radiance shown there'],
  ['Ctrl+click', 'Pick color at once, with a brush in hand'],
  ['Left-drag', 'Paint with the active brush'],
  ['Click a stroke', 'Select it (Select stroke); Brush color and intensity then recolour it; a specular stroke brings back the view it was painted from'],
  ['Drag a stroke', 'Slide it over the surface (Select stroke; a left-drag elsewhere orbits)'],
  ['Delete, Backspace', 'Delete the selected stroke'],
  ['Drag on the model', 'Turn the whole lighting so the grabbed highlight or shadow follows the cursor (Rotate lighting)'],
  ['Drag the corner sphere', 'Turn the whole lighting like a trackball (any tool)'],
  ['Right-drag, Alt+left-drag', 'Orbit the camera'],
  ['Middle-drag, Shift+right-drag', 'Pan'],
  ['Wheel', 'Zoom'],
  ['Ctrl+Z', 'Undo'],
  ['Ctrl+Shift+Z, Ctrl+Y', 'Redo'],
  ['Ctrl+S', 'Save session'],
  ['O', 'Open model'],
  ['E', 'Export environment'],
  ['F', 'Frame the model'],
  ['P', 'Path-traced preview on / off'],
  ['Esc', 'Cancel a drag, a rotation or a computation / close this / deselect / put the tool down'],
  ['?', 'Show or hide this help'],
];

export class HelpOverlay {
  private readonly dialog: HTMLElement;
  private readonly list: HTMLElement;

  constructor(dialog: HTMLElement, list: HTMLElement, close: HTMLButtonElement) {
    this.dialog = dialog;
    this.list = list;
    for (const [keys, what] of SHORTCUTS) {
      const dt = document.createElement('dt');
      dt.textContent = shortcutText(keys);
      const dd = document.createElement('dd');
      dd.textContent = what;
      list.append(dt, dd);
    }
    close.addEventListener('click', () => this.toggle(false));
  }

  get open(): boolean {
    return !this.dialog.hidden;
  }

  /** Opened, the list has the focus, so the arrows and Page Up/Down scroll it where it is taller than the window. */
  toggle(open = !this.open): void {
    this.dialog.hidden = !open;
    if (open) this.list.focus({ preventScroll: true });
  }
}
