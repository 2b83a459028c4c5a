// What the app fetches because an address told it to (`?session=URL`, the model that session names,
// a glTF's buffers) must come from the app's own origin: a link must not make the page pull a
// design from, or announce itself to, another site. The server's Content-Security-Policy
// (connect-src 'self') blocks such fetches too; checking first means no request is made at all
// and the refusal says why.

/** `reference` resolved against `base`; throws, starting with `what`, unless it is on `origin`. */
export function sameOriginUrl(reference: string, base: string | URL, origin: string, what: string): URL {
  let url: URL;
  try {
    url = new URL(reference, base);
  } catch {
    throw new Error(`${what} is not a valid URL`);
  }
  if (url.origin !== origin) {
    // data:, javascript: and the like have the opaque origin "null": name the scheme instead.
    const where = url.origin === 'null' ? `it is a ${url.protocol} URL` : `it is on ${url.origin}`;
    throw new Error(`${what} is not from this app's own site, ${origin} (${where}), and only files from there open by URL: download it and open it with Open session or Open model instead`);
  }
  return url;
}
