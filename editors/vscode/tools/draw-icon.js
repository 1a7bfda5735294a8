// Draws the extension's icon, images/icon.png: a wireframe cube on a rounded dark square,
// 128 × 128 as the Marketplace asks. `node tools/draw-icon.js` writes the file again; the
// PNG is committed, so packaging does not run this.
'use strict';

const fs = require('fs');
const path = require('path');
const zlib = require('zlib');

const SIZE = 128;
const BACKGROUND_TOP = [24, 46, 82];
const BACKGROUND_BOTTOM = [12, 22, 44];
const FRONT_EDGE = [120, 220, 255];
const BACK_EDGE = [70, 120, 170];
const CORNER_RADIUS = 22;

const pixels = new Float64Array(SIZE * SIZE * 4);

/** Blends `color` over pixel (x, y) with coverage `alpha` (0..1). */
function blend(x, y, color, alpha) {
  if (x < 0 || y < 0 || x >= SIZE || y >= SIZE || alpha <= 0) return;
  const i = (y * SIZE + x) * 4;
  // Straight (not premultiplied) alpha, as PNG stores it; alpha kept as 0..1 here.
  const a = Math.min(1, alpha);
  const below = pixels[i + 3] * (1 - a);
  const total = a + below;
  for (let c = 0; c < 3; c++) pixels[i + c] = (color[c] * a + pixels[i + c] * below) / total;
  pixels[i + 3] = total;
}

/** Coverage of a shape given the signed distance of the pixel centre to its edge. */
const coverage = (distance) => Math.max(0, Math.min(1, 0.5 - distance));

// The background: a vertical gradient in a square with rounded corners.
for (let y = 0; y < SIZE; y++) {
  for (let x = 0; x < SIZE; x++) {
    const half = SIZE / 2;
    const qx = Math.abs(x + 0.5 - half) - (half - CORNER_RADIUS);
    const qy = Math.abs(y + 0.5 - half) - (half - CORNER_RADIUS);
    const outside = Math.hypot(Math.max(qx, 0), Math.max(qy, 0)) + Math.min(Math.max(qx, qy), 0) - CORNER_RADIUS;
    const t = y / (SIZE - 1);
    const color = BACKGROUND_TOP.map((c, k) => c + (BACKGROUND_BOTTOM[k] - c) * t);
    blend(x, y, color, coverage(outside));
  }
}

/** An anti-aliased segment of the given width. */
function line([x0, y0], [x1, y1], width, color, alpha = 1) {
  const [dx, dy] = [x1 - x0, y1 - y0];
  const length2 = dx * dx + dy * dy;
  const pad = Math.ceil(width) + 1;
  for (let y = Math.floor(Math.min(y0, y1)) - pad; y <= Math.ceil(Math.max(y0, y1)) + pad; y++) {
    for (let x = Math.floor(Math.min(x0, x1)) - pad; x <= Math.ceil(Math.max(x0, x1)) + pad; x++) {
      const [px, py] = [x + 0.5, y + 0.5];
      const t = Math.max(0, Math.min(1, ((px - x0) * dx + (py - y0) * dy) / length2));
      const distance = Math.hypot(px - (x0 + t * dx), py - (y0 + t * dy)) - width / 2;
      blend(x, y, color, coverage(distance) * alpha);
    }
  }
}

function dot([cx, cy], radius, color) {
  for (let y = Math.floor(cy - radius) - 1; y <= Math.ceil(cy + radius) + 1; y++) {
    for (let x = Math.floor(cx - radius) - 1; x <= Math.ceil(cx + radius) + 1; x++) {
      blend(x, y, color, coverage(Math.hypot(x + 0.5 - cx, y + 0.5 - cy) - radius));
    }
  }
}

// The cube's corners, turned 35° about the vertical and tipped 25° towards the viewer, then
// projected orthographically (y down on the image).
const [azimuth, elevation] = [(35 * Math.PI) / 180, (25 * Math.PI) / 180];
const scale = 34;
const corners = [];
for (const x of [-1, 1]) for (const y of [-1, 1]) for (const z of [-1, 1]) corners.push([x, y, z]);
const projected = corners.map(([x, y, z]) => {
  const [rx, rz] = [x * Math.cos(azimuth) - z * Math.sin(azimuth), x * Math.sin(azimuth) + z * Math.cos(azimuth)];
  const [ry, depth] = [y * Math.cos(elevation) - rz * Math.sin(elevation), y * Math.sin(elevation) + rz * Math.cos(elevation)];
  return { at: [SIZE / 2 + rx * scale, SIZE / 2 + 2 - ry * scale], depth };
});
// Edges join corners that differ in one coordinate; the edges at the farthest corner are hidden
// ones, drawn dimmer and thinner underneath.
const edges = [];
for (let a = 0; a < 8; a++) for (let b = a + 1; b < 8; b++) {
  if (corners[a].filter((v, k) => v !== corners[b][k]).length === 1) edges.push([a, b]);
}
const farthest = projected.reduce((best, p, i) => (p.depth > projected[best].depth ? i : best), 0);
const hidden = ([a, b]) => a === farthest || b === farthest;
for (const e of edges.filter(hidden)) line(projected[e[0]].at, projected[e[1]].at, 2.2, BACK_EDGE, 0.8);
for (const e of edges.filter((e) => !hidden(e))) line(projected[e[0]].at, projected[e[1]].at, 4, FRONT_EDGE);
projected.forEach((p, i) => i !== farthest && dot(p.at, 5, [235, 250, 255]));

// ---- PNG: RGBA, 8 bits per channel, one filter byte (none) per row ----------------------------
const CRC_TABLE = Array.from({ length: 256 }, (_, n) => {
  let c = n;
  for (let k = 0; k < 8; k++) c = c & 1 ? 0xedb88320 ^ (c >>> 1) : c >>> 1;
  return c >>> 0;
});
function crc32(bytes) {
  let c = 0xffffffff;
  for (const b of bytes) c = CRC_TABLE[(c ^ b) & 0xff] ^ (c >>> 8);
  return (c ^ 0xffffffff) >>> 0;
}
function chunk(type, data) {
  const body = Buffer.concat([Buffer.from(type, 'ascii'), data]);
  const length = Buffer.alloc(4);
  length.writeUInt32BE(data.length);
  const crc = Buffer.alloc(4);
  crc.writeUInt32BE(crc32(body));
  return Buffer.concat([length, body, crc]);
}
const header = Buffer.alloc(13);
header.writeUInt32BE(SIZE, 0);
header.writeUInt32BE(SIZE, 4);
header.set([8, 6, 0, 0, 0], 8);
const raw = Buffer.alloc(SIZE * (SIZE * 4 + 1));
for (let y = 0; y < SIZE; y++) {
  for (let x = 0; x < SIZE * 4; x++) {
    const value = pixels[y * SIZE * 4 + x];
    raw[y * (SIZE * 4 + 1) + 1 + x] = Math.round(x % 4 === 3 ? value * 255 : value);
  }
}
const png = Buffer.concat([
  Buffer.from([0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a]),
  chunk('IHDR', header),
  chunk('IDAT', zlib.deflateSync(raw, { level: 9 })),
  chunk('IEND', Buffer.alloc(0)),
]);
const out = path.join(__dirname, '..', 'images', 'icon.png');
fs.writeFileSync(out, png);
console.log(`${out}: ${png.length} bytes`);
