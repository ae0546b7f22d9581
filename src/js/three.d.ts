// raglines/three.js: a grid as a three.js BufferGeometry (needs three's types, @types/three).
import type { BufferGeometry } from "three";
import type { Mesh, Surface } from "./raglines.js";

/** A Mesh (from Surface.evaluateGrid or SurfaceWorkers) as `geometry`'s position, normal and
 * index (a new BufferGeometry when none is given). */
export function meshGeometry(mesh: Mesh): BufferGeometry;
export function meshGeometry<G extends BufferGeometry>(mesh: Mesh, geometry: G): G;
/** `surface.evaluateGrid(nu, nv)` into `geometry`, its arrays filled again where they fit. */
export function surfaceGeometry(surface: Surface, nu: number, nv: number): BufferGeometry;
export function surfaceGeometry<G extends BufferGeometry>(surface: Surface, nu: number, nv: number, geometry: G): G;
