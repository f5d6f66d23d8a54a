// A parameter map in the real page (headless Chromium, WebGL2 through SwiftShader):
// a map link opens the map window and starts computing; the coarse 16×16 map shows
// first, then the 64×64 one (the times are printed: the benchmark figures for the
// page); a click on a cell loads that cell's sleigh.

import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFile, writeFile } from 'node:fs/promises';
import { gzipSync } from 'node:zlib';
import { join } from 'node:path';
import { MAP_LINK, SHOTS, state, withPage } from './common.mjs';

// The map's cells: its 16x16, 32x32 and 64x64 levels.
const CELLS = 16 * 16 + 32 * 32 + 64 * 64;

// In the page, at every animation frame, by the page's clock (performance.now()):
// the first frame whose state has the map (the window is drawn in it), the first
// with its 16x16 level, the first after a worker has loaded (with the cells then
// done) and the first with the map complete. It stops there.
function watchMap() {
  const seen = {};
  window.__picture = seen;
  const tick = () => {
    let s;
    try {
      s = window.sleigh && JSON.parse(window.sleigh.test_state() || '{}');
    } catch {
      // The app is not running yet.
    }
    const now = performance.now();
    if (s?.map && seen.window === undefined) seen.window = now;
    if (s?.map?.shown >= 16 && seen.coarse === undefined) seen.coarse = now;
    if (s?.map && s.workers_ready > 0 && seen.ready === undefined) seen.ready = { t: now, cells: Math.round(s.map.progress * CELLS) };
    if (s?.map?.complete) seen.done = now;
    else requestAnimationFrame(tick);
  };
  requestAnimationFrame(tick);
}

// The map's time from navigation to map.complete, its 16x16 level's from the
// window opening, and its digest: `workers=N` in the link, or the page's default.
async function timedMap(page, base, extra = '') {
  if (!page.__watched) {
    page.__watched = true;
    await page.addInitScript(`const CELLS = ${CELLS}; (${watchMap})()`);
  }
  const t0 = Date.now();
  await page.goto(`${base}?${MAP_LINK}${extra}`);
  await page.waitForFunction(() => window.sleigh && JSON.parse(window.sleigh.test_state() || '{}').map, null, { timeout: 120_000 });
  const opened = Date.now() - t0;
  const first = await state(page);
  const seen = () => JSON.parse(window.sleigh.test_state());
  await page.waitForFunction(`(${seen})().map?.shown >= 16`, null, { timeout: 120_000 });
  const coarse = Date.now() - t0;
  // The same by the page's clock, as an rAF loop in the page read it (the polls above
  // add two or three of the page's frames, each a round trip to a main thread
  // busy drawing).
  const picture = await page.evaluate(() => window.__picture.coarse - window.__picture.window);
  // The lab's CPU time in a frame while the finer levels compute: the
  // advance, the hints, and placing answers and handing out jobs (or, with
  // workers=0, the cells themselves), by the frame's own clock.
  // And the app's whole CPU time in a frame (its logic, the UI, egui's
  // tessellation and the scene's upload).
  const cpu = [];
  const app = [];
  for (let k = 0; k < 20; k++) {
    const s = await page.evaluate(`(${seen})()`);
    if (s.map.complete) break;
    cpu.push(s.frame_cpu_ms);
    app.push(s.app_cpu_ms);
    await page.waitForTimeout(150);
  }
  const median = (v) => (v.length ? v.sort((a, b) => a - b)[v.length >> 1] : NaN);
  const cpuMedian = median(cpu);
  const appMedian = median(app);
  await page.waitForFunction(`(${seen})().map?.complete`, null, { timeout: 240_000, polling: 200 });
  const fine = Date.now() - t0;
  const frames = await page.evaluate(() => window.__picture);
  // When the first worker has loaded, from navigation, by the page's frames.
  const ready = frames.ready ? Math.round(frames.ready.t) : null;
  const s = await state(page);
  // Between the window and the last level: the page's frames a second and
  // the workers' seconds inside their jobs.
  const secs = (fine - opened) / 1000;
  const fps = (s.frames - first.frames) / secs;
  const busySecs = (s.workers_busy_ms - first.workers_busy_ms) / 1000;
  return { opened, ready, coarse, picture, frames, fine, s, cpuMedian, appMedian, cpuSamples: cpu.length, fps, busySecs };
}

// The wasm core's own pace on one thread under Node, in this run, while no
// browser runs: the same map's 16×16 level (`bench/wasm`, which make test's
// wasm smoke test builds), the best of three passes after a warm run (a fresh
// engine runs new code at about half speed until it has compiled it again).
// Null where that module is not built. The test takes it before the page and
// after, and keeps the best: this machine's pace drifts by a third in minutes.
async function nodeCellsPerSecond() {
  const target = process.env.CARGO_TARGET_DIR || new URL('../../target', import.meta.url).pathname;
  let bytes;
  try {
    bytes = await readFile(join(target, 'wasm-bench/wasm32-unknown-unknown/release/sleigh_wasm_bench.wasm'));
  } catch {
    return null;
  }
  const { instance } = await WebAssembly.instantiate(bytes, {});
  const { map_cells, run_fig_3_4_14 } = instance.exports;
  run_fig_3_4_14();
  let best = 0;
  for (let k = 0; k < 3; k++) {
    const t0 = performance.now();
    const cells = map_cells();
    assert.ok(cells > 0, `the core's map under Node (${cells})`);
    best = Math.max(best, cells / ((performance.now() - t0) / 1000));
  }
  return best;
}

test('a parameter map in the page', { timeout: 600_000 }, async () => {
  const before = await nodeCellsPerSecond();
  let pool = null;
  let workers = 0;
  await withPage(async (page, base) => {
    // The default pool first, then the frame alone (workers=0), on one page.
    const pooled = await timedMap(page, base);
    const { opened, ready, coarse, picture, frames, fine } = pooled;
    workers = pooled.s.map.workers;
    console.log(`map of net over alpha x a, T = 200, ${workers} worker(s): window after ${opened} ms, a worker loaded after ${ready ?? '(none)'} ms, 16x16 seen after ${coarse} ms (${coarse - opened} ms after the window), 64x64 done after ${fine} ms (from navigation)`);
    console.log(`map: the 16x16 level drawn ${picture.toFixed(0)} ms after the frame that opened the window (target 500 ms), by the page's frames: the window at ${frames.window.toFixed(0)} ms, the 16x16 level at ${frames.coarse.toFixed(0)} ms from navigation`);
    assert.ok(picture >= 0 && picture < coarse, `the first picture's time is the page's (${picture} ms)`);
    // 16² + 32² + 64² cells between the window opening and the last level: the
    // page's map throughput while it also draws (SwiftShader shares the cores).
    console.log(`map in the page: ${(CELLS / ((fine - opened) / 1000)).toFixed(0)} cells/s while drawing, ${workers} worker(s), ${pooled.fps.toFixed(1)} frames/s`);
    // The pool's own pace, by the page's frames: the cells from the frame that
    // first saw a loaded worker to the frame that completed the map (the
    // worker's loading apart, which the 8-s target above counts).
    const loaded = (frames.done - frames.ready.t) / 1000;
    pool = (CELLS - frames.ready.cells) / loaded;
    console.log(`map, the pool by the page's frames: ${pool.toFixed(0)} cells/s from a worker's loading (${frames.ready.t.toFixed(0)} ms, ${frames.ready.cells} cells done) to the map's end (${frames.done.toFixed(0)} ms), ${workers} worker(s)`);
    // The workers' cells (the frame's are those done when the first one
    // loaded) over their time inside jobs: their own pace, against the core's
    // under Node alone (below). And their share of the time from that loading
    // to the map's end (before it they run nothing): all of it, they never
    // wait for the frames that hand out work; less, they do. The page's frames
    // see the loading up to a frame late, so this may read above 100%.
    console.log(`map workers: inside jobs ${(100 * pooled.busySecs / (workers * loaded)).toFixed(0)}% of the time from the first one's loading to the map's end, ${((CELLS - frames.ready.cells) / pooled.busySecs).toFixed(0)} cells/s of it`);
    console.log(`map, the CPU time a frame while it computes on ${workers} worker(s): the app's ${pooled.appMedian.toFixed(2)} ms (target 4 ms), the lab's part ${pooled.cpuMedian.toFixed(2)} ms (medians of ${pooled.cpuSamples} samples)`);
    const framed = await timedMap(page, base, '&workers=0');
    console.log(`map, the same with workers=0: the app's ${framed.appMedian.toFixed(2)} ms, the lab's part ${framed.cpuMedian.toFixed(2)} ms`);
    assert.equal(framed.s.map.workers, 0, 'workers=0 computes in the frame');
    console.log(`map with workers=0: 16x16 seen ${framed.coarse - framed.opened} ms after the window (drawn ${framed.picture.toFixed(0)} ms after the window's frame), 64x64 done after ${framed.fine} ms; with ${workers} worker(s) ${fine} ms: ${(fine / framed.fine).toFixed(2)} of it (target 0.6)`);
    assert.ok(workers >= 1, `the default page has workers (${workers})`);
    assert.equal(pooled.s.map.digest, framed.s.map.digest, 'the workers\' map is the frame\'s, bit for bit');
    const s = await state(page);
    assert.equal(s.map.observe, 'net');
    assert.equal(s.map.x, 'params.alpha');
    await writeFile(join(SHOTS, 'map.png'), await page.screenshot());
    // Cell (48, 16) of 64, clicked: its alpha and a are the sleigh's now.
    const r = s.rects.map;
    assert.ok(r, `the map is on screen (${Object.keys(s.rects)})`);
    const [x0, y0, x1, y1] = r;
    await page.mouse.click(x0 + (x1 - x0) * 48.5 / 64, y1 - (y1 - y0) * 16.5 / 64);
    await page.waitForFunction(() => JSON.parse(window.sleigh.test_state()).preset === null, null, { timeout: 30_000 });
    const after = await state(page);
    const alpha = -3.14 + 48.5 * 6.28 / 64;
    const a = -1 + 16.5 * 2 / 64;
    assert.ok(Math.abs(after.params.alpha - alpha) < 1e-9 && Math.abs(after.params.a - a) < 1e-9, JSON.stringify(after.params));
    // A box dragged from the middle to the upper right quarter is recomputed over
    // those ranges.
    await page.mouse.move(x0 + (x1 - x0) * 0.5, y1 - (y1 - y0) * 0.5);
    await page.mouse.down();
    await page.mouse.move(x0 + (x1 - x0) * 0.75, y1 - (y1 - y0) * 0.75, { steps: 5 });
    await page.mouse.move(x0 + (x1 - x0) * 1.0, y1 - (y1 - y0) * 1.0, { steps: 5 });
    await page.mouse.up();
    await page.waitForFunction(() => (JSON.parse(window.sleigh.test_state()).map || {}).x_range[0] > -1, null, { timeout: 30_000 });
    const zoomed = (await state(page)).map;
    assert.ok(Math.abs(zoomed.x_range[0]) < 0.1 && Math.abs(zoomed.x_range[1] - 3.14) < 0.1, JSON.stringify(zoomed));
    assert.ok(Math.abs(zoomed.y_range[0]) < 0.05 && Math.abs(zoomed.y_range[1] - 1) < 0.05, JSON.stringify(zoomed));
    assert.ok(!zoomed.complete, 'the box is being computed');
  });
  const after = await nodeCellsPerSecond();
  const node = before === null ? null : Math.max(before, after);
  console.log(node === null
    ? 'map, the pool against the core under Node: not measured (bench/wasm is not built: make wasm-smoke)'
    : `map, the pool against the core under Node on one thread, in this run: ${(pool / (node * workers)).toFixed(2)} × ${node.toFixed(0)} cells/s × ${workers} worker(s) (target 0.8; Node before the page ${before.toFixed(0)}, after ${after.toFixed(0)})`);
});

// The worker's wasm, the core alone: its size (the goal is 400 kB gzip).
test('the map worker is small', async () => {
  const wasm = await readFile(join('dist', 'sleigh_worker.wasm'));
  const gz = gzipSync(wasm, { level: 9 }).length;
  console.log(`map worker: sleigh_worker.wasm ${(wasm.length / 1000).toFixed(0)} kB, ${(gz / 1000).toFixed(0)} kB gzip (goal 400 kB gzip)`);
  assert.ok(gz <= 400_000, `${gz} bytes gzip`);
});

// A worker whose wasm does not load: the map falls back to the frame with a
// notice naming the workers, and is the frame's map.
test('a map whose workers fail to load is computed in the frame', { timeout: 300_000 }, () =>
  withPage(async (page, base) => {
    const small = 'view=map&map_x=alpha:-3.14:3.14&map_y=a:-1:1&map_observe=net&map_t=10';
    await page.goto(`${base}?preset=fig-3.4.15&${small}&workers=0`);
    await page.waitForFunction(() => window.sleigh && (JSON.parse(window.sleigh.test_state() || '{}').map || {}).complete, null, { timeout: 240_000, polling: 200 });
    const want = (await state(page)).map.digest;
    await page.route('**/sleigh_worker.wasm', (route) => route.abort());
    await page.goto(`${base}?preset=fig-3.4.15&${small}&workers=2`);
    // Waited on the notice, then on the map: the frame may finish this small
    // map before the workers' failed load is told.
    await page.waitForFunction(() => window.sleigh && JSON.parse(window.sleigh.test_state() || '{}').notice, null, { timeout: 120_000, polling: 200 });
    await page.waitForFunction(() => (JSON.parse(window.sleigh.test_state()).map || {}).complete, null, { timeout: 240_000, polling: 200 });
    const s = await state(page);
    console.log(`a failed worker: ${JSON.stringify(s.notice)}`);
    assert.match(s.notice || '', /^workers: /, 'the notice names the workers');
    assert.equal(s.map.workers, 0, 'the frame took over');
    assert.equal(s.map.digest, want, 'the same map');
    await page.unroute('**/sleigh_worker.wasm');
    // A bad count is named, with the count used.
    await page.goto(`${base}?preset=fig-4.2.1&workers=99`);
    await page.waitForFunction(() => window.sleigh && JSON.parse(window.sleigh.test_state() || '{}').notice, null, { timeout: 120_000 });
    assert.match((await state(page)).notice, /^workers: must be a whole number from 0 to 16, got "99"; using \d+/);
  }));

// A foil body from a link: the page computes its added masses (the time is
// printed: the benchmark figure for the page; the target is 15 ms), draws it and
// runs it.
test('a foil body in the page', { timeout: 300_000 }, () =>
  withPage(async (page, base) => {
    const times = [];
    for (const chord of [4, 4.1, 4.2]) {
      await page.goto(`${base}?preset=fig-3.4.15&body=naca4:2412:${chord}&speed=4`);
      await page.waitForFunction(() => window.sleigh && JSON.parse(window.sleigh.test_state() || '{}').frames > 10, null, { timeout: 120_000 });
      const s = await state(page);
      assert.equal(s.body, 'naca4');
      times.push(s.body_ms);
    }
    times.sort((a, b) => a - b);
    console.log(`panel method in the page, on opening a link: a NACA 2412's numbers in ${times[1].toFixed(1)} ms (median of 3)`);
    // Dragging the foil's thickness slider: every new thickness is a new body.
    const r = (await state(page)).rects.thickness;
    assert.ok(r, 'the thickness slider is on screen');
    const [x0, y0, x1, y1] = r;
    const y = (y0 + y1) / 2;
    await page.mouse.move(x0 + 20, y);
    await page.mouse.down();
    const dragged = [];
    for (let k = 1; k <= 12; k++) {
      await page.mouse.move(x0 + 20 + k * 4, y);
      await page.waitForTimeout(150);
      dragged.push((await state(page)).body_ms);
    }
    await page.mouse.up();
    const fresh = [...new Set(dragged)].sort((a, b) => a - b);
    assert.ok(fresh.length >= 3, `the slider made new bodies: ${dragged}`);
    console.log(`panel method in the page, dragging the thickness slider: ${fresh[fresh.length >> 1].toFixed(1)} ms per new foil (median of ${fresh.length}; max ${fresh.at(-1).toFixed(1)}; target 15 ms)`);
    const t0 = (await state(page)).t;
    await page.waitForTimeout(1000);
    assert.ok((await state(page)).t > t0, 'the foil sleigh runs');
    await writeFile(join(SHOTS, 'foil.png'), await page.screenshot());
  }));
