// The application: composes the page's controls, the viewport, the tools and the pieces that own
// each interaction (README "How it works") around one DesignEngine and one DocumentEditor. Every
// change to the design is a DesignEdit the editor applies to the document (one undo step), shown
// by the engine and autosaved (TabLifecycle). Live changes — a stroke being painted (Painting),
// recoloured in the picker (StrokeSelection), dragged (StrokeMoving), the light being turned
// (RotationController) — are shown without touching the document and become one step when they end.

import { IDENTITY_QUATERNION } from '../core/rotation/quaternion.ts';
import { specularMaterialOf } from '../core/specular/SpecularMaterial.ts';
import { pathTracerMaterial } from '../render/pathTracerMaterial.ts';
import type { SurfaceHit } from '../render/SurfacePicker.ts';
import { Viewport } from '../render/Viewport.ts';
import { bindCommands } from './commands.ts';
import { Backdrop } from './Backdrop.ts';
import { CapturedEnvironment, askHDRUse } from './CapturedEnvironment.ts';
import { ColorPicking } from './ColorPicking.ts';
import { ShadowCatching } from './ShadowCatching.ts';
import { DEFAULT_FOV } from '../core/formats/Session.ts';
import { installDebugHook } from './debugHook.ts';
import type { DesignEdit, DesignSteps } from './DesignDocument.ts';
import { DocumentEditor } from './DocumentEditor.ts';
import { DesignEngine } from './DesignEngine.ts';
import type { DesignState } from './DesignState.ts';
import { ExportActions } from './ExportActions.ts';
import { FileActions } from './FileActions.ts';
import { Painting } from './Painting.ts';
import { PathTracedMode } from './PathTracedMode.ts';
import { readPrefs, writePrefs, type Prefs } from './prefs.ts';
import { RotationController } from './RotationController.ts';
import { renamed, strokeUi, withHidden } from './strokeUi.ts';
import { StrokeSelection } from './StrokeSelection.ts';
import { TabLifecycle } from './TabLifecycle.ts';
import { ToolSwitch } from './ToolSwitch.ts';
import { TransferService } from './TransferService.ts';
import { findControls, localiseShortcuts, shareLabelTooltips } from './ui/dom.ts';
import { reportEngine } from './ui/engineMessages.ts';
import { bindFileDrop } from './ui/fileDrop.ts';
import { HelpOverlay } from './ui/HelpOverlay.ts';
import { LightViews } from './ui/LightViews.ts';
import { Panel } from './ui/Panel.ts';
import { PathTracedControls } from './ui/PathTracedControls.ts';
import { showSolveReadouts } from './ui/SolveReadouts.ts';
import { SpecularPanel, describeLobe, findSpecularControls } from './ui/SpecularPanel.ts';
import { StatusBar } from './ui/StatusBar.ts';
import { StrokeList } from './ui/StrokeList.ts';

/** Transfer samples of a fresh design, unless the page's `?samples=` says otherwise. */
const DEFAULT_SAMPLES = 1024;

function samplesFromUrl(): number {
  const samples = Number(new URLSearchParams(location.search).get('samples'));
  return Number.isInteger(samples) && samples >= 1 ? samples : DEFAULT_SAMPLES;
}

export class App {
  private readonly ui = findControls();
  private readonly status = new StatusBar(this.ui.statusMessage, this.ui.progress, this.ui.progressBar, this.ui.progressCancel);
  private readonly viewport = new Viewport(this.ui.canvas);
  private readonly engine = new DesignEngine(this.viewport, new TransferService());
  private readonly help = new HelpOverlay(this.ui.help, this.ui.helpList, this.ui.helpClose);
  private readonly specularUi = findSpecularControls();
  private readonly lightViews = new LightViews(this.engine, this.ui.panorama, this.specularUi.cross);
  private readonly prefs: Prefs;
  private readonly panel: Panel;
  private readonly specularPanel: SpecularPanel;
  private readonly strokeList: StrokeList;
  private readonly painting: Painting;
  private readonly tools: ToolSwitch;
  private readonly selection: StrokeSelection;
  private readonly rotationControl: RotationController;
  private readonly files: FileActions;
  private readonly backdrop: Backdrop;
  private readonly capturedEnvironment: CapturedEnvironment;
  private readonly colorPicking: ColorPicking;
  private readonly shadowCatching: ShadowCatching;
  private readonly exports: ExportActions;
  private readonly pathTraced: PathTracedMode;
  private readonly pathTracedControls: PathTracedControls;
  private readonly lifecycle: TabLifecycle;
  private readonly editor: DocumentEditor;

  constructor() {
    const { ui, status, viewport, engine } = this;
    this.prefs = readPrefs({
      brushColor: ui.brushColor.value, brushIntensity: 1, brushRadius: Number(ui.brushRadius.value), exposure: 0,
      immediate: true, showStrokes: true, showPanorama: false, showCross: false, shownPart: 'environment', fieldOfView: DEFAULT_FOV, lockCamera: false,
    });
    const editor = new DocumentEditor(engine, status, () => this.prefs.immediate);
    this.editor = editor;
    const state = () => editor.state;
    const commit = (edit: DesignEdit) => editor.commit(edit);
    const pick = (x: number, y: number) => this.pick(x, y);
    const showPreview = (next: DesignState) => editor.showPreview(next);
    const setPref = <K extends keyof Prefs>(key: K, value: Prefs[K]) => this.setPref(key, value);

    this.painting = new Painting({
      status, engine, viewport, viewportWrap: ui.viewportWrap, canvas: ui.canvas, brushRadius: ui.brushRadius, prefs: () => this.prefs, setPref, state, pick,
      outlineHidden: () => this.rotationControl.trackball.over || this.rotationControl.turning, // no brush outline behind the corner sphere
      addStroke: (stroke) => editor.addPainted(stroke),
    });
    this.strokeList = new StrokeList(ui.strokeList, ui.strokeListEmpty, {
      select: (id) => this.selection.select(id, { keepTool: true }),
      rename: (id, name) => this.selection.editStroke(id, (s) => renamed(s, name), (s) => `Renamed the stroke to "${strokeUi(s).name}".`),
      setHidden: (id, hidden) => this.selection.editStroke(id, (s) => withHidden(s, hidden), (s) =>
        hidden ? `Hid ${strokeUi(s).name}: it takes no part in the solve until shown again.` : `Showing ${strokeUi(s).name} again.`),
      move: (id, to) => void commit({ kind: 'moveStroke', id, to }),
      remove: (id) => this.selection.deleteStroke(id),
    });
    this.selection = new StrokeSelection({
      status, engine, viewport, viewportWrap: ui.viewportWrap, strokeList: this.strokeList, controls: ui, prefs: () => this.prefs, setPref,
      state, pick, overCorner: () => this.rotationControl.trackball.over, preview: () => editor.preview, showPreview, commit,
      selectTool: () => {
        if (this.tools.tool !== 'select') this.tools.set('select');
      },
    });
    this.capturedEnvironment = new CapturedEnvironment({ status, controls: ui, state, commit });
    this.backdrop = new Backdrop({
      status, viewport, controls: ui, state, commit,
      viewChanged: (fieldOfView, locked) => {
        this.prefs.fieldOfView = fieldOfView;
        this.prefs.lockCamera = locked;
        writePrefs(this.prefs);
      },
    });
    this.files = new FileActions({
      status, state, commit, ready: () => engine.ready,
      openBackground: (file) => void this.backdrop.open(file),
      openEnvironment: (file) => void this.capturedEnvironment.open(file),
      askHDRUse: (file) => askHDRUse(ui, file),
      camera: () => ({ ...viewport.getPose(), fov: viewport.fieldOfView }),
      showCamera: (camera) => {
        this.backdrop.setView(camera.fov, this.prefs.lockCamera);
        viewport.setPose(camera);
      },
    });
    this.pathTraced = new PathTracedMode(viewport, {
      geometry: () => engine.view?.geometry ?? null,
      environment: () => this.exports.exportedEnvironment(),
      material: () => {
        const material = editor.state!.session.material;
        return pathTracerMaterial(material.albedo, specularMaterialOf(material));
      },
    });
    this.exports = new ExportActions({ status, engine, pathTraced: this.pathTraced, viewport, controls: ui, state, exposure: () => this.prefs.exposure });
    this.pathTracedControls = new PathTracedControls(ui, this.pathTraced, {
      exportImage: () => void this.exports.exportImage(),
      composite: () => this.editor.state?.plate !== undefined,
      failed: (message) => status.error(`Path-traced preview: cannot run in this browser (${message}); the real-time view stays.`),
    });
    this.panel = new Panel(ui, this.prefs, {
      setPref,
      editSession: (make) => {
        const current = this.editor.state;
        if (current) void commit(make(current.session));
      },
      brushColor: (hex, phase) => this.selection.brushInput({ hex }, phase),
      brushIntensity: (intensity, phase) => this.selection.brushInput({ intensity }, phase),
      rotation: (rotation) => this.rotationControl.edit(rotation),
      resetRotation: () => this.rotationControl.edit([...IDENTITY_QUATERNION]),
      refused: (message) => status.error(message),
    });
    this.rotationControl = new RotationController({
      status, engine, panel: this.panel, viewport, viewportWrap: ui.viewportWrap, state, pick, commit,
      busy: () => this.painting.drawing || this.selection.dragging,
      hideBrush: () => this.painting.showOutline(null),
    });
    this.tools = new ToolSwitch(ui, { painting: this.painting, select: this.selection.tool, rotate: this.rotationControl.tool }, engine, this.selection, status);
    this.specularPanel = new SpecularPanel(this.specularUi, this.prefs.showCross, {
      editMaterial: (material) => void commit({ kind: 'material', material }).then(() => status.show(`Specular: ${describeLobe(material)}.`)),
      showCross: (show) => setPref('showCross', show),
      editFaceSize: (faceSize) => void commit({ kind: 'specularFaceSize', faceSize }),
    });
    this.lifecycle = new TabLifecycle({
      status, files: this.files, statusMessage: ui.statusMessage, viewportWrap: ui.viewportWrap, defaultSamples: samplesFromUrl(), maxTextureSize: viewport.maxTextureSize,
      busy: () => this.busy,
      open: (opened, { restorePose, steps }) => this.open(opened, restorePose, steps),
    });

    editor.on('changed', (changed) => {
      this.strokeList.show(changed.session.strokes);
      ui.undo.disabled = !editor.canUndo;
      ui.redo.disabled = !editor.canRedo;
      this.lifecycle.save(changed, editor.steps);
    });
    editor.on('shown', (shown) => {
      this.pathTraced.changed('view'); // (a new model or material; a solve says the environment)
      this.panel.showSession(shown.session);
      this.specularPanel.showSession(shown.session);
      this.panel.showModel(shown.model);
      this.backdrop.show(shown);
      this.capturedEnvironment.show(shown);
      this.shadowCatching?.show(shown);
      this.pathTracedControls.show();
      this.selection.follow(shown);
    });
    editor.on('previewed', (previewed) => this.strokeList.show(previewed.session.strokes));
    reportEngine(engine, status);
    showSolveReadouts(engine, { ...ui, cross: this.specularUi.cross }, this.specularPanel);
    engine.on('solved', () => this.pathTraced.changed('environment'));
    engine.on('rotated', () => this.pathTraced.changed('environment'));
    engine.on('ready', (ready) => (ui.canvas.dataset.ready = String(ready)));
    viewport.controls.addEventListener('start', () => this.painting.showOutline(null));
    viewport.controls.addEventListener('change', () => this.pathTraced.changed('view'));
    viewport.controls.addEventListener('end', () => {
      const current = this.editor.state;
      if (current) setPref('camera', { model: current.session.mesh, pose: viewport.getPose() });
    });
    this.colorPicking = new ColorPicking({
      status, viewport, viewportWrap: ui.viewportWrap, button: ui.pickColor, ring: ui.pickRing, pick,
      exposure: () => this.prefs.exposure,
      plateExposure: () => this.editor.state?.session.background?.exposure ?? 0,
      brushActive: () => this.painting.active,
      overCorner: () => this.rotationControl.trackball.over,
      setBrush: (hex, intensity) => {
        if (this.selection.selected) this.selection.select(null); // the pick is for what is painted next
        ui.brushColor.value = hex;
        ui.brushIntensity.value = String(intensity);
        this.prefs.brushColor = hex;
        setPref('brushIntensity', intensity);
      },
    });
    this.shadowCatching = new ShadowCatching({ status, viewport, engine, controls: ui, state, commit });
    this.backdrop.setView(this.prefs.fieldOfView, this.prefs.lockCamera);
    this.applyDisplayPrefs();
    bindCommands({
      ui, status, engine, editor, files: this.files, exports: this.exports, tools: this.tools, selection: this.selection,
      rotation: this.rotationControl, painting: this.painting, viewport, help: this.help, pathTraced: this.pathTracedControls, colorPicking: this.colorPicking,
      busy: () => this.busy,
    });
    bindFileDrop(ui.viewportWrap, (files) => this.files.openFiles(files));
    installDebugHook(viewport, engine, this.painting.liveUpdates);
    shareLabelTooltips(document);
    localiseShortcuts(document);
  }

  /** Opens the tab's design (TabLifecycle.ts). */
  start(): Promise<void> {
    return this.lifecycle.start();
  }

  /** A drag or a stroke holds the design (no undo, redo or other design now). */
  private get busy(): boolean {
    return this.painting.drawing || this.selection.dragging || this.rotationControl.turning;
  }

  /** A design replaces the document and is shown solved, the camera where it last was on this model if `restorePose`. */
  private async open(state: DesignState, restorePose: boolean, steps: DesignSteps | null): Promise<void> {
    this.selection.select(null);
    const pose = restorePose && this.prefs.camera?.model === state.session.mesh ? this.prefs.camera.pose : null;
    const shown = this.editor.open(state, !pose, steps ?? undefined);
    if (pose) this.viewport.setPose(pose);
    await shown;
  }

  private pick(clientX: number, clientY: number): SurfaceHit | null {
    const view = this.engine.view;
    if (!view) return null;
    const [x, y] = this.viewport.toNdc(clientX, clientY);
    return view.picker.pick(this.viewport.camera, x, y);
  }

  private setPref<K extends keyof Prefs>(key: K, value: Prefs[K]): void {
    this.prefs[key] = value;
    this.applyDisplayPrefs();
    writePrefs(this.prefs);
  }

  /** Shows what the preferences change on screen (exposure, marks, panorama). */
  private applyDisplayPrefs(): void {
    const { prefs, viewport } = this;
    this.panel.showPrefs(prefs);
    viewport.material.setExposure(prefs.exposure);
    viewport.material.setShowStrokes(prefs.showStrokes);
    viewport.corner.setExposure(prefs.exposure);
    viewport.plate.setExposure(prefs.exposure);
    this.pathTraced.setExposure(prefs.exposure);
    this.lightViews.showPrefs(prefs);
    if (prefs.immediate && this.engine.stale) this.engine.solve();
    viewport.requestRender();
  }
}
