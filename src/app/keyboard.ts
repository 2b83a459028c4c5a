// The keyboard shortcuts (listed for the user in ui/HelpOverlay.ts). Letters do nothing while a
// text or number field has the focus (a stroke's name, the intensity); Ctrl (⌘ on macOS)
// combinations work everywhere but in fields, where Ctrl+Z belongs to the field.

export interface KeyActions {
  undo(): void;
  redo(): void;
  saveSession(): void;
  /** Esc: cancel a drag or a computation, else close the help, else deselect, else put the tool down. */
  escape(): void;
  diffuseBrush(): void;
  specularBrush(): void;
  selectStroke(): void;
  rotateLighting(): void;
  /** Delete / Backspace: delete the selected stroke. */
  deleteSelected(): void;
  /** `[` (factor < 1) and `]` (factor > 1). */
  scaleBrush(factor: number): void;
  openModel(): void;
  exportEnvironment(): void;
  frameModel(): void;
  togglePathTraced(): void;
  toggleHelp(): void;
  /** I: Pick color (the next click on the viewport). */
  pickColor(): void;
}

const NON_TEXT_INPUTS = ['checkbox', 'radio', 'range', 'color', 'button', 'submit', 'file'];
/** [ and ] scale the brush radius by this factor. */
export const BRUSH_SCALE_STEP = 1.25;

function isTyping(target: EventTarget | null): boolean {
  if (target instanceof HTMLInputElement) return !NON_TEXT_INPUTS.includes(target.type);
  return target instanceof HTMLSelectElement || target instanceof HTMLTextAreaElement;
}

export function bindKeys(actions: KeyActions): void {
  window.addEventListener('keydown', (e) => {
    const typing = isTyping(e.target);
    const mod = e.ctrlKey || e.metaKey;
    const key = e.key.toLowerCase();
    let handled = true;
    if (mod && key === 'z' && !typing) (e.shiftKey ? actions.redo : actions.undo)();
    else if (mod && key === 'y' && !typing) actions.redo();
    else if (mod && key === 's') actions.saveSession();
    else if (e.key === 'Escape') actions.escape();
    else if (mod || e.altKey || typing) handled = false;
    else if (key === 'b') actions.diffuseBrush();
    else if (key === 's') actions.specularBrush(); // Ctrl+S (save) is taken above
    else if (key === 'v') actions.selectStroke();
    else if (key === 'r') actions.rotateLighting();
    else if (e.key === 'Delete' || e.key === 'Backspace') actions.deleteSelected();
    else if (e.key === '[' || e.key === ']') actions.scaleBrush(e.key === ']' ? BRUSH_SCALE_STEP : 1 / BRUSH_SCALE_STEP);
    else if (key === 'o') actions.openModel();
    else if (key === 'e') actions.exportEnvironment();
    else if (key === 'f') actions.frameModel();
    else if (key === 'p') actions.togglePathTraced();
    else if (key === 'i') actions.pickColor();
    else if (e.key === '?') actions.toggleHelp();
    else handled = false;
    if (handled && (mod || e.key !== 'Escape')) e.preventDefault();
  });
}
