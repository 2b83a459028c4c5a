// The ground plane that catches the model's shadow on the photograph (shadowCatcher.ts): drawn
// after the plate and before the model, it shows the plate darkened by the shadow ratio.

import { BufferAttribute, BufferGeometry, GLSL3, Mesh, ShaderMaterial, type Texture } from 'three';
import type { TriangleMesh } from '../core/mesh/TriangleMesh.ts';
import { displayUniforms } from './displayTransform.glsl.ts';
import { shadowCatcherFragmentShader, shadowCatcherVertexShader } from './shadowCatcher.glsl.ts';

export class ShadowCatcherMesh {
  readonly material = new ShaderMaterial({
    glslVersion: GLSL3,
    vertexShader: shadowCatcherVertexShader,
    fragmentShader: shadowCatcherFragmentShader,
    uniforms: { uPlate: { value: null }, uPlateGain: { value: 1 }, ...displayUniforms(), uFrame: { value: [0, 0, 1, 1] } },
  });
  readonly mesh: Mesh;

  constructor(ground: TriangleMesh) {
    const geometry = new BufferGeometry();
    geometry.setAttribute('position', new BufferAttribute(ground.positions, 3));
    geometry.setAttribute('ratio', new BufferAttribute(new Float32Array(ground.positions.length).fill(1), 3));
    geometry.setIndex(new BufferAttribute(ground.indices, 1));
    this.mesh = new Mesh(geometry, this.material);
    this.mesh.frustumCulled = false;
    this.mesh.renderOrder = -1; // before the model, over the plate
  }

  /** The ground's shadow ratio per vertex (RGB). */
  setRatio(ratio: Float32Array): void {
    const attribute = this.mesh.geometry.getAttribute('ratio') as BufferAttribute;
    (attribute.array as Float32Array).set(ratio);
    attribute.needsUpdate = true;
  }

  /** The plate it shows, its gain and the display's, and its frame in the drawing buffer (pixels, bottom-left origin). */
  setPlate(texture: Texture | null, plateGain: number, exposureGain: number, frame: readonly [number, number, number, number]): void {
    const u = this.material.uniforms;
    u.uPlate.value = texture;
    u.uPlateGain.value = plateGain;
    u.uExposureGain.value = exposureGain;
    u.uFrame.value = frame;
  }

  dispose(): void {
    this.mesh.geometry.dispose();
    this.material.dispose();
  }
}
