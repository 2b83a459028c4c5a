/**
 * Bad input to the command line (arguments, a missing or unreadable file): exit status 2 with
 * the message as the one line on stderr. Anything that is not a CliError, SessionError,
 * MeshError or StrokeError is a failure of the program itself (exit status 1).
 */
export class CliError extends Error {
  constructor(message: string) {
    super(message);
    this.name = 'CliError';
  }
}
