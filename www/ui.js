// Small helpers for the modules that write the page.

export const $ = (id) => document.getElementById(id);

/** `x` at `digits` significant digits, without trailing zeros: for the panel and the link. */
export const fmt = (x, digits = 4) => String(Number(x.toPrecision(digits)));
