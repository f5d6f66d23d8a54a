// The page's own figures for `make bench` (needs dist/ from `make web`): the
// first frame after navigation in headless Chromium (median of 5 loads), and the
// frames per second of the default preset at 1× at 1280×800, unthrottled and
// with the CPU throttled 4× (a phone-class CPU). SwiftShader rasterises on the
// CPU in the GPU process, which Chromium's throttling does not slow: the
// throttled figure is the app's own work (simulation, UI, WebGL2 calls) slowed
// 4× plus SwiftShader's drawing at full speed, on the same 2 cores. For scale it
// also prints what a bare WebGL2 canvas of that size does with one blended
// full-screen triangle a frame.

import { chromium } from 'playwright-core';
import { BACKENDS, COMMON, serve } from '../tests/browser/common.mjs';

const server = await serve();
const base = `http://127.0.0.1:${server.address().port}/`;
const browser = await chromium.launch({ executablePath: '/usr/bin/chromium', args: [...COMMON, ...BACKENDS.webgl2.args] });
const frames = (page) => page.evaluate(() => (window.sleigh ? JSON.parse(window.sleigh.test_state() || '{}').frames || 0 : 0));

async function firstFrame() {
  const page = await browser.newPage({ viewport: { width: 1280, height: 800 } });
  const t0 = Date.now();
  await page.goto(base);
  await page.waitForFunction(() => window.sleigh && JSON.parse(window.sleigh.test_state() || '{}').frames >= 1, null, { polling: 'raf', timeout: 120_000 });
  const ms = Date.now() - t0;
  await page.close();
  return ms;
}

async function throttledFps(rate, seconds = 6) {
  const page = await browser.newPage({ viewport: { width: 1280, height: 800 } });
  const cdp = await page.context().newCDPSession(page);
  await cdp.send('Emulation.setCPUThrottlingRate', { rate });
  await page.goto(base);
  await page.waitForFunction(() => window.sleigh && JSON.parse(window.sleigh.test_state() || '{}').frames > 10, null, { timeout: 120_000 });
  await page.waitForTimeout(1000);
  const f0 = await frames(page);
  const t0 = Date.now();
  await page.waitForTimeout(seconds * 1000);
  const fps = ((await frames(page)) - f0) / ((Date.now() - t0) / 1000);
  await page.close();
  return fps;
}

/// Frames per second of a bare 1280×800 WebGL2 canvas drawing one blended full-screen triangle a frame.
async function bareCanvasFps() {
  const page = await browser.newPage({ viewport: { width: 1280, height: 800 } });
  await page.setContent('<canvas id=c width=1280 height=800 style="position:absolute;inset:0"></canvas>');
  const fps = await page.evaluate(() => new Promise((done) => {
    const gl = document.getElementById('c').getContext('webgl2');
    const shader = (type, src) => { const s = gl.createShader(type); gl.shaderSource(s, src); gl.compileShader(s); return s; };
    const p = gl.createProgram();
    gl.attachShader(p, shader(gl.VERTEX_SHADER, '#version 300 es\nvoid main(){vec2 q=vec2(float(gl_VertexID%2),float(gl_VertexID/2))*4.0-1.0;gl_Position=vec4(q,0,1);}'));
    gl.attachShader(p, shader(gl.FRAGMENT_SHADER, '#version 300 es\nprecision highp float;out vec4 o;void main(){o=vec4(0.1,0.2,0.3,0.5);}'));
    gl.linkProgram(p);
    gl.useProgram(p);
    gl.enable(gl.BLEND);
    let n = 0;
    const t0 = performance.now();
    const frame = () => {
      gl.clear(gl.COLOR_BUFFER_BIT);
      gl.drawArrays(gl.TRIANGLES, 0, 3);
      n++;
      if (performance.now() - t0 < 3000) requestAnimationFrame(frame); else done(n / 3);
    };
    requestAnimationFrame(frame);
  }));
  await page.close();
  return fps;
}

try {
  await firstFrame(); // warm the disk cache and Chromium's code cache
  const loads = [];
  for (let k = 0; k < 5; k++) loads.push(await firstFrame());
  loads.sort((a, b) => a - b);
  console.log(`page: first frame after navigation ${loads[2]} ms median (${loads.join(', ')} ms; target 1200 ms)`);
  console.log(`page: a bare 1280x800 WebGL2 canvas with one blended full-screen triangle: ${(await bareCanvasFps()).toFixed(1)} frames/s`);
  for (const rate of [1, 4]) {
    const fps = await throttledFps(rate);
    console.log(`page: default preset at 1x, 1280x800, CPU throttled ${rate}x: ${fps.toFixed(1)} frames/s${rate === 4 ? ' (target 30)' : ''}`);
  }
} finally {
  await browser.close();
  server.close();
}
