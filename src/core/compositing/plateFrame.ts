// Where the background plate sits in the viewport, and the camera that matches it. The plate is a
// photograph's frame: its full height spans the camera's vertical field of view (the session's
// `camera.fov`, docs/contract.md), as a film back does. The viewport shows the whole frame, fitted
// and centred (bars beside or above it where the viewport's aspect differs, the model drawn over
// them too), so what the plate shows is what the composite at the plate's resolution holds.

export interface Rect {
  x: number;
  y: number;
  width: number;
  height: number;
}

/** The plate's frame fitted in a viewWidth × viewHeight view (y down, as CSS): the largest centred rect of the plate's aspect. */
export function plateFrame(viewWidth: number, viewHeight: number, plateWidth: number, plateHeight: number): Rect {
  const scale = Math.min(viewWidth / plateWidth, viewHeight / plateHeight);
  const width = plateWidth * scale, height = plateHeight * scale;
  return { x: (viewWidth - width) / 2, y: (viewHeight - height) / 2, width, height };
}

/**
 * The vertical field of view (degrees) of a view viewHeight tall whose centred frameHeight spans
 * `frameFov`: tan(view/2) = tan(frame/2) · viewHeight / frameHeight (same centre, same focal length).
 */
export function viewFieldOfView(frameFov: number, viewHeight: number, frameHeight: number): number {
  const half = (frameFov * Math.PI) / 360;
  return (360 / Math.PI) * Math.atan((Math.tan(half) * viewHeight) / frameHeight);
}
