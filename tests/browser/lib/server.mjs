// A static file server on 127.0.0.1 for the X_ITE tests: the page and its clock, X_ITE's dist folder, and the
// scene folders the caller mounts. Missing images can be answered with a generated texture
// (see fakeTexture), so that texture coordinates show in the frames although the corpus ships
// no textures; every other missing file is a 404.

import http from "node:http";
import fs from "node:fs";
import path from "node:path";
import zlib from "node:zlib";
import { fileURLToPath } from "node:url";
import { PNG } from "pngjs";

const here = path.dirname(fileURLToPath(import.meta.url));
export const browserDir = path.resolve(here, "..");
const xiteDist = path.join(browserDir, "node_modules/x_ite/dist");

const types = {
  ".html": "text/html; charset=utf-8",
  ".js": "text/javascript; charset=utf-8",
  ".mjs": "text/javascript; charset=utf-8",
  ".css": "text/css",
  ".wasm": "application/wasm",
  ".wrl": "model/vrml",
  ".wrz": "model/vrml",
  ".gz": "model/vrml",
  ".x3dv": "model/x3d+vrml",
  ".png": "image/png",
  ".jpg": "image/jpeg",
  ".jpeg": "image/jpeg",
  ".gif": "image/gif",
  ".json": "application/json",
};
const imageExt = new Set([".png", ".jpg", ".jpeg", ".gif", ".bmp", ".tif", ".tiff", ".rgb"]);

function fnv1a(s) {
  let h = 0x811c9dc5;
  for (let i = 0; i < s.length; i++) h = Math.imul(h ^ s.charCodeAt(i), 0x01000193) >>> 0;
  return h;
}

const fakeCache = new Map();
/** A 64x64 checkerboard (8x8 squares) whose two colours come from a hash of the image's file
 * name, so different textures look different and texture coordinates are visible. */
export function fakeTexture(name) {
  const key = path.basename(name).toLowerCase();
  if (fakeCache.has(key)) return fakeCache.get(key);
  const h = fnv1a(key);
  const a = [64 + (h & 0x7f), 64 + ((h >>> 7) & 0x7f), 64 + ((h >>> 14) & 0x7f)];
  const b = a.map((v) => 255 - v);
  const png = new PNG({ width: 64, height: 64 });
  for (let y = 0; y < 64; y++)
    for (let x = 0; x < 64; x++) {
      const c = ((x >> 3) + (y >> 3)) & 1 ? a : b;
      const o = (y * 64 + x) * 4;
      png.data[o] = c[0];
      png.data[o + 1] = c[1];
      png.data[o + 2] = c[2];
      png.data[o + 3] = 255;
    }
  const bytes = PNG.sync.write(png);
  fakeCache.set(key, bytes);
  return bytes;
}

/**
 * Starts the server. `mounts` maps a URL prefix ("a", "b", ...) to a folder: `/m/<prefix>/<rel>`
 * serves `<folder>/<rel>`. Returns { url, mount(folder) -> prefix URL, close(), log }.
 */
export async function startServer({ fakeTextures = true } = {}) {
  const mounts = new Map();
  const log = [];
  const server = http.createServer((req, res) => {
    const u = new URL(req.url, "http://127.0.0.1");
    let file = null;
    let p = decodeURIComponent(u.pathname);
    if (p === "/" || p === "/page.html") file = path.join(browserDir, "page.html");
    else if (p === "/clock.js") file = path.join(browserDir, "clock.js");
    else if (p.startsWith("/x_ite/")) file = path.join(xiteDist, path.normalize(p.slice(7)));
    else if (p.startsWith("/m/")) {
      const rest = p.slice(3);
      const slash = rest.indexOf("/");
      const root = mounts.get(rest.slice(0, slash));
      if (root) file = path.join(root, path.normalize(rest.slice(slash + 1)));
    }
    let status = 200;
    let body = null;
    let type = "application/octet-stream";
    if (file && fs.existsSync(file) && fs.statSync(file).isFile()) {
      body = fs.readFileSync(file);
      type = types[path.extname(file).toLowerCase()] ?? type;
    } else if (fakeTextures && p.startsWith("/m/") && imageExt.has(path.extname(p).toLowerCase())) {
      body = fakeTexture(p);
      type = "image/png";
      status = 200;
    } else {
      status = 404;
      body = Buffer.from("not found\n");
      type = "text/plain";
    }
    log.push({ path: p, status });
    // X_ITE itself may be cached (Chromium then keeps its compiled code between pages); scenes not.
    const cache = p.startsWith("/x_ite/") && status === 200 ? "public, max-age=86400, immutable" : "no-store";
    res.writeHead(status, { "content-type": type, "content-length": body.length, "cache-control": cache });
    res.end(req.method === "HEAD" ? undefined : body);
  });
  await new Promise((resolve) => server.listen(0, "127.0.0.1", resolve));
  const url = `http://127.0.0.1:${server.address().port}`;
  let next = 0;
  return {
    url,
    log,
    /** Mounts a folder and returns the URL of the folder (ending in /). */
    mount(folder) {
      const key = (next++).toString(36);
      mounts.set(key, path.resolve(folder));
      return `${url}/m/${key}/`;
    },
    /** The URL of a file, mounting its folder. */
    fileURL(file) {
      return this.mount(path.dirname(file)) + encodeURIComponent(path.basename(file));
    },
    close: () => new Promise((resolve) => server.close(resolve)),
  };
}

export function gzipSize(bytes) {
  return zlib.gzipSync(bytes, { level: 9 }).length;
}
