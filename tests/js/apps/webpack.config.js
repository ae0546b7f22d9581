// The smallest webpack 5 config: an entry, an output and a mode; nothing for raglines.
import { fileURLToPath } from "node:url";

export default {
  entry: "./app.js",
  output: { path: fileURLToPath(new URL("./dist", import.meta.url)) },
  mode: "production",
};
