// What the preview test (preview.mjs) adds to `wrlc preview`'s page, before any of the page's
// own scripts run, after clock.js: the same TimeSensor registry and frame steps as page.html,
// so a frame of the preview shows the same scene time as a frame of the test page. The page
// itself is left as users get it: its X_ITE, its canvas, its reloads.
(function () {
  "use strict";
  /** Every TimeSensor X_ITE makes, in PROTO instances and Inlines too; the driver empties it
   * before the page loads the scene again. */
  window.wrlcTimeSensors = [];
  function register(X3D) {
    const proto = X3D.TimeSensor.prototype;
    const initialize = proto.initialize;
    proto.initialize = function () {
      wrlcTimeSensors.push(this);
      return initialize.apply(this, arguments);
    };
  }
  // X_ITE's script sets window.X3D; the page loads its scene right after that, so the registry
  // goes in when the name is set (TimeSensor is in X_ITE's core component).
  let x3d;
  Object.defineProperty(window, "X3D", {
    configurable: true,
    get: function () { return x3d; },
    set: function (value) {
      x3d = value;
      if (value && value.TimeSensor && !value.wrlcRegistered) {
        value.wrlcRegistered = true;
        register(value);
      }
    },
  });
  const browser = () => X3D.getBrowser(document.querySelector("x3d-canvas"));
  window.wrlcLoadCount = () => browser().getLoadingObjects().size;
  /** Renders one frame at scene time `seconds` (the clock frozen there). */
  window.wrlcFrameAt = async function (seconds) {
    wrlcClock.freezeAt(seconds);
    await browser().nextFrame();
  };
  window.wrlcNextFrames = async function (n) {
    for (let i = 0; i < n; i++) await browser().nextFrame();
  };
  /** As page.html: restarts every active TimeSensor at the current time. */
  window.wrlcRestartActiveSensors = function () {
    let n = 0;
    for (const node of wrlcTimeSensors) {
      if (!node._isActive.getValue()) continue;
      node.stop();
      node.do_start();
      n++;
    }
    return n;
  };
})();
