// The page on a phone, a tablet and a projector (Chromium's device emulation,
// touch through the DevTools protocol), by keyboard only, and a route of three
// waypoints. Screenshots go to SHOTS; look at them.

import { test } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { writeFile } from 'node:fs/promises';
import { join } from 'node:path';
import { SHOTS, state, withPage } from './common.mjs';

// Chromium's emulated deviceScaleFactor does not reach ResizeObserver's
// devicePixelContentBoxSize, which eframe sizes the canvas by (the app would lay
// out at a third of the screen); a real scale factor, set at launch, does, and
// the context's own then matches it.
const PHONE = { viewport: { width: 390, height: 844 }, deviceScaleFactor: 3, hasTouch: true };
const PHONE_DPR = ['--force-device-scale-factor=3'];
const TABLET = { viewport: { width: 768, height: 1024 }, hasTouch: true };
const PROJECTOR = { viewport: { width: 1920, height: 1080 } };

const ready = (page, frames = 3) =>
  page.waitForFunction((n) => window.sleigh && JSON.parse(window.sleigh.test_state() || '{}').frames > n, frames, { timeout: 120_000 });
const centre = ([x0, y0, x1, y1]) => ({ x: (x0 + x1) / 2, y: (y0 + y1) / 2 });
// World (x, y) to the page for state `s`: the camera's centre at the scene's
// centre, y up.
const worldToPage = (s) => {
  const [cx, cy] = s.camera.center;
  const { zoom } = s.camera;
  const sc = centre(s.scene);
  return ([x, y]) => ({ x: sc.x + (x - cx) * zoom, y: sc.y - (y - cy) * zoom });
};
const area = ([x0, y0, x1, y1]) => Math.max(0, x1 - x0) * Math.max(0, y1 - y0);

/// Touch points through the DevTools protocol: one list of fingers per step.
async function touch(page, steps, pause = 30) {
  const cdp = await page.context().newCDPSession(page);
  const points = (fingers) => fingers.map(([x, y], id) => ({ x, y, id }));
  await cdp.send('Input.dispatchTouchEvent', { type: 'touchStart', touchPoints: points(steps[0]) });
  for (const fingers of steps.slice(1)) {
    await page.waitForTimeout(pause);
    await cdp.send('Input.dispatchTouchEvent', { type: 'touchMove', touchPoints: points(fingers) });
  }
  await page.waitForTimeout(pause);
  await cdp.send('Input.dispatchTouchEvent', { type: 'touchEnd', touchPoints: [] });
  await page.waitForTimeout(200);
}

/// A tap: press and release sent back to back. A phone's 3 device pixels a point
/// draw at about a frame a second on SwiftShader here (slower on a loaded CI
/// machine); the drawer's tabs act on the press, and the scene takes a tap
/// whose press and release land in one frame, as they nearly always do.
async function tap(page, { x, y }) {
  const cdp = await page.context().newCDPSession(page);
  await cdp.send('Input.dispatchTouchEvent', { type: 'touchStart', touchPoints: [{ x, y, id: 0 }] });
  await cdp.send('Input.dispatchTouchEvent', { type: 'touchEnd', touchPoints: [] });
}

/// Taps until `ok(state)` (at most five taps: in one CI run three taps on the
/// scene in a row went unseen). Each tap is made just after the
/// app has drawn a frame, so its press and release land before the next one (a
/// tap on the scene whose press and release straddle a frame lasts a whole slow
/// frame for egui, which is a long press). After each tap it waits for the app
/// to draw three more frames, however slowly, so a tap is tried again only once
/// the app has surely seen it and not done what it should.
async function tapUntil(page, at, ok, what) {
  return tries(5, what, 'tapped again', async () => {
    const before = (await state(page)).frames;
    await page.waitForFunction((n) => JSON.parse(window.sleigh.test_state() || '{}').frames > n, before, { timeout: 120_000, polling: 10 });
    const f0 = (await state(page)).frames;
    await tap(page, at);
    await page.waitForFunction((n) => JSON.parse(window.sleigh.test_state() || '{}').frames > n, f0 + 3, { timeout: 120_000 });
    return until(page, ok, what, 3_000);
  });
}

/// `attempt()`'s result, tried at most `n` times (a gesture at about a frame a
/// second can go unseen); each retry is logged as `again`.
async function tries(n, what, again, attempt) {
  for (let k = 1; ; k++) {
    try {
      return await attempt();
    } catch (e) {
      if (k === n) throw e;
      console.log(`phone: ${what}: ${again} (${k})`);
    }
  }
}

/// The state once `ok(state)` holds (a few seconds at most: a phone-sized
/// canvas at 3 device pixels a point draws slowly on SwiftShader).
async function until(page, ok, what, ms = 10_000) {
  const t0 = Date.now();
  for (;;) {
    const s = await state(page);
    if (ok(s)) return s;
    assert.ok(Date.now() - t0 < ms, `${what} (state: ${JSON.stringify({ drawer: s.drawer, steering: s.steering, zoom: s.camera && s.camera.zoom })})`);
    await page.waitForTimeout(100);
  }
}

test('a phone: the scene, the drawer, a slider, a tap, a pinch', { timeout: 300_000 }, () =>
  withPage(async (page, base) => {
    const phone = await page.context().browser().newContext(PHONE);
    const p = await phone.newPage();
    const errors = [];
    p.on('pageerror', (e) => errors.push(String(e)));
    await p.goto(`${base}?preset=fig-4.2.1`);
    await ready(p);
    let s = await state(p);
    assert.equal(s.layout, 'Narrow');
    assert.equal(s.pixels_per_point, 3);
    assert.ok(s.touch, 'the page knows it is touched (pointer: coarse)');
    const screen = 390 * 844;
    const share = area(s.scene) / screen;
    console.log(`phone: the scene covers ${(share * 100).toFixed(0)}% of the screen`);
    assert.ok(share >= 0.6, `the scene covers at least 60% (${share})`);
    for (const w of s.windows) assert.ok(w.rect[2] - w.rect[0] <= 390 && w.rect[0] >= 0, `${w.title} fits: ${w.rect}`);
    await writeFile(join(SHOTS, 'phone-0.png'), await p.screenshot());

    // The drawer opens on a tab; its slider follows a finger; every tab is 44 px tall.
    for (const t of ['Play', 'Body', 'Mass', 'Fluid', 'Steer', 'Share']) {
      const r = s.rects[`tab ${t}`];
      assert.ok(r[3] - r[1] >= 44, `tab ${t} is ${r[3] - r[1]} px tall`);
    }
    s = await tapUntil(p, centre(s.rects['tab Body']), (s) => s.drawer === 'Body' && s.rects.A, 'the Body tab opens the drawer');
    const a0 = s.params.A;
    const [x0, y0, x1, y1] = s.rects.A;
    const y = (y0 + y1) / 2;
    await touch(p, Array.from({ length: 8 }, (_, k) => [[x0 + (x1 - x0) * (0.2 + 0.05 * k), y]]));
    s = await until(p, (s) => s.params.A !== a0, "the drawer's A slider follows the finger");
    assert.ok(area(s.scene) / screen >= 0.5, 'the open drawer leaves half the screen to the scene');
    await writeFile(join(SHOTS, 'phone-drawer.png'), await p.screenshot());
    await p.waitForTimeout(500);
    s = await tapUntil(p, centre(s.rects['tab Body']), (s) => s.drawer === null, 'tapping the open tab folds the drawer');

    // A tap on the scene steers there.
    const sc = centre(s.scene);
    s = await tapUntil(p, { x: sc.x + 80, y: sc.y - 120 }, (s) => s.steering && !s.steering.reached, 'a tap on the scene steers there');

    // Two fingers apart: the scene zooms in; the page itself does not.
    // Tried again (at most three pinches) when the zoom has not moved: at about
    // a frame a second, a pinch whose touches all land in one frame is no pinch.
    const zoom0 = s.camera.zoom;
    s = await tries(3, 'a pinch zooms the scene', 'pinched again', async () => {
      await touch(p, Array.from({ length: 10 }, (_, k) => [[sc.x - 40 - 8 * k, sc.y], [sc.x + 40 + 8 * k, sc.y]]), 80);
      return until(p, (s) => s.camera.zoom > zoom0 * 1.3, 'a pinch zooms the scene');
    });
    console.log(`phone: pinch zoom ${zoom0} -> ${s.camera.zoom}`);
    const pageZoom = await p.evaluate(() => window.visualViewport.scale);
    assert.equal(pageZoom, 1, 'the page itself is not zoomed');
    await writeFile(join(SHOTS, 'phone-pinch.png'), await p.screenshot());
    await phone.close();
    assert.deepEqual(errors, []);
  }, { args: PHONE_DPR }));

test('a tablet and a projector look right', { timeout: 300_000 }, () =>
  withPage(async (page, base) => {
    const browser = page.context().browser();
    const tablet = await browser.newContext(TABLET);
    const t = await tablet.newPage();
    await t.goto(`${base}?preset=fig-3.4.15`);
    await ready(t);
    let s = await state(t);
    assert.equal(s.layout, 'Tablet');
    assert.ok(s.rects.play[3] - s.rects.play[1] >= 44, 'touch-sized buttons');
    await writeFile(join(SHOTS, 'tablet.png'), await t.screenshot());
    await tablet.close();

    const projector = await browser.newContext(PROJECTOR);
    const p = await projector.newPage();
    await p.goto(`${base}?preset=fig-4.2.1&present=1`);
    await ready(p);
    s = await state(p);
    assert.ok(s.present && s.layout === 'Wide', `presenter mode, wide (${s.layout})`);
    assert.ok(!s.rects['Copy link'], 'the expert panels are hidden');
    await writeFile(join(SHOTS, 'presenter.png'), await p.screenshot());
    await projector.close();
  }));

test('a keyboard-only walk: a parameter, then steering; the live region follows', { timeout: 300_000 }, () =>
  withPage(async (page, base) => {
    await page.goto(`${base}?preset=fig-4.2.1`);
    await ready(page);
    const s0 = await state(page);
    // Tab walks the page's own controls (preset, play, step, reset, speed, r, goal),
    // then the scene, whose Tab moves through the app's widgets; Shift+Tab leaves it.
    const focused = () => page.evaluate(() => document.activeElement && document.activeElement.id);
    console.log(`keyboard: focus at the start on ${JSON.stringify(await focused())}`);
    await page.keyboard.press('Tab');
    if ((await focused()) === 'sleigh_canvas') {
      await page.keyboard.press('Shift+Tab');
      assert.equal(await focused(), 'ctl-go', 'Shift+Tab leaves the scene');
      for (let k = 0; k < 10 && (await focused()) !== 'ctl-preset'; k++) await page.keyboard.press('Shift+Tab');
    }
    assert.equal(await focused(), 'ctl-preset');
    for (const id of ['ctl-play', 'ctl-step', 'ctl-reset', 'ctl-speed']) {
      await page.keyboard.press('Tab');
      assert.equal(await focused(), id);
    }
    for (let k = 0; k < 6; k++) await page.keyboard.press('ArrowRight');
    await page.waitForTimeout(300);
    const s1 = await state(page);
    assert.ok(s1.speed > s0.speed * 1.5, `the speed slider, by arrow keys (${s0.speed} -> ${s1.speed})`);
    await writeFile(join(SHOTS, 'keyboard-controls.png'), await page.screenshot());
    await page.keyboard.press('Tab'); // r
    await page.keyboard.press('Tab'); // goal x
    assert.equal(await focused(), 'ctl-goal-x');
    await page.keyboard.press('Control+A');
    await page.keyboard.type('4');
    await page.keyboard.press('Tab');
    await page.keyboard.press('Control+A');
    await page.keyboard.type('-3');
    await page.keyboard.press('Tab');
    assert.equal(await focused(), 'ctl-go');
    await page.keyboard.press('Enter');
    await page.waitForTimeout(400);
    const s2 = await state(page);
    assert.deepEqual(s2.steering && s2.steering.goal, [4, -3], 'steering to the typed goal');
    // A bad value is named by the control, and nothing changes.
    const problem = await page.evaluate(() => window.sleigh.page_command('speed', '1e9'));
    assert.match(problem, /^speed: a number from 0.1 to 1000/);
    // The live region says what the sleigh does as it turns.
    const said = new Set();
    for (let k = 0; k < 24 && said.size < 2; k++) {
      said.add(await page.evaluate(() => document.getElementById('sleigh-live').textContent));
      await page.waitForTimeout(500);
    }
    console.log('live region:', [...said]);
    assert.ok(said.size >= 2, `the live region changed (${[...said]})`);
  }));

test('a route of three waypoints, shift-clicked, is visited in order', { timeout: 480_000 }, () =>
  withPage(async (page, base) => {
    // At 1x while clicking, so the sleigh is where the route was laid out from.
    await page.goto(`${base}?preset=fig-4.2.1&follow=0`);
    await ready(page);
    // Each re-plan made whole within its sample, as the native UI tests make
    // them: spread over the page's frames (page.test.mjs times that), a plan
    // fell late on a loaded machine and the route took t = 212 to 477, once
    // more than 1,200.
    assert.equal(await page.evaluate(() => window.sleigh.page_command('plan_budget', '5000')), '');
    let s = await state(page);
    const at = worldToPage(s);
    const start = [s.x, s.y];
    const route = [[4, 2], [6, -2], [2, -5]].map(([dx, dy]) => [start[0] + dx, start[1] + dy]);
    // One click at a time, each seen by the app before the next (two clicks in
    // one of SwiftShader's slow frames would be one click).
    await page.keyboard.down('Shift');
    for (const [k, w] of route.entries()) {
      const p = at(w);
      await page.mouse.click(p.x, p.y);
      s = await until(page, (s) => (s.steering ? 1 + s.route.left : 0) >= k + 1, `waypoint ${k + 1} is taken`);
    }
    await page.keyboard.up('Shift');
    assert.equal(s.route.left, 2, `one goal and two waiting (${JSON.stringify(s.route)})`);
    // Then 64x (the + key doubles the speed).
    for (let k = 0; k < 6; k++) await page.keyboard.press('+');
    await writeFile(join(SHOTS, 'route.png'), await page.screenshot());
    // Polled on simulated time, not only the clock: a loaded machine runs 64x
    // slower (one local run needed more than 150 s of wall clock). The wait
    // ends when the route is done or t passes 1200; the wall-clock cap only
    // ends a stuck page.
    await page.waitForFunction(() => {
      const s = JSON.parse(window.sleigh.test_state());
      return s.route.reached >= 3 || s.t > 1200;
    }, null, { timeout: 360_000, polling: 500 }).catch(() => {});
    s = await state(page);
    console.log(`route: ${s.route.reached} of three waypoints reached by t = ${s.t.toFixed(0)}`);
    assert.equal(s.route.reached, 3, `three waypoints reached within t = 1200 (at t = ${s.t.toFixed(0)}: ${JSON.stringify(s.route)})`);
    assert.equal(s.route.left, 0);
  }));

test('a swimmer by link: the rotor turns, the speed settles on sleigh cycle\'s', { timeout: 480_000 }, () =>
  withPage(async (page, base) => {
    const SLEIGH = process.env.SLEIGH_BIN || join(process.env.CARGO_TARGET_DIR || 'target', 'debug', 'sleigh');
    // The rotor sleigh: its spoke turns with psi.
    await page.goto(`${base}?preset=rotor-sleigh`);
    await ready(page);
    const s0 = await state(page);
    let s = await until(page, (s) => Math.abs(s.psi - s0.psi) > 0.5, 'the rotor turns', 120_000);
    console.log(`swim: the rotor turned from psi ${s0.psi.toFixed(3)} to ${s.psi.toFixed(3)} by t = ${s.t.toFixed(2)}`);

    // The swimmer: the readout's cycle is sleigh cycle's, and the running mean settles on it.
    const cycle = JSON.parse(execFileSync(SLEIGH, ['cycle', '--preset', 'ellipse-swimmer']).toString());
    await page.goto(`${base}?preset=ellipse-swimmer&speed=50`);
    await ready(page);
    s = await until(page, (s) => s.swim && s.swim.mean_u !== undefined, 'the swim readout', 120_000);
    assert.ok(Math.abs(s.swim.mean_u - cycle.mean_u) <= 1e-6 * cycle.mean_u, `the readout's cycle ${s.swim.mean_u} is sleigh cycle's ${cycle.mean_u}`);
    s = await until(page, (s) => s.t > 200 && s.swim.live_mean_u !== null, 'the sleigh swims 200 s', 300_000);
    const live = s.swim.live_mean_u;
    console.log(`swim: at t = ${s.t.toFixed(0)} the mean u over the last period is ${live.toFixed(6)}; sleigh cycle's ${cycle.mean_u.toFixed(6)}`);
    assert.ok(Math.abs(live - cycle.mean_u) <= 0.01 * cycle.mean_u, `within 1%: ${live} against ${cycle.mean_u}`);
    await writeFile(join(SHOTS, 'swimmer.png'), await page.screenshot());
  }));

test('a swimmer is steered by a click: its gait\'s mean moves, the swing goes on', { timeout: 480_000 }, () =>
  withPage(async (page, base) => {
    await page.goto(`${base}?preset=ellipse-rudder&follow=0`);
    await ready(page);
    let s = await state(page);
    const at = worldToPage(s);
    const goal = [s.x + 3.5, s.y + 5.6];
    const p = at(goal);
    // Clicked until the app has the goal (a click in one of SwiftShader's slow
    // frames may go unseen), then 8x.
    for (let k = 0; k < 5 && !(s.steering && !s.steering.reached); k++) {
      await page.mouse.click(p.x, p.y);
      s = await until(page, (s) => s.steering !== null, 'the click sets a goal', 30_000).catch(() => s);
    }
    assert.ok(s.steering, 'the click set a goal');
    assert.equal(s.steering.lever, 'mode.driven.gait.mean');
    for (let k = 0; k < 3; k++) await page.keyboard.press('+');
    // Polled on simulated time: done when reached or t passes 300.
    let moved = 0;
    await page.waitForFunction(() => {
      const s = JSON.parse(window.sleigh.test_state());
      return (s.steering && s.steering.reached) || s.t > 300;
    }, null, { timeout: 360_000, polling: 500 }).catch(() => {});
    s = await state(page);
    moved = Math.abs(s.steering.command);
    console.log(`steer a swimmer: reached=${s.steering.reached} at t = ${s.t.toFixed(1)}, the gait's mean at ${s.steering.command}, ${s.steering.replans} re-plans, median ${s.steering.plan_ms_median.toFixed(1)} ms`);
    assert.ok(s.steering.reached, `the goal is reached by t = 300 (t = ${s.t})`);
    assert.ok(moved > 0.1 && moved <= 3, `the gait's mean moved within its bounds: ${s.steering.command}`);
    assert.ok(s.gait && s.gait[1] === 0.8, `the swing goes on: ${JSON.stringify(s.gait)}`);
    assert.equal(s.notice, null);
    await writeFile(join(SHOTS, 'steer-swimmer.png'), await page.screenshot());
  }));

test('a swimmer on a phone: the Mass tab has the gait controls', { timeout: 300_000 }, () =>
  withPage(async (page, base) => {
    let s;
    const phone = await page.context().browser().newContext(PHONE);
    const p = await phone.newPage();
    const errors = [];
    p.on('pageerror', (e) => errors.push(String(e)));
    await p.goto(`${base}?preset=ellipse-swimmer`);
    await ready(p);
    s = await state(p);
    s = await tapUntil(p, centre(s.rects['tab Mass']), (s) => s.drawer === 'Mass' && s.rects['swim by a gait'], 'the Mass tab opens the drawer');
    for (const c of ['gait mean', 'gait amplitude', 'gait period', 'gait phase']) assert.ok(s.rects[c], `${c} in the drawer`);
    await writeFile(join(SHOTS, 'phone-gait.png'), await p.screenshot());
    assert.deepEqual(errors, []);
    await phone.close();
  }, { args: PHONE_DPR }));
