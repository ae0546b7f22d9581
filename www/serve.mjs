// A small static file server for the demo and the browser tests: 127.0.0.1 only, no
// dependencies. `node www/serve.mjs [port]` serves www/ at / and the built package at /pkg/.
import { createServer } from "node:http";
import { readFile, stat } from "node:fs/promises";
import { extname, join, normalize, resolve, sep } from "node:path";
import { fileURLToPath } from "node:url";

const TYPES = {
  ".html": "text/html; charset=utf-8",
  ".js": "text/javascript; charset=utf-8",
  ".mjs": "text/javascript; charset=utf-8",
  ".css": "text/css; charset=utf-8",
  ".json": "application/json",
  ".wasm": "application/wasm",
  ".png": "image/png",
  ".svg": "image/svg+xml",
  ".ts": "text/plain; charset=utf-8",
};

/**
 * Serves `mounts` (URL prefix -> folder, longest prefix first) on 127.0.0.1:`port` (0 picks a
 * free port). Resolves to the server and its address.
 */
export async function serve(mounts, port = 0) {
  const entries = Object.entries(mounts).sort((a, b) => b[0].length - a[0].length);
  const server = createServer(async (request, response) => {
    const path = decodeURIComponent(new URL(request.url, "http://localhost").pathname);
    const mount = entries.find(([prefix]) => path.startsWith(prefix));
    if (!mount) return send(response, 404, "not found");
    const root = resolve(mount[1]);
    let file = normalize(join(root, path.slice(mount[0].length)));
    if (file !== root && !file.startsWith(root + sep)) return send(response, 403, "forbidden");
    try {
      if ((await stat(file)).isDirectory()) file = join(file, "index.html");
      const body = await readFile(file);
      response.writeHead(200, {
        "content-type": TYPES[extname(file)] ?? "application/octet-stream",
        "cache-control": "no-store",
      });
      response.end(body);
    } catch {
      send(response, 404, `not found: ${path}`);
    }
  });
  await new Promise((done, fail) => server.once("error", fail).listen(port, "127.0.0.1", done));
  return { server, url: `http://127.0.0.1:${server.address().port}/` };
}

function send(response, status, text) {
  response.writeHead(status, { "content-type": "text/plain; charset=utf-8" });
  response.end(text);
}

const top = resolve(fileURLToPath(new URL("..", import.meta.url)));

/** What the demo serves: the page, the built package and the paper's data sets. */
export const demoMounts = {
  "/": join(top, "www"),
  "/pkg/": join(top, "pkg"),
  "/fixtures/": join(top, "tests", "fixtures"),
};

if (process.argv[1] && resolve(process.argv[1]) === fileURLToPath(import.meta.url)) {
  const port = Number(process.argv[2] ?? 8000);
  const { url } = await serve(demoMounts, port).catch((error) => {
    console.error(`could not listen on 127.0.0.1:${port}: ${error.message} (try make demo PORT=...)`);
    process.exit(1);
  });
  console.log(`raglines demo: open ${url}  (Ctrl-C stops)`);
}
