// The brush outline: a circle of the brush radius (model units) lying on the surface under the
// pointer, so the artist sees how much a stroke will paint before pressing.

import { BufferGeometry, Float32BufferAttribute, LineBasicMaterial, LineLoop, Quaternion, Vector3 } from 'three';

const SEGMENTS = 48;
const Z_AXIS = new Vector3(0, 0, 1);

export class BrushCursor {
  readonly object: LineLoop;
  private readonly rotation = new Quaternion();

  constructor() {
    const points: number[] = [];
    for (let k = 0; k < SEGMENTS; k++) {
      const a = (2 * Math.PI * k) / SEGMENTS;
      points.push(Math.cos(a), Math.sin(a), 0);
    }
    const geometry = new BufferGeometry();
    geometry.setAttribute('position', new Float32BufferAttribute(points, 3));
    this.object = new LineLoop(geometry, new LineBasicMaterial({ color: 0xffffff, transparent: true, opacity: 0.85, depthTest: false }));
    this.object.renderOrder = 10;
    this.object.visible = false;
  }

  /** Places the circle at `position` facing along `normal`, or hides it (position null). */
  place(position: Vector3 | null, normal: Vector3 | null, radius: number): void {
    if (!position || !normal) {
      this.object.visible = false;
      return;
    }
    this.rotation.setFromUnitVectors(Z_AXIS, normal);
    this.object.quaternion.copy(this.rotation);
    this.object.position.copy(position).addScaledVector(normal, radius * 0.02);
    this.object.scale.setScalar(radius);
    this.object.visible = true;
  }
}
