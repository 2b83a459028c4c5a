// The command line's help text (docs/contract.md, "Command line").

export const USAGE = `Usage:
  illumbrush solve SESSION --out DIR [--width W] [--format LIST] [--layout LIST]
  illumbrush shade SESSION --eye X,Y,Z --out FILE.json
  illumbrush --help

Commands:
  solve   Solve the session's painted strokes for the SH environment light and write into DIR:
            lighting.json    SH coefficients of the designed lighting (rotation applied)
            radiance.json    each vertex's diffuse outgoing radiance under it
            environment.hdr  the whole environment as a lat-long Radiance HDR, W × W/2
            diffuse.hdr      its diffuse part
            specular.hdr     its specular part
            correction.exr   with a base "environment": the environment less the base
            lighting-three.js, lighting.glsl, lighting-unity.cs   the SH for engines
            blender-world.py the world for Blender (Light Path routing for two maps)
  shade   Write each vertex's outgoing radiance towards the eye position X,Y,Z as JSON.

Options:
  --out DIR | FILE.json  where to write (directories are created)
  --width W              width of the lat-long images, an even number (default 512,
                         or the base environment's width)
  --format LIST          also write the images as exr (32-bit float) and/or exr-half
                         (16-bit, clamped at 65504): e.g. --format hdr,exr,exr-half
  --layout LIST          also write them as a vertical cross (NAME-cross) and/or six
                         faces (NAME-px … NAME-nz, three.js's layout): e.g. --layout latlong,cross
  --eye X,Y,Z            eye position in model coordinates (shade)
  -h, --help             show this text

SESSION is an illumination-brush session file (*.ibsession.json). Its "mesh" is a path
relative to the session file (OBJ, PLY, STL, glTF, GLB) or "builtin:bunny".
Exit status: 0 success, 2 bad input (one line on stderr says what), 1 anything else.
`;
