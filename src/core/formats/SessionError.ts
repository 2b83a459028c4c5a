/**
 * A session file that cannot be used. The message names the file and the field path,
 * e.g. "s.ibsession.json: strokes[0].color: expected 3 numbers, got 2".
 */
export class SessionError extends Error {
  constructor(
    readonly fileName: string,
    /** Dotted/indexed path of the offending field; empty for the file as a whole. */
    readonly field: string,
    readonly reason: string,
  ) {
    super(field ? `${fileName}: ${field}: ${reason}` : `${fileName}: ${reason}`);
    this.name = 'SessionError';
  }
}
