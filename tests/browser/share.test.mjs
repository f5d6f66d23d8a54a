// Links and files in the real page (headless Chromium, WebGL2 through SwiftShader):
// a link's parameters are what the app runs; a malformed link opens the default
// with a notice and still draws; "Copy link" puts a link that parses back in the
// address bar; the JSON and CSV downloads agree with `sleigh run` on the JSON; the
// PNG download is the scene; a scenario file dropped on the canvas opens.

import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFile, mkdir, writeFile } from 'node:fs/promises';
import { execFileSync } from 'node:child_process';
import { join } from 'node:path';
import { chromium } from 'playwright-core';
import { PNG } from 'pngjs';
import { BACKENDS, COMMON, SHOTS as OUT, census, serve, state } from './common.mjs';

const SLEIGH = process.env.SLEIGH_BIN || join(process.env.CARGO_TARGET_DIR || 'target', 'debug', 'sleigh');
const ARGS = [...COMMON, ...BACKENDS.webgl2.args];
// The page (wasm32) and the native CLI compute with the same libm (sim::math),
// so the CSV is the CLI's, byte for byte; the largest difference is printed
// too, to say how far off a failure is.

async function open(page, url) {
  await page.goto(url);
  await page.waitForFunction(() => window.sleigh && JSON.parse(window.sleigh.test_state() || '{}').frames > 3, null, { timeout: 120_000 });
  return state(page);
}

async function click(page, s, name) {
  const r = s.rects[name];
  assert.ok(r, `the ${name} button is on screen (${Object.keys(s.rects)})`);
  await page.mouse.click((r[0] + r[2]) / 2, (r[1] + r[3]) / 2);
}

async function download(page, s, name) {
  const [d] = await Promise.all([page.waitForEvent('download', { timeout: 60_000 }), click(page, s, name)]);
  const path = join(OUT, d.suggestedFilename());
  await d.saveAs(path);
  return { path, name: d.suggestedFilename(), body: await readFile(path) };
}

/// Rows of numbers; the header separately.
function parseCsv(text) {
  const [header, ...rows] = text.trim().split('\n');
  return { header, rows: rows.map((l) => l.split(',').map(Number)) };
}

test('links and files in the page', { timeout: 300_000 }, async () => {
  const server = await serve();
  const base = `http://127.0.0.1:${server.address().port}/`;
  let browser;
  const errors = [];
  try {
    await mkdir(OUT, { recursive: true });
    browser = await chromium.launch({ executablePath: '/usr/bin/chromium', args: ARGS, timeout: 60_000 });
    const context = await browser.newContext({ viewport: { width: 1280, height: 800 }, acceptDownloads: true });
    const page = await context.newPage();
    page.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
    page.on('pageerror', (e) => errors.push(String(e)));
    // File choosers are intercepted from the start (enabling it only when the
    // button is clicked races with the page opening the chooser).
    const choosers = [];
    page.on('filechooser', (c) => choosers.push(c));

    // A link's parameters are the app's.
    let s = await open(page, `${base}?preset=fig-4.2.1&A=3&eps=0&p1=0.5&speed=4&zoom=25&follow=0&cx=1&cy=-2`);
    assert.equal(s.notice, null, `no notice (${s.notice})`);
    assert.equal(s.params.A, 3);
    assert.equal(s.params.eps, 0);
    assert.equal(s.initial.p1, 0.5);
    assert.equal(s.speed, 4);
    assert.deepEqual(s.camera, { center: [1, -2], zoom: 25, follow: false });
    assert.equal(s.preset, null, 'an edited preset');
    console.log('link opened: A', s.params.A, 'eps', s.params.eps, 'p1', s.initial.p1, 'speed', s.speed);

    // A malformed link: the default scenario, a notice naming the key, a drawn sleigh.
    s = await open(page, `${base}?A=-1&zoom=25`);
    assert.equal(s.preset, 'fig-3.4.15');
    assert.match(s.notice || '', /A: must be in \[1e-6, 1e6\], got -1/);
    console.log('malformed link notice:', s.notice);
    const { body } = census(PNG.sync.read(await page.screenshot()), 0);
    assert.ok(body > 2000, `the default sleigh is drawn (${body} body pixels)`);

    // Copy link: the address bar gets a link that parses back to the same values.
    s = await open(page, `${base}?preset=fig-4.4.1`);
    await page.keyboard.press('Space'); // pause: the view and the state stay put
    await page.waitForTimeout(200);
    s = await state(page);
    await click(page, s, 'Copy link');
    await page.waitForTimeout(300);
    s = await state(page);
    const search = await page.evaluate(() => window.location.search);
    assert.equal(search, `?${s.link}`, 'the address bar holds the link');
    assert.ok(s.copied_link.endsWith(search), s.copied_link);
    const q = new URLSearchParams(search);
    assert.equal(q.get('preset'), 'fig-4.4.1');
    assert.equal(Number(q.get('A')), s.params.A);
    assert.equal(Number(q.get('alpha')), s.params.alpha);
    const reopened = await open(page, `${base}${search}`);
    assert.equal(reopened.preset, 'fig-4.4.1');
    assert.deepEqual(reopened.params, s.params);
    assert.deepEqual(reopened.initial, s.initial);

    // JSON and CSV downloads: `sleigh run` on the JSON gives the CSV.
    s = await state(page);
    const json = await download(page, s, 'JSON');
    const csv = await download(page, s, 'CSV');
    assert.equal(json.name, 'sleigh-fig-4.4.1.json');
    const cli = execFileSync(SLEIGH, ['run', json.path], { maxBuffer: 1 << 28 }).toString();
    const a = parseCsv(csv.body.toString());
    const b = parseCsv(cli);
    assert.equal(a.header, b.header);
    assert.equal(a.rows.length, b.rows.length);
    assert.ok(a.rows.length > 100, `${a.rows.length} rows`);
    let worst = 0, identical = 0;
    for (let i = 0; i < a.rows.length; i++) {
      if (a.rows[i].join() === b.rows[i].join()) identical++;
      for (let j = 0; j < a.rows[i].length; j++) {
        const [x, y] = [a.rows[i][j], b.rows[i][j]];
        worst = Math.max(worst, Math.abs(x - y) / Math.max(1, Math.abs(y)));
      }
    }
    console.log(`CSV: ${a.rows.length} rows, ${identical} identical to sleigh run's, largest relative difference ${worst.toExponential(2)}`);
    assert.equal(csv.body.toString(), cli, `the page's CSV is sleigh run's, byte for byte (largest relative difference ${worst})`);

    // PNG: the scene, as an image.
    const png = await download(page, s, 'PNG');
    const img = PNG.sync.read(png.body);
    const scene = s.rects.A ? 1280 - Math.ceil(s.rects.A[2]) : 0;
    console.log(`PNG: ${img.width}x${img.height}`);
    assert.ok(img.width > 0.6 * scene && img.height > 300, `the scene's size (${img.width}x${img.height})`);

    const dropped = execFileSync(SLEIGH, ['show', '--preset', 'fig-4.2.6']).toString();
    // Open… picks a file; a bad one is refused with the command line's message
    // and the scenario stays.
    const bad = join(OUT, 'bad.json');
    await writeFile(bad, dropped.replace(/"A": [0-9.]+/, '"A": -1'));
    let cliMessage = '';
    try {
      execFileSync(SLEIGH, ['run', bad], { stdio: 'pipe' });
    } catch (e) {
      cliMessage = e.stderr.toString().trim();
    }
    assert.match(cliMessage, /params\.A: must be in/, `the CLI refuses it (${cliMessage})`);
    await click(page, s, 'Open');
    for (let k = 0; k < 100 && choosers.length === 0; k++) await page.waitForTimeout(100);
    assert.equal(choosers.length, 1, 'Open… shows the file chooser');
    const chooser = choosers[0];
    await chooser.setFiles(bad);
    await page.waitForFunction(() => JSON.parse(window.sleigh.test_state()).notice !== null, null, { timeout: 20_000 });
    s = await state(page);
    console.log(`a bad file: the page says "${s.notice}", the CLI "${cliMessage}"`);
    assert.ok(cliMessage.endsWith(s.notice.replace(/^bad\.json: /, '')), 'the same message as the CLI');
    assert.equal(s.preset, 'fig-4.4.1', 'the scenario stays');
    // A scenario file dropped on the canvas opens (here: fig-4.2.6's JSON from the CLI).
    await page.evaluate((text) => {
      const canvas = document.getElementById('sleigh_canvas');
      const dt = new DataTransfer();
      dt.items.add(new File([text], 'mine.json', { type: 'application/json' }));
      for (const type of ['dragenter', 'dragover', 'drop']) {
        canvas.dispatchEvent(new DragEvent(type, { dataTransfer: dt, bubbles: true, cancelable: true }));
      }
    }, dropped);
    await page.waitForFunction(() => JSON.parse(window.sleigh.test_state()).preset === 'fig-4.2.6', null, { timeout: 20_000 });
    s = await state(page);
    assert.equal(s.file_status, 'opened mine.json');

    assert.deepEqual(errors, [], 'no console errors');
  } finally {
    if (browser) await browser.close();
    server.close();
  }
});
