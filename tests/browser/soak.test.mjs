// The soak (issue 29): the page open at 1000x with 1,000 ensemble members (on
// the workers) and a parameter map recomputed on them every 30 s. After the
// first minute (or the first third of a short run), the JS heap, the page's wasm
// memory and the workers' grow by at most 10%, and there are no page errors. `make test` runs 60 s (SOAK_S); `make
// bench` the ten minutes (SOAK_S=600).

import { test } from 'node:test';
import assert from 'node:assert/strict';
import { state, withPage } from './common.mjs';

const SOAK_S = Number(process.env.SOAK_S || 60);
const MAP = 'view=map&map_x=alpha:-3.14:3.14&map_y=a:-1:1&map_observe=net&map_t=20';

test(`the page soaks for ${SOAK_S} s at 1000x with 1,000 members and a map every 30 s`, { timeout: (SOAK_S + 180) * 1000 }, () =>
  withPage(async (page, base) => {
    await page.goto(`${base}?preset=fig-3.4.15&speed=1000&ensemble=1000&spread=p1:0.1&${MAP}`);
    await page.waitForFunction(() => window.sleigh && JSON.parse(window.sleigh.test_state() || '{}').map, null, { timeout: 120_000 });
    const memory = async () => {
      const s = await state(page);
      const heap = await page.evaluate(() => (performance.memory ? performance.memory.usedJSHeapSize : 0));
      return { heap, wasm: s.wasm_bytes, workers: s.workers_bytes, t: s.t, members: s.members, maps: s.map && s.map.complete };
    };
    // The allocator's high-water mark still rises while the first map and
    // the members' buffers settle: 5.5 to 7.0% after 10 s of a 60-s run.
    const settle = Math.min(60, SOAK_S / 3);
    const start = Date.now();
    const at = () => (Date.now() - start) / 1000;
    let reference = null;
    let recomputed = 0;
    let next = 30;
    const samples = [];
    while (at() < SOAK_S) {
      await page.waitForTimeout(2000);
      if (reference === null && at() >= settle) {
        // Collected first where the browser offers it, so the reference is not a
        // heap full of garbage that a later sample would not have.
        await page.evaluate(() => window.gc && window.gc());
        reference = await memory();
      }
      if (at() >= next) {
        assert.equal(await page.evaluate(() => window.sleigh.page_command('map', 'compute')), '');
        recomputed++;
        next += 30;
      }
      samples.push(await memory());
    }
    await page.evaluate(() => window.gc && window.gc());
    const end = await memory();
    const grew = (k) => (end[k] - reference[k]) / reference[k];
    const mb = (k) => `${(reference[k] / 1e6).toFixed(1)} -> ${(end[k] / 1e6).toFixed(1)} MB (${(100 * grew(k)).toFixed(1)}%)`;
    console.log(`soak ${SOAK_S} s: t = ${end.t.toFixed(0)} simulated, the members at ${end.members.t.toFixed(0)} on ${end.members.workers} worker(s), ${recomputed} maps recomputed; JS heap ${mb('heap')}, wasm ${mb('wasm')}, the workers' wasm ${mb('workers')}`);
    assert.ok(recomputed >= 1, 'the map was recomputed');
    assert.ok(end.members.workers >= 1, 'the members ran on the workers');
    assert.ok(grew('wasm') <= 0.10, `the wasm memory grew ${(100 * grew('wasm')).toFixed(1)}%`);
    assert.ok(grew('workers') <= 0.10, `the workers' wasm memory grew ${(100 * grew('workers')).toFixed(1)}%`);
    if (reference.heap > 0) assert.ok(grew('heap') <= 0.10, `the JS heap grew ${(100 * grew('heap')).toFixed(1)}%`);
  }, { args: ['--js-flags=--expose-gc', '--enable-precise-memory-info'] }));
