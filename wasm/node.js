// wasm/node.js - the mvg-wasm package's node entry: everything of mvg.js,
// with MVG.load reading build/mvg_core.wasm from disk and createWorker
// running a worker_threads Worker (worker-node.js).  Writes nothing to
// globalThis.
import { readFile } from 'node:fs/promises';
import { Worker } from 'node:worker_threads';
import { MVG as CoreMVG, MvgWorker, MvgError, STATUS } from './mvg.js';

export * from './mvg.js';

export class MVG extends CoreMVG {
  /** As mvg.js's load; without opts.wasmBinary the bytes are read from
   *  opts.wasmPath (a path or file: URL; default build/mvg_core.wasm of
   *  this package). */
  static async load(opts = {}) {
    const o = Object.assign({}, opts);
    if (!o.wasmBinary && !(o.moduleArgs && o.moduleArgs.wasmBinary))
      o.wasmBinary = await readFile(o.wasmPath || new URL('./build/mvg_core.wasm', import.meta.url));
    return super.load(o);
  }
}

/** A worker_threads Worker running worker-node.js (opts.wasmPath as for
 *  MVG.load).  Call terminate() when done: a live worker keeps node running. */
export function createWorker(opts = {}) {
  const wasmPath = opts.wasmPath ? String(opts.wasmPath) : undefined;
  return new MvgWorker(() => {
    const w = new Worker(new URL('./worker-node.js', import.meta.url), { workerData: { wasmPath } });
    return {
      post: (m) => w.postMessage(m),
      listen: (onMessage, onError) => {
        w.on('message', onMessage);
        w.on('error', (e) => onError(new MvgError('MVG_EIO', STATUS.MVG_EIO, `worker failed: ${e.message}`)));
        w.on('exit', (code) => { if (code !== 0) onError(new MvgError('MVG_EIO', STATUS.MVG_EIO, `worker exited with code ${code}`)); });
      },
      terminate: () => { w.terminate(); },
    };
  });
}
