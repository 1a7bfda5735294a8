// The controlled clock (docs/browser.md). X_ITE takes every time from Date.now() (its
// performance.now() calls only time its own statistics); both are replaced before X_ITE loads.
// The clock starts at a large epoch (2024-01-01T00:00:00Z; at 0 the examine viewer runs its own
// timer), moves forward by 20 ms on every animation frame and by 1 µs on every call while the
// scene loads (a frozen clock hangs the load: X_ITE renders no frame until the time has
// advanced by more than 1/MaximumFrameRate), and only ever forward. For a frame, the driver sets
// it to the wanted scene time and freezes it there, so the frame shows exactly that time.
(function () {
  "use strict";
  const realNow = performance.now.bind(performance);
  const realRAF = window.requestAnimationFrame.bind(window);
  const epoch = Date.UTC(2024, 0, 1);
  let now = epoch;
  let frozen = false;
  let lastFrame = -1;
  Date.now = function () {
    if (!frozen) now += 0.001;
    return now;
  };
  performance.now = function () {
    return Date.now() - epoch;
  };
  window.requestAnimationFrame = function (callback) {
    return realRAF(function (t) {
      if (t !== lastFrame) {
        lastFrame = t;
        if (!frozen) now += 20;
      }
      callback(now - epoch);
    });
  };
  window.wrlcClock = {
    epoch: epoch / 1000,
    realNow: realNow,
    now: function () { return now / 1000; },
    /** Sets the clock to `seconds` (scene time) and freezes it. Never goes back. */
    freezeAt: function (seconds) {
      const ms = seconds * 1000;
      if (!(ms >= now)) throw new Error("clock would go back: " + seconds + " < " + now / 1000);
      now = ms;
      frozen = true;
    },
    run: function () { frozen = false; },
  };
})();
