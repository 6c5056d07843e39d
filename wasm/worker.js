// wasm/worker.js - the module Web Worker behind createWorker() (mvg.js).
import { MVG, serveWorker } from './mvg.js';

serveWorker((fn) => { self.onmessage = (e) => fn(e.data); }, (m) => self.postMessage(m), () => MVG.load());
