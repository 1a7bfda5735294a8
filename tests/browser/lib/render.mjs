// Drives X_ITE in headless Chromium: loads a scene in the test page, waits until its loading has
// settled (Inlines and textures fetched or failed), renders it at given scene times with the
// controlled clock and returns the frames as PNG bytes.

import fs from "node:fs";
import os from "node:os";
import path from "node:path";
import puppeteer from "puppeteer-core";

export const WIDTH = 400;
export const HEIGHT = 300;
/** Scene time of the first frame: one hour after the clock's epoch (2024-01-01T00:00:00Z), far
 * beyond what any load moves the clock (20 ms a frame), so every frame time is ahead of it. */
export const FRAME_BASE = Date.UTC(2024, 0, 1) / 1000 + 3600;

export const CHROMIUM = process.env.WRLC_CHROMIUM || "/usr/bin/chromium";

export async function launch() {
  const userDataDir = fs.mkdtempSync(path.join(os.tmpdir(), "wrlc-chromium-"));
  const browser = await puppeteer.launch({
    executablePath: CHROMIUM,
    headless: true,
    protocolTimeout: 900000,
    userDataDir,
    defaultViewport: { width: WIDTH, height: HEIGHT, deviceScaleFactor: 1 },
    args: [
      "--headless",
      "--no-sandbox",
      "--use-gl=angle",
      "--use-angle=swiftshader",
      "--enable-unsafe-swiftshader",
      "--disable-background-networking",
      "--disable-component-update",
      "--disable-sync",
      "--no-first-run",
      "--disable-gpu-rasterization",
      "--force-device-scale-factor=1",
      "--hide-scrollbars",
      "--mute-audio",
      `--window-size=${WIDTH},${HEIGHT}`,
    ],
  });
  const close = async () => {
    await browser.close();
    fs.rmSync(userDataDir, { recursive: true, force: true });
  };
  return { browser, close };
}

const sleep = (ms) => new Promise((r) => setTimeout(r, ms));

/**
 * Loads `url` (a scene on the test server) in a fresh page of `browser` and renders a frame at
 * each of `times` (seconds after FRAME_BASE, increasing, each at least 0.05).
 * Options: `start`: DEF names of TimeSensors to start at FRAME_BASE (what a click would start);
 * `camera`: "fit" (point the viewpoint at the whole scene, for scenes without a Viewpoint, and
 * return that camera) or a camera returned before (the same view for another variant).
 * Returns { frames: [Buffer], console: [{type, text}], loadMs, camera, viewpoint, error }.
 */
export async function renderScene(browser, server, url, times, { start = [], camera = null, timeoutMs = 120000, timeScripts = false } = {}) {
  const page = await browser.newPage();
  const messages = [];
  page.on("console", (m) => messages.push({ type: m.type(), text: m.text() }));
  page.on("pageerror", (e) => messages.push({ type: "pageerror", text: String(e && e.message ? e.message : e) }));
  const result = { url, frames: [], console: messages, loadMs: null, camera: null, viewpoint: null, error: null, phases: {} };
  let t0 = Date.now();
  const phase = (name) => {
    result.phases[name] = Date.now() - t0;
    t0 = Date.now();
  };
  try {
    if (times.some((t, i) => !(t >= 0.05) || (i > 0 && !(t > times[i - 1])))) throw new Error(`frame times must increase from 0.05 on: ${times}`);
    await page.goto(`${server.url}/page.html`, { waitUntil: "load" });
    await page.waitForFunction(() => typeof window.wrlcLoad === "function");
    phase("page");
    if (timeScripts) await page.evaluate(() => wrlcTimeScripts());
    result.loadMs = await withTimeout(page.evaluate((u) => wrlcLoad(u), url), timeoutMs, "loading " + url);
    phase("load");
    await settle(page, server, timeoutMs);
    phase("settle");
    result.viewpoint = await page.evaluate(() => wrlcViewpoint());
    if (timeScripts) result.scriptTimes = await page.evaluate(() => wrlcScriptTimes);
    // The prelude frame at FRAME_BASE: from here on the clock moves only to the frame times.
    await page.evaluate((s) => wrlcFrameAt(s), FRAME_BASE);
    result.restartedSensors = await page.evaluate(() => wrlcRestartActiveSensors());
    if (camera) {
      const c = camera === "fit" ? await page.evaluate(() => wrlcCamera(null)) : camera;
      result.camera = await page.evaluate((c) => wrlcCamera(c), c);
    }
    if (start.length) await page.evaluate((names, s) => wrlcStart(names, s), start, FRAME_BASE);
    for (const t of times) {
      await page.evaluate((s) => wrlcFrameAt(s), FRAME_BASE + t);
      result.frames.push(await page.screenshot({ type: "png", clip: { x: 0, y: 0, width: WIDTH, height: HEIGHT } }));
    }
    phase("frames");
  } catch (e) {
    result.error = String(e && e.stack ? e.stack : e);
  } finally {
    await page.close();
  }
  return result;
}

/** Waits until X_ITE loads nothing more and the server has had no request for a while. */
async function settle(page, server, timeoutMs) {
  const start = Date.now();
  let quiet = 0;
  let requests = server.log.length;
  while (quiet < 4) {
    if (Date.now() - start > timeoutMs) throw new Error("the scene's loading did not settle");
    await sleep(100);
    const loading = await page.evaluate(() => wrlcLoadCount());
    const now = server.log.length;
    quiet = loading === 0 && now === requests ? quiet + 1 : 0;
    requests = now;
  }
  // A few more frames with the clock running, so that what the last loads changed is drawn.
  await page.evaluate(async () => {
    for (let i = 0; i < 3; i++) await wrlcBrowser.nextFrame();
  });
}

function withTimeout(promise, ms, what) {
  let timer;
  return Promise.race([
    promise.finally(() => clearTimeout(timer)),
    new Promise((_, reject) => (timer = setTimeout(() => reject(new Error(`timeout (${ms} ms) ${what}`)), ms))),
  ]);
}
