// Where the page's main thread spends a frame while the map computes on
// the workers, for `make bench` (needs dist/ from `make web`: the deploy build's
// wasm-opt drops the function names a profile reads). A sampling profile of 4 s
// in headless Chromium (WebGL2 through SwiftShader, 1280×800); each sample
// counts once for each part on its stack, and the sums are divided by the
// frames drawn meanwhile. The target is the app's whole frame within 4 ms.

import { chromium } from 'playwright-core';
import { BACKENDS, COMMON, MAP_LINK, serve } from '../tests/browser/common.mjs';

const PARTS = {
  "all of the app's wasm": /^eframe::web::events::paint_and_schedule/,
  "the UI pass (egui, the app's panels and windows)": /^egui::context::Context::run_pass_dyn/,
  'of it, the side panel': /^chaplygin_sleigh::app::panel::panel/,
  'of it, the tool windows (the map)': /^chaplygin_sleigh::app::windows::ToolWindow::show/,
  'tessellation': /^egui::context::Context::tessellate/,
  'the paint and upload (wgpu over WebGL2)': /^eframe::web::app_runner::AppRunner::paint/,
  "the lab's frame (the advance, the pool's answers and jobs)": /^chaplygin_sleigh::lab::frame::/,
};

const server = await serve();
const base = `http://127.0.0.1:${server.address().port}/`;
const browser = await chromium.launch({ executablePath: '/usr/bin/chromium', args: [...COMMON, ...BACKENDS.webgl2.args] });
const frames = (page) => page.evaluate(() => JSON.parse(window.sleigh.test_state()).frames);
try {
  const page = await browser.newPage({ viewport: { width: 1280, height: 800 } });
  await page.goto(`${base}?${MAP_LINK}`);
  await page.waitForFunction(() => window.sleigh && (JSON.parse(window.sleigh.test_state() || '{}').map || {}).shown >= 16, null, { timeout: 120_000 });
  const cdp = await page.context().newCDPSession(page);
  await cdp.send('Profiler.enable');
  await cdp.send('Profiler.setSamplingInterval', { interval: 200 });
  const f0 = await frames(page);
  await cdp.send('Profiler.start');
  await page.waitForTimeout(4000);
  const { profile } = await cdp.send('Profiler.stop');
  const n = (await frames(page)) - f0;
  const parent = new Map();
  for (const node of profile.nodes) for (const c of node.children || []) parent.set(c, node.id);
  const byId = new Map(profile.nodes.map((node) => [node.id, node]));
  const ms = Object.fromEntries(Object.keys(PARTS).map((k) => [k, 0]));
  const dt = (profile.endTime - profile.startTime) / 1000 / profile.samples.length;
  for (const id of profile.samples) {
    const hit = new Set();
    for (let x = id; x !== undefined; x = parent.get(x)) {
      const name = byId.get(x).callFrame.functionName;
      for (const [k, re] of Object.entries(PARTS)) if (re.test(name)) hit.add(k);
    }
    for (const k of hit) ms[k] += dt;
  }
  if (ms["all of the app's wasm"] === 0) throw new Error('no function names in the profile: build dist/ with `make web`');
  for (const [part, total] of Object.entries(ms)) {
    console.log(`frame profile, while the map computes on the workers: ${part} ${(total / n).toFixed(2)} ms a frame (${n} frames in 4 s; target for the whole frame 4 ms)`);
  }
} finally {
  await browser.close();
  server.close();
}
