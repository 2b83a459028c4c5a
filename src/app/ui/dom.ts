// The page's controls (index.html), looked up once with their element types.

function byId<T extends HTMLElement>(id: string, type: new () => T): T {
  const element = document.getElementById(id);
  if (!(element instanceof type)) throw new Error(`ui: #${id} is missing from index.html or is not a ${type.name}`);
  return element;
}

export function findControls() {
  return {
    viewportWrap: byId('viewport-wrap', HTMLDivElement),
    canvas: byId('viewport', HTMLCanvasElement),
    toolDiffuse: byId('tool-diffuse', HTMLButtonElement),
    toolSpecular: byId('tool-specular', HTMLButtonElement),
    toolSelect: byId('tool-select', HTMLButtonElement),
    toolRotate: byId('tool-rotate', HTMLButtonElement),
    openModel: byId('open-model', HTMLButtonElement),
    openSession: byId('open-session', HTMLButtonElement),
    saveSession: byId('save-session', HTMLButtonElement),
    exportEnvironment: byId('export-environment', HTMLButtonElement),
    exportLayout: byId('export-layout', HTMLSelectElement),
    exportFormat: byId('export-format', HTMLSelectElement),
    exportPackaging: byId('export-packaging', HTMLSelectElement),
    pathTraced: byId('path-traced', HTMLInputElement),
    exportImage: byId('export-image', HTMLButtonElement),
    tracedReadout: byId('traced-readout', HTMLParagraphElement),
    undo: byId('undo', HTMLButtonElement),
    redo: byId('redo', HTMLButtonElement),
    helpButton: byId('help-button', HTMLButtonElement),
    brushColor: byId('brush-color', HTMLInputElement),
    brushIntensity: byId('brush-intensity', HTMLInputElement),
    brushTarget: byId('brush-target', HTMLParagraphElement),
    brushRadius: byId('brush-radius', HTMLInputElement),
    brushRadiusValue: byId('brush-radius-value', HTMLSpanElement),
    strokeList: byId('stroke-list', HTMLOListElement),
    strokeListEmpty: byId('stroke-list-empty', HTMLParagraphElement),
    immediate: byId('immediate', HTMLInputElement),
    solve: byId('solve', HTMLButtonElement),
    showStrokes: byId('show-strokes', HTMLInputElement),
    exposure: byId('exposure', HTMLInputElement),
    exposureValue: byId('exposure-value', HTMLSpanElement),
    resetRotation: byId('reset-rotation', HTMLButtonElement),
    rotationYaw: byId('rotation-yaw', HTMLInputElement),
    rotationPitch: byId('rotation-pitch', HTMLInputElement),
    rotationRoll: byId('rotation-roll', HTMLInputElement),
    maxBands: byId('max-bands', HTMLSelectElement),
    nonNegative: byId('non-negative', HTMLInputElement),
    adaptive: byId('adaptive', HTMLInputElement),
    coupled: byId('coupled', HTMLInputElement),
    showPanorama: byId('show-panorama', HTMLInputElement),
    shownPart: byId('shown-part', HTMLSelectElement),
    panorama: byId('panorama', HTMLCanvasElement),
    lightingReadout: byId('lighting-readout', HTMLParagraphElement),
    albedo: byId('albedo', HTMLInputElement),
    shadows: byId('shadows', HTMLInputElement),
    samples: byId('samples', HTMLSelectElement),
    modelReadout: byId('model-readout', HTMLParagraphElement),
    statusMessage: byId('status-message', HTMLSpanElement),
    progress: byId('progress', HTMLSpanElement),
    progressBar: byId('progress-bar', HTMLProgressElement),
    progressCancel: byId('progress-cancel', HTMLButtonElement),
    modelFile: byId('model-file', HTMLInputElement),
    sessionFile: byId('session-file', HTMLInputElement),
    backgroundFile: byId('background-file', HTMLInputElement),
    environmentFile: byId('environment-file', HTMLInputElement),
    openEnvironment: byId('open-environment', HTMLButtonElement),
    removeEnvironment: byId('remove-environment', HTMLButtonElement),
    environmentReadout: byId('environment-readout', HTMLParagraphElement),
    environmentStrength: byId('environment-strength', HTMLInputElement),
    dropChoice: byId('drop-choice', HTMLDialogElement),
    dropChoiceTitle: byId('drop-choice-title', HTMLHeadingElement),
    dropAsEnvironment: byId('drop-as-environment', HTMLButtonElement),
    dropAsBackground: byId('drop-as-background', HTMLButtonElement),
    dropCancel: byId('drop-cancel', HTMLButtonElement),
    openBackground: byId('open-background', HTMLButtonElement),
    removeBackground: byId('remove-background', HTMLButtonElement),
    backgroundExposure: byId('background-exposure', HTMLInputElement),
    backgroundExposureValue: byId('background-exposure-value', HTMLSpanElement),
    fieldOfView: byId('field-of-view', HTMLInputElement),
    lockCamera: byId('lock-camera', HTMLInputElement),
    shadowCatcher: byId('shadow-catcher', HTMLInputElement),
    groundHeight: byId('ground-height', HTMLInputElement),
    groundHeightValue: byId('ground-height-value', HTMLSpanElement),
    groundPitch: byId('ground-pitch', HTMLInputElement),
    groundPitchValue: byId('ground-pitch-value', HTMLSpanElement),
    groundRoll: byId('ground-roll', HTMLInputElement),
    groundRollValue: byId('ground-roll-value', HTMLSpanElement),
    backgroundReadout: byId('background-readout', HTMLParagraphElement),
    pickColor: byId('pick-color', HTMLButtonElement),
    pickRing: byId('pick-ring', HTMLDivElement),
    help: byId('help', HTMLDivElement),
    helpList: byId('help-list', HTMLElement),
    helpClose: byId('help-close', HTMLButtonElement),
  };
}

export type Controls = ReturnType<typeof findControls>;

/** A label's tooltip also on the control inside it, so hovering either explains it. */
export function shareLabelTooltips(root: ParentNode): void {
  for (const label of root.querySelectorAll<HTMLLabelElement>('label[title]')) {
    const control = label.querySelector('input, select') ?? (label.htmlFor ? document.getElementById(label.htmlFor) : null);
    if (control && !control.getAttribute('title')) control.setAttribute('title', label.title);
  }
}

/** True on Apple platforms, where the shortcuts use ⌘ instead of Ctrl. */
export const IS_APPLE = typeof navigator !== 'undefined' && /Mac|iPhone|iPad/.test(navigator.platform || navigator.userAgent);

/** "Ctrl+Z" as this platform writes it. */
export function shortcutText(text: string): string {
  return IS_APPLE ? text.replace(/Ctrl\+/g, '⌘') : text;
}

/** Rewrites the Ctrl+ shortcuts in every tooltip for this platform. */
export function localiseShortcuts(root: ParentNode): void {
  if (!IS_APPLE) return;
  for (const element of root.querySelectorAll<HTMLElement>('[title*="Ctrl+"]')) element.title = shortcutText(element.title);
}
