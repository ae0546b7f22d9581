// raglines/inline: the package's API, with init() loading the SIMD build embedded in inline.js.
export * from "./raglines.js";
export { default } from "./raglines.js";
