// Where the camera starts: looking at the model's bounding sphere from the front (+Z), a little
// from the right and above, far enough that the whole sphere fits the view with a margin.

/** Direction from the model's centre to the camera (not normalised). */
export const FRAMING_DIRECTION: readonly [number, number, number] = [0.35, 0.3, 1];
/** Bounding-sphere radius × this = the radius that fills the vertical field of view. */
export const FRAMING_MARGIN = 1.15;
