// Pixel comparison of two frames of the same size.

import { PNG } from "pngjs";

/** Lossy threshold: a pixel "differs" when one of its colour channels differs by more than this
 * (of 255). The choice is measured and justified in docs/browser.md. */
export const LOSSY_THRESHOLD = 8;

/**
 * Compares two PNGs. A pixel's difference is the largest of its three channel differences.
 * Scene pixels are those where either frame is not the background colour (the most frequent
 * colour of frame `a`, when it covers at least a quarter of the frame; otherwise every pixel is a
 * scene pixel). Returns the counts and a diff image (PNG bytes): frame `a` dimmed to grey, pixels
 * that differ at all but within `threshold` in yellow, pixels beyond it in red.
 */
export function compare(pngA, pngB, threshold = LOSSY_THRESHOLD) {
  const a = PNG.sync.read(pngA);
  const b = PNG.sync.read(pngB);
  if (a.width !== b.width || a.height !== b.height) throw new Error(`sizes differ: ${a.width}x${a.height} and ${b.width}x${b.height}`);
  const n = a.width * a.height;
  const bg = background(a);
  const diff = new PNG({ width: a.width, height: a.height });
  let scene = 0;
  let changed = 0;
  let beyond = 0;
  let maxDiff = 0;
  const box = [a.width, a.height, -1, -1];
  for (let i = 0; i < n; i++) {
    const o = i * 4;
    const d = Math.max(Math.abs(a.data[o] - b.data[o]), Math.abs(a.data[o + 1] - b.data[o + 1]), Math.abs(a.data[o + 2] - b.data[o + 2]));
    const ca = (a.data[o] << 16) | (a.data[o + 1] << 8) | a.data[o + 2];
    const cb = (b.data[o] << 16) | (b.data[o + 1] << 8) | b.data[o + 2];
    if (bg === null || ca !== bg || cb !== bg) scene++;
    if (d > maxDiff) maxDiff = d;
    let c;
    if (d > threshold) {
      beyond++;
      changed++;
      c = [255, 0, 0];
    } else if (d > 0) {
      changed++;
      c = [255, 220, 0];
    } else {
      const g = Math.round((0.299 * a.data[o] + 0.587 * a.data[o + 1] + 0.114 * a.data[o + 2]) * 0.35);
      c = [g, g, g];
    }
    if (d > 0) {
      const x = i % a.width;
      const y = (i - x) / a.width;
      box[0] = Math.min(box[0], x);
      box[1] = Math.min(box[1], y);
      box[2] = Math.max(box[2], x);
      box[3] = Math.max(box[3], y);
    }
    diff.data[o] = c[0];
    diff.data[o + 1] = c[1];
    diff.data[o + 2] = c[2];
    diff.data[o + 3] = 255;
  }
  const shifted = beyondShifted(a, b, threshold) + beyondShifted(b, a, threshold);
  return {
    pixels: n,
    scenePixels: scene,
    changed,
    beyond,
    maxDiff,
    threshold,
    /** Fraction of the scene pixels within the threshold. */
    withinFraction: scene ? 1 - beyond / scene : 1,
    /** Pixels beyond the threshold also against every pixel within one pixel of them in the
     * other frame (either way round): silhouettes moved by at most a pixel do not count. */
    beyondShifted: shifted,
    withinShiftedFraction: scene ? Math.max(0, 1 - shifted / scene) : 1,
    changedBox: box[2] < 0 ? null : box,
    diffPng: PNG.sync.write(diff),
  };
}

/** The pixels of `a` whose colour is beyond `threshold` from every pixel of `b` within one
 * pixel (3x3 neighbourhood) of the same place. */
function beyondShifted(a, b, threshold) {
  const w = a.width;
  const h = a.height;
  let count = 0;
  for (let y = 0; y < h; y++)
    for (let x = 0; x < w; x++) {
      const o = (y * w + x) * 4;
      let ok = false;
      for (let dy = -1; dy <= 1 && !ok; dy++)
        for (let dx = -1; dx <= 1 && !ok; dx++) {
          const xx = x + dx;
          const yy = y + dy;
          if (xx < 0 || yy < 0 || xx >= w || yy >= h) continue;
          const q = (yy * w + xx) * 4;
          ok = Math.abs(a.data[o] - b.data[q]) <= threshold && Math.abs(a.data[o + 1] - b.data[q + 1]) <= threshold && Math.abs(a.data[o + 2] - b.data[q + 2]) <= threshold;
        }
      if (!ok) count++;
    }
  return count;
}

function background(img) {
  const counts = new Map();
  for (let o = 0; o < img.data.length; o += 4) {
    const c = (img.data[o] << 16) | (img.data[o + 1] << 8) | img.data[o + 2];
    counts.set(c, (counts.get(c) ?? 0) + 1);
  }
  let best = null;
  let bestCount = 0;
  for (const [c, k] of counts) if (k > bestCount) [best, bestCount] = [c, k];
  return bestCount * 4 >= img.width * img.height ? best : null;
}

/** Puts two frames and their diff image side by side (a | b | diff) into one PNG. */
export function sideBySide(pngs) {
  const imgs = pngs.map((p) => PNG.sync.read(p));
  const w = imgs[0].width;
  const h = imgs[0].height;
  const gap = 4;
  const out = new PNG({ width: imgs.length * w + (imgs.length - 1) * gap, height: h });
  out.data.fill(255);
  imgs.forEach((img, k) => {
    for (let y = 0; y < h; y++) img.data.copy(out.data, (y * out.width + k * (w + gap)) * 4, y * w * 4, (y + 1) * w * 4);
  });
  return PNG.sync.write(out);
}
