// Opening files into the design: a model (picked or dropped; the strokes start afresh, one undo
// step brings the previous model back), a session (on the bundled model or the open one at once;
// on another model, held as `pending` until that model file is opened), files dropped together,
// and saving the session. A file that cannot be read leaves the design as it was and says why.

import { parseSession, serializeSession } from '../core/formats/sessionFile.ts';
import type { CameraSettings, Session } from '../core/formats/Session.ts';
import { isPlateFileName } from './plateFiles.ts';
import { isHDRImageFileName } from '../core/formats/hdrImageFile.ts';
import type { DesignEdit } from './DesignDocument.ts';
import type { DesignState, LoadedModel } from './DesignState.ts';
import { baseName, download, isMeshFileName, modelFromFiles } from './files.ts';
import { BUILTIN_PREFIX, builtinModel, namesModel, sessionOn, type PendingSession } from './sessionLoading.ts';
import { describeMesh } from './ui/Panel.ts';
import type { StatusBar } from './ui/StatusBar.ts';
import { plural } from './words.ts';

export interface FileActionsHost {
  readonly status: StatusBar;
  state(): DesignState | null;
  commit(edit: DesignEdit): Promise<void>;
  /** Whether the light transport is ready (a model opened before it is says so itself). */
  ready(): boolean;
  /** An image file opened or dropped: the background (Backdrop.ts). */
  openBackground(file: File): void;
  /** A dropped HDR or EXR the user chose to light the model with (CapturedEnvironment.ts). */
  openEnvironment(file: File): void;
  /** Which an HDR/EXR file is to be (it can be either); null: neither (cancelled). */
  askHDRUse(file: File): Promise<'environment' | 'background' | null>;
  /** The view now, as a session's `camera`. */
  camera(): CameraSettings;
  /** Puts the view where a session's `camera` says. */
  showCamera(camera: CameraSettings): void;
}

export class FileActions {
  /** A session waiting for the model file it is painted on. */
  pending: PendingSession | null = null;

  constructor(private readonly host: FileActionsHost) {}

  async openModel(files: File[]): Promise<void> {
    const { host } = this;
    const current = host.state();
    if (!current || files.length === 0) return;
    let model: LoadedModel;
    try {
      host.status.show(`Reading ${files[0].name}…`, 'busy');
      model = await modelFromFiles(files);
    } catch (error) {
      host.status.error(`Could not open the model: ${(error as Error).message}. The current model and strokes are unchanged.`);
      return;
    }
    const pending = this.pending;
    if (pending && namesModel(pending.session, model)) {
      this.pending = null;
      try {
        await host.commit({ kind: 'replace', state: sessionOn(pending.session, model, pending.fileName) });
        host.status.show(`Opened ${pending.fileName} on ${model.ref}.`);
      } catch (error) {
        host.status.error((error as Error).message);
      }
      return;
    }
    // (the photograph behind, if any, stays: another model goes into the same picture)
    await host.commit({ kind: 'replace', state: { ...current, model, session: { ...current.session, mesh: model.ref, strokes: [], rotation: [0, 0, 0, 1] } } });
    if (host.ready()) host.status.show(`Opened ${model.ref}: ${describeMesh(model)}. Undo brings the previous model back.`);
  }

  async openSession(file: File): Promise<void> {
    const { host } = this;
    const current = host.state();
    if (!current) return;
    let session: Session;
    try {
      session = parseSession(await file.text(), file.name);
    } catch (error) {
      host.status.error(`Could not open the session: ${(error as Error).message}. Nothing was changed.`);
      return;
    }
    // The photograph and the base environment the session names, when they are the ones open now, stay.
    const withPlate = (state: DesignState): DesignState => {
      let kept = state;
      if (current.plate && session.background && baseName(session.background.image).toLowerCase() === current.plate.ref.toLowerCase()) kept = { ...kept, plate: current.plate };
      const named = session.environment, open = current.environment;
      if (open && named && baseName(named.image).toLowerCase() === open.ref.toLowerCase() && named.strength === current.session.environment?.strength) kept = { ...kept, environment: open };
      return kept;
    };
    try {
      if (session.mesh.startsWith(BUILTIN_PREFIX)) await host.commit({ kind: 'replace', state: withPlate(sessionOn(session, builtinModel(session.mesh), file.name)) });
      else if (namesModel(session, current.model)) await host.commit({ kind: 'replace', state: withPlate(sessionOn(session, current.model, file.name)) });
      else {
        this.pending = { session, fileName: file.name };
        host.status.show(`${file.name} is painted on "${baseName(session.mesh)}": open that model file (Open model) to apply it.`);
        return;
      }
      if (session.camera) host.showCamera(session.camera);
      host.status.show(`Opened ${file.name}: ${plural(session.strokes.length, 'stroke')}.`);
    } catch (error) {
      host.status.error(`Could not open the session: ${(error as Error).message}. Nothing was changed.`);
    }
  }

  /**
   * Files dropped or picked together: a session on its own opens as one, an image on its own as
   * the background — an HDR or EXR one as the background or the environment, as the user says —
   * anything else as a model.
   */
  openFiles(files: File[]): void {
    if (files.length === 0) return;
    const session = files.find((f) => f.name.toLowerCase().endsWith('.json'));
    const meshes = files.some((f) => isMeshFileName(f.name));
    if (session && !meshes) void this.openSession(session);
    else if (!meshes && isHDRImageFileName(files[0].name)) void this.openHDR(files[0]);
    else if (!meshes && isPlateFileName(files[0].name)) this.host.openBackground(files[0]);
    else void this.openModel(files);
  }

  private async openHDR(file: File): Promise<void> {
    const use = await this.host.askHDRUse(file);
    if (use === 'environment') this.host.openEnvironment(file);
    else if (use === 'background') this.host.openBackground(file);
  }

  saveSession(): void {
    const state = this.host.state();
    if (!state) return;
    // With a photograph behind the model, the view matched to it is part of the design.
    const session = state.session.background ? { ...state.session, camera: { ...state.session.camera, ...this.host.camera() } } : state.session;
    download('design.ibsession.json', serializeSession(session), 'application/json');
    this.host.status.show(`Saved design.ibsession.json (${plural(state.session.strokes.length, 'stroke')}, model ${state.session.mesh}).`);
  }
}
