// The real page in headless Chromium, against the built dist/ (make web):
// it loads without console errors, draws the sleigh (pixel checks of screenshots),
// the trail grows, and dragging the A slider changes the ellipse. Once with WebGPU
// (SwiftShader's Vulkan) and once with WebGPU unavailable, where the app must fall
// back to WebGL2 by itself.

import { test } from 'node:test';
import assert from 'node:assert/strict';
import { mkdir, writeFile } from 'node:fs/promises';
import { join } from 'node:path';
import { chromium } from 'playwright-core';
import { PNG } from 'pngjs';
import { BACKENDS, COMMON, SHOTS, census, serve, state, withPage } from './common.mjs';

function decode(buf) {
  return PNG.sync.read(buf);
}

for (const [name, backend] of Object.entries(BACKENDS)) {
  test(`page on ${name}`, { timeout: 240_000 }, async () => {
    const server = await serve();
    const url = `http://127.0.0.1:${server.address().port}/`;
    // Playwright gives each launch a fresh, empty profile of its own.
    let browser;
    const errors = [];
    try {
      browser = await chromium.launch({ executablePath: '/usr/bin/chromium', args: [...COMMON, ...backend.args], timeout: 60_000 });
      const page = await browser.newPage({ viewport: { width: 1280, height: 800 } });
      page.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
      page.on('pageerror', (e) => errors.push(String(e)));
      page.on('requestfailed', (r) => errors.push(`request failed: ${r.url()}`));
      page.on('request', (r) => { if (!r.url().startsWith(url)) errors.push(`request to another origin: ${r.url()}`); });
      const t0 = Date.now();
      await page.goto(url);
      await page.waitForFunction(() => window.sleigh && JSON.parse(window.sleigh.test_state() || '{}').frames > 3, null, { timeout: 120_000 });
      const firstFrameMs = Date.now() - t0;
      const s0 = await state(page);
      console.log(`${name}: backend ${s0.backend}, first frames after ${firstFrameMs} ms`);
      assert.match(s0.backend, backend.expect, `the ${name} path is in use`);
      const left = Math.ceil(s0.rects.A[2] * s0.pixels_per_point) + 20;

      await mkdir(SHOTS, { recursive: true });
      const shot0 = await page.screenshot();
      await writeFile(join(SHOTS, `${name}-0.png`), shot0);
      const c0 = census(decode(shot0), left);
      console.log(`${name}: pixels`, c0);
      assert.ok(c0.blade > 30, `the blade is drawn (${c0.blade} yellow pixels)`);
      assert.ok(c0.body > 2000, `the ellipse is drawn (${c0.body} body pixels)`);
      assert.ok(c0.mass > 20, `the mass is drawn (${c0.mass} red pixels)`);

      await page.waitForTimeout(3000);
      const s1 = await state(page);
      assert.ok(s1.t > s0.t, `time runs (${s0.t} -> ${s1.t})`);
      assert.ok(s1.trail_len > s0.trail_len + 5, `the trail grows (${s0.trail_len} -> ${s1.trail_len})`);

      // Pause so the ellipse stays put, then drag the A slider to the right.
      await page.keyboard.press('Space');
      await page.waitForTimeout(300);
      const s2 = await state(page);
      const shot2 = await page.screenshot();
      const c2 = census(decode(shot2), left);
      const [x0, y0, x1, y1] = s2.rects.A;
      const y = (y0 + y1) / 2;
      const a0 = s2.params.A;
      const from = x0 + (x1 - x0) * 0.1;
      await page.mouse.move(from, y);
      await page.mouse.down();
      for (let k = 1; k <= 10; k++) {
        await page.mouse.move(from + (x1 - x0) * 0.05 * k, y);
        await page.waitForTimeout(30);
      }
      await page.mouse.up();
      await page.waitForTimeout(500);
      const s3 = await state(page);
      assert.ok(s3.params.A !== a0, `dragging the slider changed A (${a0} -> ${s3.params.A})`);
      assert.equal(s3.params.B, s2.params.B, 'only A changed');
      const shot3 = await page.screenshot();
      await writeFile(join(SHOTS, `${name}-A.png`), shot3);
      const c3 = census(decode(shot3), left);
      console.log(`${name}: A ${a0} -> ${s3.params.A}, body pixels ${c2.body} -> ${c3.body}`);
      assert.ok(Math.abs(c3.body - c2.body) > 500, 'the ellipse changed on screen');

      // Click-to-go: a click in the scene sets a goal, the controller plans and
      // moves the mass's target; Escape cancels.
      await page.mouse.click(left + 300, 160);
      // Polled: the first re-plan is spread over frames, and SwiftShader's frames
      // here are slow (about 2 s to it in one run, past a fixed 1.5 s wait).
      await page.waitForFunction(() => (JSON.parse(window.sleigh.test_state()).steering?.replans ?? 0) > 0, null, { timeout: 20_000 })
        .catch(() => {});
      // A few re-plans more, so the frames that planned are more than one re-plan's.
      await page.waitForFunction(() => (JSON.parse(window.sleigh.test_state()).steering?.replans ?? 0) >= 5, null, { timeout: 20_000 })
        .catch(() => {});
      const s4 = await state(page);
      assert.ok(s4.steering && s4.steering.replans > 0, `the click started steering (${JSON.stringify(s4.steering)})`);
      assert.ok(s4.steering.predicted_points > 10, 'a predicted path to draw');
      console.log(`${name}: click-to-go: ${s4.steering.replans} re-plans, median ${s4.steering.plan_ms_median.toFixed(2)} ms, ` +
        `spread over at most ${s4.steering.plan_frames_max} frames; the most one frame spent planning: ${s4.planning.frame_ms_max.toFixed(2)} ms ` +
        `(${s4.planning.frame_max_steps} planning steps in that frame, the longest ${s4.planning.frame_step_ms_max.toFixed(2)} ms); ` +
        `pumps until ${s4.steering.pump_until}, ${s4.steering.stroke_windows} windows of strokes`);
      // The scheduler's step estimate is a running mean that weighs the last
      // step by 0.3, so one stalled step (SwiftShader's threads take the 2 cores
      // here) can lift it for a few frames: read it over a second and take the
      // median.
      const steps = [s4.steering.plan_step_ms];
      for (let k = 0; k < 6; k++) {
        await page.waitForTimeout(150);
        const ms = (await state(page)).steering?.plan_step_ms;
        if (typeof ms === 'number') steps.push(ms);
      }
      steps.sort((a, b) => a - b);
      const stepMedian = steps[Math.floor(steps.length / 2)];
      console.log(`${name}: click-to-go: ${s4.planning.frames} frames planned, ${s4.planning.frames_over} of them over the budget ` +
        `by more than 1 ms; a planning step takes ${stepMedian.toFixed(2)} ms (the scheduler's running mean, median of ${steps.length} ` +
        `readings over a second, ${steps[0].toFixed(2)} to ${steps[steps.length - 1].toFixed(2)} ms)`);
      // The scheduler can keep a frame near its 4-ms budget only if a step is
      // well inside it.
      assert.ok(stepMedian < 4, `a planning step fits in a frame's budget (${steps.map((v) => v.toFixed(2)).join(', ')} ms)`);
      assert.ok(s4.r_target !== null, 'the mass is actuated');
      await writeFile(join(SHOTS, `${name}-steer.png`), await page.screenshot());
      await page.keyboard.press('Escape');
      // Polled: a slow SwiftShader frame may publish the state late.
      await page.waitForFunction(() => JSON.parse(window.sleigh.test_state()).steering === null, null, { timeout: 10_000 })
        .catch(() => {});
      assert.equal((await state(page)).steering, null, 'Escape cancels');

      // A far goal on the rotated blade, set from the page's own goal fields:
      // the controller's choice to pump first is spread over frames too.
      await page.goto(`${url}?preset=fig-4.4.1`);
      await page.waitForFunction(() => window.sleigh && JSON.parse(window.sleigh.test_state() || '{}').frames > 3, null, { timeout: 60_000 });
      await page.evaluate(() => {
        document.getElementById('ctl-goal-x').value = '-20.9';
        document.getElementById('ctl-goal-y').value = '-4.6';
        document.getElementById('ctl-go').click();
      });
      await page.waitForFunction(() => JSON.parse(window.sleigh.test_state()).steering?.pump_until != null, null, { timeout: 20_000 })
        .catch(() => {});
      const s5 = await state(page);
      assert.ok(s5.steering && s5.steering.pump_until > 0, `a far goal on fig-4.4.1 pumps first (${JSON.stringify(s5.steering)})`);
      console.log(`${name}: fig-4.4.1 far goal: pumps until t = ${s5.steering.pump_until}; the choice took ` +
        `${s5.steering.plan_frames_max} frames, the most one frame spent planning: ${s5.planning.frame_ms_max.toFixed(2)} ms ` +
        `(${s5.planning.frame_max_steps} planning steps in that frame, the longest ${s5.planning.frame_step_ms_max.toFixed(2)} ms); ` +
        `${s5.planning.frames} frames planned, ${s5.planning.frames_over} over the budget by more than 1 ms`);
      assert.deepEqual(errors, [], 'no console errors');
    } finally {
      if (browser) await browser.close();
      server.close();
    }
  });
}

// Embed and presenter modes from a link, in the page: the state says so, and
// the screenshots are kept to be looked at.
test('embed and presenter modes in the page', { timeout: 300_000 }, () =>
  withPage(async (page, base) => {
    for (const [mode, shot] of [['embed=1', 'embed.png'], ['present=1', 'presenter.png']]) {
      await page.goto(`${base}?preset=fig-4.2.1&${mode}`);
      await page.waitForFunction(() => window.sleigh && JSON.parse(window.sleigh.test_state() || '{}').frames > 5, null, { timeout: 120_000 });
      const s = await state(page);
      assert.equal(s.embed, mode === 'embed=1');
      assert.equal(s.present, mode === 'present=1');
      await writeFile(join(SHOTS, shot), await page.screenshot());
    }
  }));

// The live region (aria-live, polite) says what the sleigh does, and says
// something new as it turns.
test('the live region narrates the sleigh', { timeout: 300_000 }, () =>
  withPage(async (page, base) => {
    await page.goto(`${base}?preset=fig-3.4.15&speed=8`);
    const live = () => page.evaluate(() => document.getElementById('sleigh-live').textContent);
    await page.waitForFunction(() => document.getElementById('sleigh-live').textContent.length > 0, null, { timeout: 120_000 });
    const first = await live();
    assert.equal(await page.evaluate(() => document.getElementById('sleigh-live').getAttribute('aria-live')), 'polite');
    assert.match(first, /circling|spinning|going straight|at rest/);
    await page.waitForFunction((f) => document.getElementById('sleigh-live').textContent !== f, first, { timeout: 60_000 });
    const second = await live();
    console.log(`live region: "${first}" then "${second}"`);
  }));
