// Work off the main thread: the simulation core alone (sleigh_worker.wasm, no
// egui, no wgpu) runs the jobs the page posts, { id, job } with job a cells::Job
// as JSON (a batch of a map's cells, an orbit's column, or a step of the
// ensemble members it keeps), and posts back { id, answer, memory, ms } (an
// ArrayBuffer, handed over, not copied, the worker's wasm memory in bytes, and
// the job's milliseconds) or { id, error }. Jobs run in the order they come.
// Loading fails loudly: the first message then answers { id, error }, and the
// page falls back to computing in the frame.
const ready = fetch('sleigh_worker.wasm')
  .then((r) => (r.ok ? r.arrayBuffer() : Promise.reject(new Error(`sleigh_worker.wasm: HTTP ${r.status}`))))
  .then((b) => WebAssembly.instantiate(b, {}))
  .then((r) => r.instance.exports);
// The page hands out jobs once a worker says it is ready; a failed load is
// said at once (and answered on any message).
ready.then(
  () => self.postMessage({ ready: true }),
  (err) => self.postMessage({ error: `the worker failed to load: ${err}` }),
);
const utf8 = new TextEncoder();
const text = new TextDecoder();

self.onmessage = async (e) => {
  const { id, job } = e.data;
  try {
    const x = await ready;
    const started = performance.now();
    const bytes = utf8.encode(job);
    const ptr = x.alloc(bytes.length);
    new Uint8Array(x.memory.buffer, ptr, bytes.length).set(bytes);
    const failed = x.run(ptr, bytes.length);
    x.dealloc(ptr, bytes.length);
    const answer = new Uint8Array(x.memory.buffer, x.answer_ptr(), x.answer_len()).slice();
    if (failed) {
      self.postMessage({ id, error: text.decode(answer) });
    } else {
      const ms = performance.now() - started;
      self.postMessage({ id, answer: answer.buffer, memory: x.memory.buffer.byteLength, ms }, [answer.buffer]);
    }
  } catch (err) {
    self.postMessage({ id, error: `the worker failed: ${err}` });
  }
};
