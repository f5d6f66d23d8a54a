import { state, withPage } from './common.mjs';
const link = process.argv[2];
await withPage(async (page, base) => {
  await page.goto(`${base}?${link}`);
  await page.waitForFunction(() => window.sleigh && JSON.parse(window.sleigh.test_state() || '{}').frames > 20, null, { timeout: 120000 });
  const cdp = await page.context().newCDPSession(page);
  await cdp.send('Profiler.enable');
  await cdp.send('Profiler.setSamplingInterval', { interval: 200 });
  await cdp.send('Profiler.start');
  const s0 = await state(page);
  await page.waitForTimeout(4000);
  const s1 = await state(page);
  const { profile } = await cdp.send('Profiler.stop');
  const byId = new Map(profile.nodes.map((n) => [n.id, n]));
  const self = new Map();
  const dt = profile.timeDeltas;
  profile.samples.forEach((id, i) => {
    const n = byId.get(id);
    const name = `${n.callFrame.functionName || '(anon)'} ${n.callFrame.url.split('/').pop()}`;
    self.set(name, (self.get(name) || 0) + (dt[i] || 0));
  });
  const total = [...self.values()].reduce((a, b) => a + b, 0);
  const frames = s1.frames - s0.frames;
  console.log(`frames ${frames}, total sampled ${(total / 1000).toFixed(0)} ms, app_cpu ${s1.app_cpu_ms}`);
  [...self.entries()].sort((a, b) => b[1] - a[1]).slice(0, 40).forEach(([k, v]) => console.log(`${(v / 1000 / frames).toFixed(3)} ms/frame  ${k.slice(0, 120)}`));
});
