// The one rule at the wasm boundary: every argument is read and checked here, in JavaScript,
// before any wasm frame runs. A getter, a Proxy trap or a detached buffer that throws while
// Rust reads an argument would unwind through wasm frames that never clean up (the shadow
// stack and RefCell borrows stay as they were), so the engine only ever sees plain copies:
// fresh typed arrays, arrays of primitives, objects of data properties.
//
// Each wasm-bindgen class is guarded in place (its prototype's methods, getters, setters and
// statics), so objects the glue makes itself get the same checks: the receiver's brand, a
// clear message after free(), an idempotent free(). If the instance stops anyway (a trap),
// a fresh one replaces it before the error is thrown, and objects of the old one are refused.

/** The intrinsic typed-array name of `value` ("Float64Array", ...), undefined for others. */
const typedArrayName = Object.getOwnPropertyDescriptor(
  Object.getPrototypeOf(Uint8Array.prototype), Symbol.toStringTag).get;
const TYPED = {
  Float64Array, Float32Array, Int8Array, Uint8Array, Uint8ClampedArray, Int16Array, Uint16Array,
  Int32Array, Uint32Array,
};
if (typeof Float16Array === "function") TYPED.Float16Array = Float16Array;

/** The most numbers a coordinate array may hold (2^24): 4 bytes of float32 output each. */
export const MAX_ARRAY_LENGTH = 1 << 24;
/** The most bytes a file may hold (256 MiB): what the readers can parse in wasm32 memory. */
export const MAX_FILE_BYTES = 1 << 28;
const MAX_DEPTH = 4;

function describe(value) {
  if (value === null) return "null";
  if (Array.isArray(value)) return "an array";
  const type = typeof value;
  if (type === "bigint") return "a BigInt";
  if (type === "object") return "an object";
  return `a ${type === "function" ? "function" : type}`;
}

function reason(error) {
  try {
    return String(error?.message ?? error);
  } catch {
    return "an error that cannot be printed";
  }
}

/** Reads `object[key]`, naming what threw. */
function read(object, key, name) {
  try {
    return object[key];
  } catch (error) {
    throw new Error(`${name}: reading it threw: ${reason(error)}`);
  }
}

function isArray(value, name) {
  try {
    return Array.isArray(value);
  } catch (error) {
    throw new Error(`${name}: ${reason(error)}`);
  }
}

/** A fresh typed array of the same kind, with the checks only a typed array needs. */
function copyTyped(value, kind, name, limit) {
  if (kind === "BigInt64Array" || kind === "BigUint64Array") {
    throw new Error(`${name}: ${kind} is not supported; use Float64Array or Float32Array`);
  }
  if (value.length > limit) {
    throw new Error(`${name}: ${value.length} elements; at most ${limit} are accepted`);
  }
  try {
    return new TYPED[kind](value);
  } catch {
    // Constructing from a typed array reads its internal slots only: this throws just for a
    // detached buffer.
    throw new Error(`${name}: the array's buffer is detached (transferred, perhaps to a worker)`);
  }
}

function copyArray(value, name, depth, limit) {
  const length = read(value, "length", `${name}.length`);
  if (!Number.isSafeInteger(length) || length < 0) {
    throw new Error(`${name}: its length ${String(length)} is not a whole number`);
  }
  if (length > limit) throw new Error(`${name}: ${length} elements; at most ${limit} are accepted`);
  const copy = new Array(length);
  for (let i = 0; i < length; i++) {
    let element;
    try {
      element = value[i];
    } catch (error) {
      throw new Error(`${name}: reading element ${i} threw: ${reason(error)}`);
    }
    copy[i] = plain(element, `${name}[${i}]`, depth + 1);
  }
  return copy;
}

function copyObject(value, name, depth) {
  let keys;
  try {
    keys = Object.keys(value);
  } catch (error) {
    throw new Error(`${name}: listing its keys threw: ${reason(error)}`);
  }
  const copy = {};
  for (const key of keys) copy[key] = plain(read(value, key, `${name}.${key}`), `${name}.${key}`, depth + 1);
  return copy;
}

/**
 * A copy of `value` that nothing can make throw: primitives as they are, typed arrays and
 * arrays copied, objects copied to their own enumerable data. `name` goes into messages.
 */
export function plain(value, name, depth = 0) {
  const type = typeof value;
  if (type === "bigint") throw new Error(`${name}: a BigInt; expected a number`);
  if (type === "symbol" || type === "function") throw new Error(`${name}: ${describe(value)} is not accepted here`);
  if (value === null || type !== "object") return value;
  if (depth > MAX_DEPTH) throw new Error(`${name}: nested too deeply`);
  const kind = typedArrayName.call(value);
  if (kind !== undefined) return copyTyped(value, kind, name, MAX_ARRAY_LENGTH);
  if (ArrayBuffer.isView(value)) throw new Error(`${name}: a DataView is not supported; use a typed array`);
  if (isArray(value, name)) return copyArray(value, name, depth, MAX_ARRAY_LENGTH);
  return copyObject(value, name, depth);
}

/** File contents: a fresh Uint8Array from a Uint8Array, another typed array or an ArrayBuffer. */
function bytes(value, name) {
  if (value === null || typeof value !== "object") return value;
  const kind = typedArrayName.call(value);
  if (kind !== undefined) {
    if (value.byteLength > MAX_FILE_BYTES) throw new Error(`${name}: ${value.byteLength} bytes; at most ${MAX_FILE_BYTES} are accepted`);
    const copy = copyTyped(value, kind, name, MAX_FILE_BYTES);
    return new Uint8Array(copy.buffer, copy.byteOffset, copy.byteLength);
  }
  try {
    // Throws unless `value` is an ArrayBuffer or SharedArrayBuffer that is still attached.
    const view = new Uint8Array(value);
    if (view.byteLength > MAX_FILE_BYTES) throw new RangeError();
    return new Uint8Array(view);
  } catch (error) {
    if (error instanceof RangeError) throw new Error(`${name}: more than ${MAX_FILE_BYTES} bytes; not accepted`);
  }
  return Object.create(null); // the engine names it: not a Uint8Array or an ArrayBuffer
}

/** What the engine calls on an array it refills: an own property of these names shadows it. */
const TYPED_ARRAY_MEMBERS = ["set", "length", "buffer", "byteOffset", "byteLength", "subarray"];

/** An earlier Mesh or GridRows handed back to be filled: its own Float32Arrays, checked. */
export function reuse(value, name) {
  if (value === undefined || value === null) return undefined;
  if (typeof value !== "object") throw new Error(`${name}: expected a mesh an evaluation returned, got ${describe(value)}`);
  const arrays = {};
  for (const key of ["positions", "normals"]) {
    const array = read(value, key, `${name}.${key}`);
    let genuine = false;
    try {
      genuine = typedArrayName.call(array) === "Float32Array" &&
        Object.getPrototypeOf(array) === Float32Array.prototype &&
        !TYPED_ARRAY_MEMBERS.some((member) => Object.hasOwn(array, member));
    } catch {
      genuine = false;
    }
    if (!genuine) {
      throw new Error(`${name}.${key}: not a plain Float32Array; expected a mesh an evaluation returned`);
    }
    arrays[key] = array;
  }
  return arrays;
}

/** Only the named fields of an object, each read once: the lines, or a MeshLines. */
const fields = (keys, prefix) => (value, name) => {
  if (value === null || typeof value !== "object") return plain(value, name);
  const copy = {};
  for (const key of keys) copy[key] = plain(read(value, key, prefix + key), prefix + key);
  return copy;
};

export const number = (value, name) => {
  if (typeof value === "number") return value;
  throw new Error(`${name}: ${value === undefined ? "missing" : describe(value)}; expected a number`);
};
const string = (optional) => (value, name) => {
  if (typeof value === "string" || (optional && value === undefined)) return value;
  throw new Error(`${name}: ${value === undefined ? "missing" : describe(value)}; expected a string`);
};

/** How each argument is read: `[name, reader]`, in order. */
const coordinates = (name) => [name, plain];
const numbers = (...names) => names.map((n) => [n, number]);
const options = (name = "options") => [name, plain];
/** The lines of a Surface or HeightField, read once: `{ p0, p1, uv0, uv1 }`. */
export const readLines = fields(["p0", "p1", "uv0", "uv1"], "");
const lines = ["lines", readLines];
const reused = ["reuse", reuse];
const smoothness = ["smoothness", plain];

const SETTERS = { sigma: number, stretch: number, tolerance: number };
export const ARGUMENTS = {
  Surface: {
    constructor: [lines, options()],
    evaluateAt: [coordinates("u"), coordinates("v")],
    evaluateGrid: [...numbers("nu", "nv"), reused],
    evaluateGridRows: [...numbers("nu", "nv", "rowStart", "rowEnd"), reused],
    distanceToPoints: [coordinates("positions"), coordinates("uv")],
    setSmoothness: [smoothness],
    exportGridTiles: numbers("nu", "nv", "rowStart", "rowEnd", "limitBytes"),
    exportLineTable: [],
  },
  HeightField: {
    constructor: [lines, options()],
    evaluateAt: [coordinates("x"), coordinates("y")],
    evaluateGrid: numbers("xmin", "xmax", "ymin", "ymax", "nx", "ny"),
    evaluateMesh: [...numbers("xmin", "xmax", "ymin", "ymax", "nx", "ny"), reused],
    evaluateMeshRows: [...numbers("xmin", "xmax", "ymin", "ymax", "nx", "ny", "rowStart", "rowEnd"), reused],
    setSmoothness: [smoothness],
  },
  InputMesh: {
    // Not made with new: a string here is the message that says what to call instead.
    constructor: "an InputMesh is made by InputMesh.read, InputMesh.fromHeights or InputMesh.fromHeightImage",
    read: [["bytes", bytes], ["fileName", string(true)]],
    fromHeights: [coordinates("heights"), ...numbers("nx", "ny"), options()],
    fromHeightImage: [["png", bytes], options()],
    coverage: [["lines", fields(["vertexUv", "topology"], "lines.")], ...numbers("nu", "nv")],
    lines: [options()],
  },
  depthLines: [coordinates("depth"), ...numbers("width", "height"), options()],
  gridIndices: [...numbers("nu", "nv"), ["topology", string(false)]],
  readDepthImage: [["png", bytes], options()],
};

function arguments_(label, spec, args) {
  if (args.length > spec.length) {
    throw new Error(`${label}: ${args.length} arguments; it takes at most ${spec.length}`);
  }
  return spec.map(([name, reader], i) => reader(args[i], name));
}

/** `table[key]` if the table has it itself (not `constructor` from Object.prototype, say). */
const own = (table, key) => (Object.hasOwn(table, key) ? table[key] : undefined);

/**
 * The guard of one glue module: `ready` says whether it was loaded, `restart` replaces a
 * stopped instance (wasm-bindgen's `__wbg_reset_state`), `alive` asks whether it answers.
 */
export function boundary({ ready, restart, alive }) {
  // wasm-bindgen stamps each object with the instance that made it (`__wbg_inst`).
  const state = { instance: 0, restarts: 0, lastFailure: null };

  const replace = (why) => {
    restart();
    state.instance++;
    state.restarts++;
    state.lastFailure = why;
  };

  /** Runs a wasm call; if the instance stopped in it, replaces the instance, then throws. */
  const enter = (label, call) => {
    if (!ready()) throw new Error(`${label}: the wasm module is not loaded; call init() (or initSync) first`);
    try {
      return call();
    } catch (error) {
      // A trap, a stack overflow or a JS allocation failure inside an import all stop the
      // instance; anything else the engine returned as an Error, with nothing lost.
      const stopped = error instanceof WebAssembly.RuntimeError || error instanceof RangeError || !alive();
      if (!stopped) throw error;
      const why = reason(error);
      replace(`${label}: ${why}`);
      throw new Error(`${label}: the wasm instance stopped (${why}); a fresh instance replaced it, and objects made before must be made again`, { cause: error });
    }
  };

  const check = (self, { Class, name }, label, { freeing = false } = {}) => {
    let branded = false;
    try {
      branded = self !== null && typeof self === "object" && Class.prototype.isPrototypeOf(self);
    } catch {
      branded = false;
    }
    const own = branded ? Object.getOwnPropertyDescriptor(self, "__wbg_ptr") : undefined;
    if (!own || typeof own.value !== "number") {
      throw new TypeError(`${label}: called on ${describe(self)} that is not a ${name}`);
    }
    if (own.value === 0) {
      if (freeing) return false;
      throw new Error(`${name}: used after free()`);
    }
    if (self.__wbg_inst !== undefined && self.__wbg_inst !== state.instance) {
      if (freeing) {
        self.__destroy_into_raw(); // its memory went with the old instance
        return false;
      }
      throw new Error(`${name}: made by a wasm instance that has since been replaced; make it again`);
    }
    return true;
  };

  const method = (kind, key, fn, spec) => {
    const label = `${kind.name}.${key}`;
    return function (...args) {
      check(this, kind, label);
      const clean = spec ? arguments_(label, spec, args) : args.map((a, i) => plain(a, `${label} argument ${i + 1}`));
      return enter(label, () => fn.apply(this, clean));
    };
  };

  /**
   * Guards the glue class `Class`, which the API calls `name`, in place, and returns the
   * constructor to export in its stead. The name is given, not read from the class, as
   * minifiers rename classes.
   */
  const guardClass = (Class, name) => {
    const kind = { Class, name };
    const spec = own(ARGUMENTS, name) ?? {};
    const proto = Class.prototype;
    for (const [key, desc] of Object.entries(Object.getOwnPropertyDescriptors(proto))) {
      if (key === "constructor" || key.startsWith("__")) continue;
      if (key === "free") {
        const free = desc.value;
        desc.value = function () {
          if (check(this, kind, `${name}.free`, { freeing: true })) enter(`${name}.free`, () => free.call(this));
        };
      } else if (typeof desc.value === "function") {
        desc.value = method(kind, key, desc.value, own(spec, key));
      } else {
        if (desc.get) desc.get = method(kind, key, desc.get, []);
        if (desc.set) desc.set = method(kind, key, desc.set, [[key, SETTERS[key] ?? plain]]);
      }
      Object.defineProperty(proto, key, desc);
    }
    if (Symbol.dispose && proto[Symbol.dispose]) proto[Symbol.dispose] = proto.free;
    for (const key of Object.getOwnPropertyNames(Class)) {
      const fn = Class[key];
      if (typeof fn !== "function" || key.startsWith("__") || !own(spec, key)) continue;
      const label = `${name}.${key}`;
      Class[key] = function (...args) {
        const clean = arguments_(label, own(spec, key), args);
        return enter(label, () => fn.apply(Class, clean));
      };
    }
    const label = `new ${name}`;
    return new Proxy(Class, {
      construct(target, args, newTarget) {
        const made = own(spec, "constructor") ?? [];
        if (typeof made === "string") throw new TypeError(`${label}: ${made}`);
        const clean = arguments_(label, made, args);
        return enter(label, () => Reflect.construct(target, clean, newTarget));
      },
    });
  };

  /** Guards a glue function. */
  const guardFunction = (fn, name) => {
    const spec = own(ARGUMENTS, name) ?? [];
    return function (...args) {
      const clean = arguments_(name, spec, args);
      return enter(name, () => fn(...clean));
    };
  };

  return { state, alive, replace, guardClass, guardFunction };
}
