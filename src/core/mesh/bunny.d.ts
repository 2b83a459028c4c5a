// Types for the `bunny` npm package (Mikola Lysenko's Stanford bunny, CommonJS, no typings).
declare module 'bunny' {
  const bunny: { positions: number[][]; cells: number[][] };
  export default bunny;
}
