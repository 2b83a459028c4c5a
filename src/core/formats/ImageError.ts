/** An image file that cannot be used; the message names the file and what is wrong with it. */
export class ImageError extends Error {
  constructor(
    readonly fileName: string,
    readonly reason: string,
  ) {
    super(`${fileName}: ${reason}`);
    this.name = 'ImageError';
  }
}
