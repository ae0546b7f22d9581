// The package's entry in Node (its "node" export condition): raglines.js, with init() able to
// read the wasm file beside it, since Node's fetch does not read file: URLs.
import { readFile } from "node:fs/promises";
import { files } from "./loading.js";

files.read = (url) => readFile(url);

export * from "./raglines.js";
export { default } from "./raglines.js";
