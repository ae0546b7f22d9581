// raglines/three.js: a raglines grid as a three.js BufferGeometry (three is an optional peer
// dependency: only this file imports it).
//
//   const geometry = surfaceGeometry(surface, 128, 128);
//   scene.add(new THREE.Mesh(geometry, new THREE.MeshStandardMaterial()));
//   surface.sigma = 0.02;
//   surfaceGeometry(surface, 128, 128, geometry); // the same arrays, filled again
import { BufferAttribute, BufferGeometry } from "three";

/** The geometry's attribute `name` if it holds `length` floats, else null. */
function reusable(geometry, name, length) {
  const attribute = geometry?.getAttribute(name);
  return attribute?.array instanceof Float32Array && attribute.array.length === length ? attribute : null;
}

/**
 * A Mesh from Surface.evaluateGrid or SurfaceWorkers (positions, normals, indices) as the
 * attributes `position` and `normal` and the index of `geometry` (a new BufferGeometry when
 * none is given). Attributes whose arrays are the mesh's are only marked for upload.
 */
export function meshGeometry(mesh, geometry = new BufferGeometry()) {
  for (const [name, array] of [["position", mesh.positions], ["normal", mesh.normals]]) {
    const attribute = geometry.getAttribute(name);
    if (attribute?.array === array) attribute.needsUpdate = true;
    else geometry.setAttribute(name, new BufferAttribute(array, 3));
  }
  if (geometry.getIndex()?.array !== mesh.indices) geometry.setIndex(new BufferAttribute(mesh.indices, 1));
  geometry.computeBoundingSphere();
  geometry.computeBoundingBox();
  return geometry;
}

/**
 * `surface.evaluateGrid(nu, nv)` as a BufferGeometry: `geometry`'s arrays are filled again
 * where their sizes fit (no new arrays while a slider moves), else replaced.
 */
export function surfaceGeometry(surface, nu, nv, geometry) {
  const length = 3 * nu * nv;
  const positions = reusable(geometry, "position", length);
  const normals = reusable(geometry, "normal", length);
  const reuse = positions && normals ? { positions: positions.array, normals: normals.array } : undefined;
  return meshGeometry(surface.evaluateGrid(nu, nv, reuse), geometry);
}
