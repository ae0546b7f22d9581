// How init() turns what it is given into a compiled WebAssembly.Module, with errors that name
// the URL and say what came back; and the module it compiled, which SurfaceWorkers hands to
// its workers instead of fetching the file again. Internal: not in the package's exports.

/** Set by node.js (the package's "node" export condition): reads a file: URL's bytes. */
export const files = { read: null };

/** The module the running instance was made from (set by init() and initSync()). */
export const compiled = { module: null };

const WASM_MAGIC = [0, 97, 115, 109];

/** Whether `value` is a Response of this realm. */
function isResponse(value) {
  return typeof Response === "function" && value instanceof Response;
}

function isBytes(value) {
  return value instanceof ArrayBuffer || ArrayBuffer.isView(value);
}

/** Why bytes are not a wasm module, in words: a dev server's HTML page, say. */
function notWasm(bytes, where) {
  const view = new Uint8Array(bytes.buffer ?? bytes, bytes.byteOffset ?? 0, Math.min(bytes.byteLength, 16));
  if (WASM_MAGIC.every((b, k) => view[k] === b)) return null;
  const start = String.fromCharCode(...view).replace(/[^\x20-\x7e]/g, "?");
  return `${where} is not a wasm file (it starts with "${start}"): the file was not served, ` +
    "or a page came back in its place; copy the package's .wasm files beside the bundle, " +
    "or pass init({ module_or_path }) the file's URL or bytes";
}

async function compileBytes(bytes, where) {
  const problem = notWasm(bytes, where);
  if (problem) throw new Error(`init: ${problem}`);
  return WebAssembly.compile(bytes);
}

async function compileResponse(response, where) {
  if (!response.ok) throw new Error(`init: fetching ${where} gave HTTP ${response.status} ${response.statusText}`.trim());
  // Streaming needs the wasm MIME type, which not every static host sends.
  if (response.headers.get("Content-Type")?.startsWith("application/wasm")) {
    return WebAssembly.compileStreaming(response);
  }
  return compileBytes(new Uint8Array(await response.arrayBuffer()), where);
}

async function compileUrl(url) {
  if (url.protocol === "file:") {
    // Node without the "node" entry (a test runner that resolves browser conditions, say):
    // its built-in fs, reached without an import a bundler would follow.
    const fs = files.read ? null : globalThis.process?.getBuiltinModule?.("node:fs/promises");
    if (fs) return compileBytes(await fs.readFile(url), url.href);
    if (!files.read) {
      throw new Error(`init: cannot fetch ${url.href} here; in Node, import "raglines" (its "node" ` +
        "entry reads the file), or pass init({ module_or_path }) the file's bytes");
    }
    return compileBytes(await files.read(url), url.href);
  }
  let response;
  try {
    response = await fetch(url);
  } catch (error) {
    throw new Error(`init: could not fetch ${url.href}: ${error?.message ?? error}`, { cause: error });
  }
  return compileResponse(response, url.href);
}

/**
 * A compiled module from a WebAssembly.Module, bytes, a Response, a URL or a string (resolved
 * against the page), or a promise of one of these.
 */
export async function compile(source) {
  source = await source;
  if (source instanceof WebAssembly.Module) return source;
  if (isBytes(source)) return compileBytes(source, "module_or_path");
  if (isResponse(source)) return compileResponse(source, source.url || "the Response");
  if (typeof Request === "function" && source instanceof Request) return compileUrl(new URL(source.url));
  if (source instanceof URL || typeof source === "string") {
    // A string is a URL: against the page in a browser, the working directory in Node.
    const cwd = globalThis.process?.cwd?.();
    const base = globalThis.location?.href ?? (cwd ? `file://${cwd.replace(/\\/g, "/").replace(/^\/?/, "/")}/` : import.meta.url);
    let url;
    try {
      url = new URL(source, base);
    } catch {
      throw new Error(`init: module_or_path: ${JSON.stringify(String(source))} is not a URL`);
    }
    return compileUrl(url);
  }
  throw new Error("init: module_or_path: expected a URL, a string, a Response, bytes or a " +
    `WebAssembly.Module, got ${source === null ? "null" : typeof source}`);
}
