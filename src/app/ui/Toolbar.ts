// The toolbar's file, history and help buttons and the Solve button: each does what its keyboard
// shortcut does (keyboard.ts), through the same actions. The tool buttons are ToolSwitch's.

import type { Controls } from './dom.ts';

export interface ToolbarActions {
  openModel(files: File[]): void;
  openSession(file: File): void;
  saveSession(): void;
  exportEnvironment(): void;
  undo(): void;
  redo(): void;
  toggleHelp(): void;
  solve(): void;
}

export function bindToolbar(ui: Controls, actions: ToolbarActions): void {
  ui.openModel.addEventListener('click', () => ui.modelFile.click());
  ui.modelFile.addEventListener('change', () => {
    const files = [...(ui.modelFile.files ?? [])];
    ui.modelFile.value = ''; // the same file picked again is a change too
    actions.openModel(files);
  });
  ui.openSession.addEventListener('click', () => ui.sessionFile.click());
  ui.sessionFile.addEventListener('change', () => {
    const file = ui.sessionFile.files?.[0];
    ui.sessionFile.value = '';
    if (file) actions.openSession(file);
  });
  ui.saveSession.addEventListener('click', () => actions.saveSession());
  ui.exportEnvironment.addEventListener('click', () => actions.exportEnvironment());
  ui.undo.addEventListener('click', () => actions.undo());
  ui.redo.addEventListener('click', () => actions.redo());
  ui.helpButton.addEventListener('click', () => actions.toggleHelp());
  ui.solve.addEventListener('click', () => actions.solve());
}
