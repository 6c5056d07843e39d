// wasm/worker-node.js - the worker_threads Worker behind node.js's createWorker().
import { parentPort, workerData } from 'node:worker_threads';
import { MVG, serveWorker } from './node.js';

serveWorker((fn) => parentPort.on('message', fn), (m) => parentPort.postMessage(m),
  () => MVG.load({ wasmPath: workerData && workerData.wasmPath }));
