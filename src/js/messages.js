// Requests and replies over postMessage, for the package's evaluation workers (workers.js and
// worker.js) and the viewer's input worker: each request gets an id and a promise, each reply
// settles one, and a worker answers its requests one at a time, in order.

/** The main thread's side: requests to one or more workers, and the promises pending on them. */
export class Requests {
  #pending = new Map();
  #nextId = 0;

  /** Posts `message` to `worker`; resolves to the reply's result, or rejects with its error. */
  send(worker, message, transfer = []) {
    const id = this.#nextId++;
    return new Promise((resolve, reject) => {
      this.#pending.set(id, { resolve, reject, worker });
      worker.postMessage({ ...message, id }, transfer);
    });
  }

  /** Rejects the requests pending on one worker with `error`. */
  failWorker(worker, error) {
    for (const [id, pending] of this.#pending) {
      if (pending.worker === worker) {
        this.#pending.delete(id);
        pending.reject(error);
      }
    }
  }

  /** Settles the request that a worker's reply `{ id, result, error }` answers. */
  settle({ id, result, error }) {
    const pending = this.#pending.get(id);
    if (!pending) return;
    this.#pending.delete(id);
    if (error !== undefined) pending.reject(new Error(error || "the worker failed without a message"));
    else pending.resolve(result);
  }

  /** Rejects every pending request with `error`. */
  fail(error) {
    for (const { reject } of this.#pending.values()) reject(error);
    this.#pending.clear();
  }
}

/**
 * The buffers a reply can transfer: those of the typed arrays in `result` and in the plain
 * objects it holds, when an array owns its whole buffer (never a view into the wasm memory).
 */
function transferable(result) {
  const buffers = [];
  const visit = (value, depth) => {
    if (ArrayBuffer.isView(value)) {
      if (value.byteLength === value.buffer.byteLength && !buffers.includes(value.buffer)) buffers.push(value.buffer);
    } else if (depth < 2 && value && Object.getPrototypeOf(value) === Object.prototype) {
      for (const v of Object.values(value)) visit(v, depth + 1);
    }
  };
  visit(result, 0);
  return buffers;
}

/**
 * The worker's side: answers each message `{ type, id, ... }` with `handlers[type](message)`
 * (which may return a promise), one at a time and in order, posting `{ id, result }` with its
 * typed arrays transferred, or `{ id, error }` with the error's message. `check(message)` runs
 * first and may throw.
 */
export function serve(handlers, check = () => {}) {
  let queue = Promise.resolve();
  self.onmessage = ({ data }) => {
    queue = queue.then(async () => {
      try {
        check(data);
        const handler = Object.hasOwn(handlers, data.type) ? handlers[data.type] : null;
        if (!handler) throw new Error(`unknown request "${data.type}"`);
        const result = await handler(data);
        self.postMessage({ id: data.id, result }, transferable(result));
      } catch (error) {
        self.postMessage({ id: data.id, error: String(error?.message ?? error) });
      }
    });
  };
}
