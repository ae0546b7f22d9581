// Where the bytes of a wasm build go: code size per crate and per raglines layer, from the
// release build's name section (before wasm-opt, which drops it; wasm-opt shrinks every part
// alike to within a few percent). `node benches/sizes.mjs [file.wasm]`; prints a Markdown table.
import { readFileSync } from "node:fs";

const file = process.argv[2] ?? "target/releases/relaxed.wasm";
const bytes = readFileSync(file);
let at = 8;

function leb() {
  let result = 0, shift = 0, byte;
  do {
    byte = bytes[at++];
    result += (byte & 0x7f) * 2 ** shift;
    shift += 7;
  } while (byte & 0x80);
  return result;
}

const bodies = [];
const names = new Map();
let imported = 0;
while (at < bytes.length) {
  const id = bytes[at++];
  const size = leb();
  const end = at + size;
  if (id === 2) {
    // Imports: functions among them take the first indices.
    for (let n = leb(); n > 0; n--) {
      at += leb(); // module
      at += leb(); // name
      const kind = bytes[at++];
      if (kind === 0) { leb(); imported++; }
      else if (kind === 1) { at++; const flags = leb(); leb(); if (flags & 1) leb(); }
      else if (kind === 2) { const flags = leb(); leb(); if (flags & 1) leb(); }
      else if (kind === 3) at += 2;
      else if (kind === 4) { at++; leb(); }
    }
  } else if (id === 10) {
    for (let n = leb(); n > 0; n--) {
      const length = leb();
      bodies.push(length);
      at += length;
    }
  } else if (id === 0) {
    const nameLength = leb();
    const name = bytes.toString("utf8", at, at + nameLength);
    at += nameLength;
    if (name === "name") {
      while (at < end) {
        const sub = bytes[at++];
        const subSize = leb();
        const subEnd = at + subSize;
        if (sub === 1) {
          for (let n = leb(); n > 0; n--) {
            const index = leb();
            const length = leb();
            names.set(index, bytes.toString("utf8", at, at + length));
            at += length;
          }
        }
        at = subEnd;
      }
    }
  }
  at = end;
}

/** The path of a legacy-mangled Rust symbol (`_ZN8raglines4eval...E`), or the name itself. */
function path(symbol) {
  const match = /^_ZN(.*)E$/.exec(symbol);
  if (!match) return [symbol];
  const parts = [];
  let rest = match[1];
  while (rest.length > 0 && /^\d/.test(rest)) {
    const [digits] = /^\d+/.exec(rest);
    parts.push(rest.slice(digits.length, digits.length + Number(digits)));
    rest = rest.slice(digits.length + Number(digits));
  }
  const decode = (p) => p.replace(/^_\$/, "$").replace(/\$LT\$/g, "<").replace(/\$GT\$/g, ">").replace(/\$RF\$/g, "&")
    .replace(/\$BP\$/g, "*").replace(/\$C\$/g, ",").replace(/\$u20\$/g, " ").replace(/\$u[0-9a-f]+\$/g, "").replace(/\.\./g, "::");
  return parts.map(decode);
}

function v0Crate(symbol) {
  const match = /C[sr][0-9A-Za-z]*_(\d+)/.exec(symbol);
  const start = match.index + match[0].length;
  return symbol.slice(start, start + Number(match[1])).replace(/^_+rustc$/, "std");
}

/** The group a function is counted in: the crate, and for raglines its layer and module. */
function group(symbol) {
  if (/^(__wbindgen|__externref|__wbg)|_[0-9a-f]{16}$/.test(symbol)) return "(bindings' exports and shims)";
  // v0 mangling (`_RNv...`): the first crate named in it.
  if (symbol.startsWith("_R")) return /C[sr][0-9A-Za-z]*_(\d+)/.test(symbol) ? v0Crate(symbol) : "(other)";
  const parts = path(symbol);
  // `<raglines::eval::X as core::Trait>::f` counts as raglines::eval.
  const impl = parts[0].startsWith("<") ? /^[<&*\[ ]*(?:mut |const )?([a-z_0-9]+)(?:::([a-z_0-9]+))?(?:::([a-z_0-9]+))?/.exec(parts[0]) : null;
  const crate = impl ? impl[1] : parts[0];
  if (crate === "raglines") {
    const [layer, module] = impl ? [impl[2], impl[3]] : [parts[1], parts[2]];
    return `raglines::${layer}${layer === "input" && module ? `::${module}` : ""}`;
  }
  return /^[a-z_0-9]+$/.test(crate) ? crate : "(other)";
}

const totals = new Map();

bodies.forEach((length, k) => {
  const key = group(names.get(imported + k) ?? "(unnamed)");
  totals.set(key, (totals.get(key) ?? 0) + length);
});
const code = bodies.reduce((a, b) => a + b, 0);
console.log(`${file}: ${bytes.length.toLocaleString("en")} bytes, code ${code.toLocaleString("en")} in ${bodies.length} functions\n`);
console.log("| part | code bytes | share |\n|---|---|---|");
for (const [key, size] of [...totals].sort((a, b) => b[1] - a[1]).filter(([, size]) => size >= 5000)) {
  console.log(`| ${key} | ${size.toLocaleString("en")} | ${((100 * size) / code).toFixed(1)}% |`);
}
