// The user's commands — the toolbar's buttons (ui/Toolbar.ts) and the keyboard shortcuts
// (keyboard.ts) — each handed to the piece of the app that carries it out. Undo and Redo wait
// while a drag or a stroke holds the design.

import type { Viewport } from '../render/Viewport.ts';
import type { DesignEngine } from './DesignEngine.ts';
import type { DocumentEditor } from './DocumentEditor.ts';
import type { ExportActions } from './ExportActions.ts';
import type { FileActions } from './FileActions.ts';
import { bindKeys } from './keyboard.ts';
import type { Painting } from './Painting.ts';
import type { ColorPicking } from './ColorPicking.ts';
import type { RotationController } from './RotationController.ts';
import type { StrokeSelection } from './StrokeSelection.ts';
import type { ToolSwitch } from './ToolSwitch.ts';
import type { Controls } from './ui/dom.ts';
import type { HelpOverlay } from './ui/HelpOverlay.ts';
import type { PathTracedControls } from './ui/PathTracedControls.ts';
import type { StatusBar } from './ui/StatusBar.ts';
import { bindToolbar } from './ui/Toolbar.ts';

export interface CommandTargets {
  ui: Controls;
  status: StatusBar;
  engine: DesignEngine;
  editor: DocumentEditor;
  files: FileActions;
  exports: ExportActions;
  tools: ToolSwitch;
  selection: StrokeSelection;
  rotation: RotationController;
  painting: Painting;
  viewport: Viewport;
  help: HelpOverlay;
  pathTraced: PathTracedControls;
  colorPicking: ColorPicking;
  /** A drag or a stroke holds the design. */
  busy(): boolean;
}

/** "Solved: 3 bands, 272 painted vertices, 1.3 ms." */
const solvedMessage = (bands: number, painted: number, milliseconds: number) =>
  `Solved: ${bands} bands, ${painted.toLocaleString('en')} painted ${painted === 1 ? 'vertex' : 'vertices'}, ${milliseconds.toFixed(1)} ms.`;

export function bindCommands(t: CommandTargets): void {
  const { ui, status, engine, editor, files, exports, tools, selection } = t;
  const undo = () => {
    if (!t.busy()) void editor.undo().then((undone) => undone && status.show('Undone.'));
  };
  const redo = () => {
    if (!t.busy()) void editor.redo().then((redone) => redone && status.show('Redone.'));
  };
  bindToolbar(ui, {
    openModel: (picked) => void files.openModel(picked),
    openSession: (file) => void files.openSession(file),
    saveSession: () => files.saveSession(),
    exportEnvironment: () => void exports.exportEnvironment(),
    undo,
    redo,
    toggleHelp: () => t.help.toggle(),
    solve: () => {
      // A cancelled or failed transfer is computed again; the preview light is solved meanwhile.
      if (engine.ready && !(engine.previewing && !engine.computing)) {
        engine.once('solved', (report) => status.show(solvedMessage(report.lighting.bands, report.paintedVertices, report.milliseconds)));
        engine.solve();
      } else if (!engine.computing) void editor.reshow();
    },
  });
  bindKeys({
    undo,
    redo,
    saveSession: () => files.saveSession(),
    escape: () => {
      if (t.rotation.cancel() || selection.tool.cancel() || t.colorPicking.cancel()) return;
      if (status.cancelRunning()) return;
      if (t.help.open) t.help.toggle(false);
      else if (selection.selected) selection.select(null);
      else tools.set(null);
    },
    diffuseBrush: () => tools.set('diffuse'),
    specularBrush: () => tools.set('specular'),
    selectStroke: () => tools.set('select'),
    rotateLighting: () => tools.set('rotate'),
    deleteSelected: () => {
      if (selection.selected) selection.deleteStroke(selection.selected);
    },
    scaleBrush: (factor) => t.painting.scaleBrush(factor),
    openModel: () => ui.modelFile.click(),
    exportEnvironment: () => void exports.exportEnvironment(),
    frameModel: () => t.viewport.frameModel(),
    togglePathTraced: () => t.pathTraced.toggle(),
    toggleHelp: () => t.help.toggle(),
    pickColor: () => t.colorPicking.arm(),
  });
}
