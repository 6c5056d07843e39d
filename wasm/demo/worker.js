// Runs mvg in a Web Worker: {cmd: 'synth'|'parse'|'reconstruct', ...} in,
// {type: 'progress'|'result'|'error', ...} out.
import { MVG, resultToJSON, resultToPLY, injectMismatches } from './lib/mvg.js';

const ready = MVG.load();
self.onmessage = async (ev) => {
  const msg = ev.data;
  try {
    const mvg = await ready;
    let tracks, truth = null, bad = null;
    if (msg.cmd === 'synth') {
      const s = mvg.synth(msg.options);
      tracks = s.tracks;
      truth = { K: Array.from(s.K) };
      if (msg.options.mismatches > 0) {   // a tracker's gross mismatches
        const j = injectMismatches(tracks, msg.options.mismatches / 100, msg.options.seed);
        tracks = j.tracks; bad = j.bad; truth.injected = j.n;
      }
    } else {
      tracks = mvg.parseTracks(msg.text, msg.format, { name: msg.name, corners: msg.corners });
    }
    self.postMessage({ type: 'progress', stage: 0, name: `input: ${tracks.nViews} views, ${tracks.nTracks} tracks, ${tracks.obs.length / 4} observations` });
    const t0 = performance.now();
    const r = mvg.reconstruct(tracks, {
      method: msg.method, zeroSkew: msg.zeroSkew, squarePixels: msg.squarePixels,
      robust: msg.robust, inlierThreshold: msg.inlierThreshold,
      onProgress: (stage, name) => { self.postMessage({ type: 'progress', stage, name }); return false; },
    });
    const ms = performance.now() - t0;
    self.postMessage({ type: 'result', truth, ms, json: resultToJSON(r), ply: resultToPLY(r),
      obs: tracks.obs, inliers: r.inliers, bad });
  } catch (e) {
    self.postMessage({ type: 'error', status: e.status || 'Error', message: e.message });
  }
};
