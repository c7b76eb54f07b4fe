// A Web Worker for ballpass's long jobs (the full sweep, the bifurcation diagram): the same
// wasm module, one job per worker. The page posts a job as JSON text; the worker posts
// {progress, total} as it goes and {result} (JSON text) or {error} at the end.
import init, { worker_run } from './ballpass.js';

const ready = init();
self.onmessage = async (event) => {
  try {
    await ready;
    const result = worker_run(event.data, (done, total) => self.postMessage({ progress: done, total }));
    self.postMessage({ result });
  } catch (e) {
    self.postMessage({ error: String(e) });
  }
};
