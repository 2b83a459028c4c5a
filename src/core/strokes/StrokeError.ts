/** A stroke that cannot be applied to the mesh; the message names the stroke and the field. */
export class StrokeError extends Error {
  constructor(
    readonly strokeId: string,
    readonly reason: string,
  ) {
    super(`stroke "${strokeId}": ${reason}`);
    this.name = 'StrokeError';
  }
}
