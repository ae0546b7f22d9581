// raglines/element.js: importing it defines <raglines-surface> (needs the DOM library).
import type { LineArrays, Mesh } from "./raglines.js";
import type { SurfaceWorkers } from "./workers.js";

/** What `evaluated` events carry. */
export interface EvaluatedDetail {
  mesh: Mesh & { topology: string };
  sigma: number;
  stretch: number;
  lineCount: number;
  milliseconds: number;
}

/** The element's own events: `error` is a CustomEvent here, not the DOM's ErrorEvent. */
export interface RaglinesSurfaceEventMap {
  evaluated: CustomEvent<EvaluatedDetail>;
  error: CustomEvent<{ error: Error }>;
}

/**
 * `<raglines-surface>`: attributes `src` (a line JSON or CSV file, or an OBJ, PLY, OFF or
 * STL mesh), `sigma` (default 0.05), `stretch` (0.5), `resolution` (96 a side), `topology`
 * (overrides a line file's; a mesh's comes from its parametrization), `colour` ("#rrggbb" or "height"), `controls` (sliders),
 * `camera` ("yaw pitch zoom", degrees). Events `evaluated` and `error` (the last surface stays).
 */
export class RaglinesSurface extends HTMLElement {
  /** The worker pool the elements share, or null when none is connected. */
  static readonly pool: Promise<SurfaceWorkers> | null;
  /** The lines drawn; setting them replaces `src`'s. */
  get lines(): LineArrays | null;
  set lines(lines: LineArrays);
  /** The last surface evaluated, or null. */
  readonly surface: (Mesh & { topology: string }) | null;
  addEventListener<K extends keyof RaglinesSurfaceEventMap>(type: K, listener: (this: RaglinesSurface, event: RaglinesSurfaceEventMap[K]) => void, options?: boolean | AddEventListenerOptions): void;
  addEventListener<K extends keyof HTMLElementEventMap>(type: K, listener: (this: RaglinesSurface, event: HTMLElementEventMap[K]) => void, options?: boolean | AddEventListenerOptions): void;
  addEventListener(type: string, listener: EventListenerOrEventListenerObject, options?: boolean | AddEventListenerOptions): void;
  removeEventListener<K extends keyof RaglinesSurfaceEventMap>(type: K, listener: (this: RaglinesSurface, event: RaglinesSurfaceEventMap[K]) => void, options?: boolean | EventListenerOptions): void;
  removeEventListener<K extends keyof HTMLElementEventMap>(type: K, listener: (this: RaglinesSurface, event: HTMLElementEventMap[K]) => void, options?: boolean | EventListenerOptions): void;
  removeEventListener(type: string, listener: EventListenerOrEventListenerObject, options?: boolean | EventListenerOptions): void;
}

declare global {
  interface HTMLElementTagNameMap {
    "raglines-surface": RaglinesSurface;
  }
}
