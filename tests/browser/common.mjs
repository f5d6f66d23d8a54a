// What the page tests share: a static server for dist/, Chromium's flags per
// graphics backend, and the app's test hook.

import assert from 'node:assert/strict';
import { createServer } from 'node:http';
import { mkdir, readFile } from 'node:fs/promises';
import { extname, join, normalize } from 'node:path';
import { tmpdir } from 'node:os';
import { chromium } from 'playwright-core';

export const DIST = new URL('../../dist/', import.meta.url).pathname;
export const SHOTS = process.env.SLEIGH_SHOTS || join(tmpdir(), 'sleigh-shots');
/// Issue 29's map, the link its targets are timed on: the map test and the
/// frame benchmarks open it.
export const MAP_LINK = 'preset=fig-3.4.15&view=map&map_x=alpha:-3.14:3.14&map_y=a:-1:1&map_observe=net&map_t=200';
const TYPES = { '.html': 'text/html', '.js': 'text/javascript', '.wasm': 'application/wasm', '.svg': 'image/svg+xml', '.css': 'text/css' };
export const COMMON = ['--headless', '--no-sandbox', '--disable-quic', '--no-first-run', '--disable-background-networking',
  '--disable-component-update', '--disable-sync', '--window-size=1280,800'];
export const BACKENDS = {
  webgpu: { args: ['--enable-unsafe-webgpu', '--enable-features=Vulkan', '--use-vulkan=swiftshader', '--use-angle=vulkan',
    '--use-webgpu-adapter=swiftshader'], expect: /WebGpu/i },
  webgl2: { args: ['--disable-gpu', '--use-angle=swiftshader', '--enable-unsafe-swiftshader'], expect: /Gl/i },
};

/// Serves dist/ on a free port of 127.0.0.1.
export function serve() {
  const server = createServer(async (req, res) => {
    try {
      const path = normalize(decodeURIComponent(new URL(req.url, 'http://x').pathname)).replace(/^(\.\.[/\\])+/, '');
      const file = join(DIST, path.endsWith('/') ? path + 'index.html' : path);
      const body = await readFile(file);
      res.writeHead(200, { 'content-type': TYPES[extname(file)] || 'application/octet-stream' });
      res.end(body);
    } catch {
      res.writeHead(404);
      res.end('not found');
    }
  });
  return new Promise((resolve) => server.listen(0, '127.0.0.1', () => resolve(server)));
}

/// Runs `body(page, base)` in a fresh headless Chromium (WebGL2 through
/// SwiftShader, 1280×800) on a server for dist/ at `base`, then checks that the
/// page raised no errors; the browser and the server are closed either way.
/// `args`: more Chromium flags (a device scale factor, say).
export async function withPage(body, { args = [] } = {}) {
  const server = await serve();
  const base = `http://127.0.0.1:${server.address().port}/`;
  let browser;
  const errors = [];
  try {
    await mkdir(SHOTS, { recursive: true });
    browser = await chromium.launch({ executablePath: '/usr/bin/chromium', args: [...COMMON, ...BACKENDS.webgl2.args, ...args], timeout: 60_000 });
    const page = await (await browser.newContext({ viewport: { width: 1280, height: 800 } })).newPage();
    page.on('pageerror', (e) => errors.push(String(e)));
    await body(page, base);
    assert.deepEqual(errors, []);
  } finally {
    if (browser) await browser.close();
    server.close();
  }
}

/// The app's state as its test hook builds it when asked, between frames.
export async function state(page) {
  return JSON.parse(await page.evaluate(() => (window.sleigh ? window.sleigh.test_state() : '{}')) || '{}');
}

/// Pixels of each kind in a screenshot, right of the side panel.
export function census(png, left) {
  let blade = 0, body = 0, mass = 0;
  for (let y = 0; y < png.height; y++) {
    for (let x = left; x < png.width; x++) {
      const i = (y * png.width + x) * 4;
      const [r, g, b] = [png.data[i], png.data[i + 1], png.data[i + 2]];
      if (r > 200 && g > 160 && b < 140) blade++;
      else if (r > 190 && g < 130 && b < 130) mass++;
      else if (b > 80 && b > g + 25 && g > r + 10 && g < 150) body++;
    }
  }
  return { blade, body, mass };
}
