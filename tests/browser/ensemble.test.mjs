// Ensembles in the real page (headless Chromium, WebGL2 through SwiftShader).
// From 1,000 members they run in the page's workers: the members are the frame's
// bit for bit (one page with workers, one with workers=0, stepped to the same
// time with a live edit on the way), and the pace of the sleigh and of the
// members at 1x and 10x is printed (the benchmark figures for the page).

import { test } from 'node:test';
import assert from 'node:assert/strict';
import { writeFile } from 'node:fs/promises';
import { join } from 'node:path';
import { SHOTS, state, withPage } from './common.mjs';

const LINK = 'preset=fig-3.4.15&spread=p1:0.1';
const command = (page, name, value = '') => page.evaluate(([n, v]) => window.sleigh.page_command(n, v), [name, value]);

// Paused, reset, then 10 steps, the mass moved (a live edit), 15 steps: the
// members' rows once they are shown at the sleigh's time.
async function stepped(page, base, extra) {
  await page.goto(`${base}?${LINK}&ensemble=1000${extra}`);
  const away = extra === '';
  await page.waitForFunction((away) => {
    const s = JSON.parse((window.sleigh && window.sleigh.test_state()) || '{}');
    return s.members && (!away || s.members.workers >= 1);
  }, away, { timeout: 120_000, polling: 100 });
  if ((await state(page)).playing) assert.equal(await command(page, 'play'), '');
  await page.waitForFunction(() => !JSON.parse(window.sleigh.test_state()).playing, null, { timeout: 60_000 });
  assert.equal(await command(page, 'reset'), '');
  for (let k = 0; k < 10; k++) assert.equal(await command(page, 'step'), '');
  assert.equal(await command(page, 'r', '1.5'), '');
  for (let k = 0; k < 15; k++) assert.equal(await command(page, 'step'), '');
  await page.waitForFunction(() => {
    const s = JSON.parse(window.sleigh.test_state());
    return Math.abs(s.t - 0.5) < 1e-9 && s.members && s.members.t === s.t;
  }, null, { timeout: 120_000, polling: 100 });
  return state(page);
}

test('an ensemble in the workers is the frame\'s, bit for bit', { timeout: 600_000 }, () =>
  withPage(async (page, base) => {
    const pooled = await stepped(page, base, '');
    const framed = await stepped(page, base, '&workers=0');
    console.log(`1,000 members at t = ${pooled.t}: in ${pooled.members.workers} worker(s), digest ${pooled.members.digest}; in the frame ${framed.members.digest}`);
    assert.ok(pooled.members.workers >= 1, 'the members ran in the workers');
    assert.equal(framed.members.workers, 0, 'workers=0: in the frame');
    assert.equal(pooled.members.digest, framed.members.digest, 'the same members, bit for bit');
  }));

// Each ensemble for 4 s: the sleigh's and the members'
// simulated seconds per second, the main thread's advance a frame, and how
// far behind the sleigh the members are at the end.
test('ensembles in the page keep up', { timeout: 600_000 }, () =>
  withPage(async (page, base) => {
    for (const [members, extra] of [[100, ''], [1000, ''], [10000, ''], [10000, '&workers=0']]) {
      for (const speed of [1, 10]) {
        await page.goto(`${base}?${LINK}&ensemble=${members}&speed=${speed}${extra}`);
        const away = members >= 1000 && extra === '';
        // Started, and where the workers take them, a few of their rounds shown.
        await page.waitForFunction((away) => {
          const s = JSON.parse((window.sleigh && window.sleigh.test_state()) || '{}');
          return s.frames > 10 && s.members && (!away || s.members.rounds > 3);
        }, away, { timeout: 120_000, polling: 100 });
        const first = await state(page);
        const wall0 = Date.now();
        const advance = [];
        const app = [];
        let last = first;
        let lagging = 0;
        // 4 s, and at least 3 frames and a move of the members, however slow
        // the page (a state read waits for a frame; the test's timeout bounds it).
        while (Date.now() - wall0 < 4000 || last.frames < first.frames + 3 || last.members.t <= first.members.t) {
          await page.waitForTimeout(100);
          last = await state(page);
          assert.equal(last.ensemble, members);
          advance.push(last.advance_ms);
          app.push(last.app_cpu_ms);
          lagging += last.lagging ? 1 : 0;
        }
        const wall = (Date.now() - wall0) / 1000;
        const median = (v) => v.sort((a, b) => a - b)[v.length >> 1];
        const fps = (last.frames - first.frames) / wall;
        const sleigh = (last.t - first.t) / wall;
        const ens = (last.members.t - first.members.t) / wall;
        const where = last.members.workers ? `${last.members.workers} worker(s)` : 'the frame';
        console.log(`ensemble of ${members} at ${speed}x in ${where}: ${fps.toFixed(1)} frames/s; sleigh ${sleigh.toFixed(2)} s/s, members ${ens.toFixed(2)} s/s, ${(last.t - last.members.t).toFixed(2)} s behind at the end; the sleigh's advance ${median(advance).toFixed(2)} ms a frame, the app's CPU time ${median(app).toFixed(2)} ms a frame (medians of ${app.length} samples); the budget capped ${lagging} of them`);
        assert.equal(last.members.workers > 0, away, away ? 'from 1,000 members in the workers' : 'in the frame');
        assert.ok(last.members.t > first.members.t, 'the members moved');
        if (members === 10000 && speed === 1 && away) await writeFile(join(SHOTS, 'ensemble.png'), await page.screenshot());
      }
    }
  }));
