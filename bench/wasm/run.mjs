// Times the wasm32 build of the core under Node: node run.mjs PATH.wasm
import { readFileSync } from 'node:fs';
import { performance } from 'node:perf_hooks';

const bytes = readFileSync(process.argv[2]);
const { instance } = await WebAssembly.instantiate(bytes, {});
const { run_fig_3_4_14, rhs_loop, map_cells, panel_foil } = instance.exports;

const best = (f, reps) => {
  let t = Infinity, out;
  for (let i = 0; i < reps; i++) {
    const t0 = performance.now();
    out = f();
    t = Math.min(t, performance.now() - t0);
  }
  return [t / 1000, out];
};
// --smoke: one short pass, to prove the core runs on wasm32 (used by `make test`).
const smoke = process.argv.includes('--smoke');
const n = smoke ? 10_000 : 2_000_000;
rhs_loop(10000);
const [rhsSeconds] = best(() => rhs_loop(n), smoke ? 1 : 5);
const [runSeconds, evaluations] = best(() => run_fig_3_4_14(), smoke ? 1 : 7);
if (!(evaluations > 0)) {
  console.error(`wasm32 run failed: ${evaluations}`);
  process.exit(1);
}
// The map's coarse level: a few seconds, so not in the smoke pass.
let mapCellsPerSecond = null;
if (!smoke) {
  const [mapSeconds, cells] = best(() => map_cells(), 1);
  if (!(cells > 0)) {
    console.error(`wasm32 map failed: ${cells}`);
    process.exit(1);
  }
  mapCellsPerSecond = cells / mapSeconds;
}
let chord = 3;
const [panelSeconds, f22] = best(() => panel_foil((chord += 1e-3)), smoke ? 1 : 10);
if (!(f22 > 0)) {
  console.error(`wasm32 panel method failed: ${f22}`);
  process.exit(1);
}
console.log(JSON.stringify({ rhs_per_second: n / rhsSeconds, run_seconds: runSeconds, evaluations, map_cells_per_second: mapCellsPerSecond, panel_ms: panelSeconds * 1e3 }));
