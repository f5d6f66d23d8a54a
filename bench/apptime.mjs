// The app's own CPU time a frame (`app_cpu_ms`, the frame's logic to the end of
// the scene's upload) on issue 29's map link while the finer levels compute,
// for `make bench` (needs dist/ from `make web`: the test hook). Chromium's V8
// first runs wasm on its baseline compiler and optimises a function once it
// is hot, on background threads that share these 2 cores with the worker and
// SwiftShader; so the same map is timed on a fresh load, again once the page
// has run (V8 keeps the optimised code for the same module), and on a fresh
// load with V8 told to optimise everything up front (a flag no user sets).
import { MAP_LINK, withPage } from '../tests/browser/common.mjs';

/// `app_cpu_ms` of each new frame: on the map from its 16x16 level to its
/// completion, or on any page for `ms`.
function collect(untilComplete, ms) {
  return new Promise((resolve) => {
    const out = [];
    let last = -1;
    const t0 = performance.now();
    const tick = () => {
      let s = {};
      try { s = JSON.parse(window.sleigh.test_state() || '{}'); } catch {}
      const done = untilComplete ? s.map?.complete : performance.now() - t0 > ms;
      if (s.frames !== last && s.app_cpu_ms !== undefined && (!untilComplete || s.map?.shown >= 16)) {
        out.push(s.app_cpu_ms);
        last = s.frames;
      }
      if (done) resolve(out); else requestAnimationFrame(tick);
    };
    requestAnimationFrame(tick);
  });
}

const quantile = (v, f) => [...v].sort((a, b) => a - b)[Math.floor((v.length - 1) * f)];
const line = (what, v, target = ' (target 4 ms)') => console.log(`apptime: ${what}: median ${quantile(v, 0.5).toFixed(2)} ms, q25 ${quantile(v, 0.25).toFixed(2)}, q75 ${quantile(v, 0.75).toFixed(2)}, ${v.length} frames${target}`);

async function map(page, base) {
  await page.goto(`${base}?${MAP_LINK}`);
  await page.waitForFunction(() => window.sleigh && JSON.parse(window.sleigh.test_state() || '{}').map, null, { timeout: 120_000 });
  return page.evaluate(`(${collect})(true, 0)`);
}

await withPage(async (page, base) => {
  line('the map on a fresh load', await map(page, base));
  await page.goto(`${base}?preset=fig-3.4.15`);
  await page.waitForFunction(() => window.sleigh && JSON.parse(window.sleigh.test_state() || '{}').frames > 5, null, { timeout: 120_000 });
  line('the default preset, the next 12 s', await page.evaluate(`(${collect})(false, 12000)`), '');
  line('the map again, V8 having optimised the hot code', await map(page, base));
});
await withPage(async (page, base) => {
  line('the map on a fresh load, everything optimised at load (--no-wasm-dynamic-tiering)', await map(page, base));
}, { args: ['--js-flags=--no-wasm-dynamic-tiering'] });
