// The package's entry for require() in Node. raglines is an ES module: Node 20.19, 22.12 and
// later load it here (require() returns its namespace: init is `.default`); older versions
// cannot, and are told what to write instead.
try {
  module.exports = require("./node.js");
} catch (error) {
  if (error?.code !== "ERR_REQUIRE_ESM") throw error;
  throw new Error(
    "raglines is an ES module, and this Node cannot require() one (Node 20.19, 22.12 and later can). " +
      'Use import: `const { default: init, Surface } = await import("raglines"); await init();`',
    { cause: error },
  );
}
