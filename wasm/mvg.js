// wasm/mvg.js - ES-module API of mvg in the browser (and node).
//
//   import { MVG } from './mvg.js';
//   const mvg = await MVG.load();                 // loads build/mvg_core.{mjs,wasm}
//   const scene = mvg.synth({ preset: 2, sigma: 1, seed: 1 });
//   const r = mvg.reconstruct(scene.tracks, { zeroSkew: false });
//   // r.K (Float64Array 9, row-major), r.Kstd {ku, s, pu, kv, pv}, r.cameras
//   // [{ok, R, t, C, rms, inliers}], r.points {ok: Uint8Array, X: Float64Array
//   // 3m, inliers: Int32Array m}, r.rms, r.report {...}, r.warnings [string],
//   // the robust verdicts r.inliers (Uint8Array, 1 per inlier observation),
//   // r.outliers [[view, track]], r.nOutliers, r.noisePx, r.thresholdPx,
//   // r.viewInliers (Int32Array)
//   const bad = injectMismatches(scene.tracks, 0.1, 7);  // test data
//   const t = mvg.parseTracks(text, 'mvg');      // or 'oxford' with files
//
// Tracks are {nViews, nTracks, obs: Float64Array of (view, track, x, y)
// quadruples}.  Errors are thrown as MvgError (an Error) with .status (the
// mvg status name, e.g. "MVG_EPARSE"), .code (its number) and a message.
// No pointer ever escapes: every call frees what it allocated.

const STAGES = ['input checks', 'projective reconstruction', 'cheiral LP',
  'K from the plane at infinity', 'plane search', 'projective to Euclidean LM',
  'Euclidean bundle'];
const KAN_STAGES = ['input checks', 'projective reconstruction (factorization)',
  'dual absolute quadric', 'Euclidean bundle'];

export class MvgError extends Error {
  constructor(status, code, message) {
    super(`${status}: ${message}`);
    this.name = 'MvgError';
    this.status = status;
    this.code = code;
  }
}

const H = 48; // header doubles of the reconstruct block (wasm/mvg_wasm.c)

export class MVG {
  constructor(mod) { this.m = mod; this.onProgress = null; }

  /** Load the module.  opts.moduleUrl overrides the glue location. */
  static async load(opts = {}) {
    const url = opts.moduleUrl || new URL('./build/mvg_core.mjs', import.meta.url).href;
    if (typeof process === 'object' && process.versions && process.versions.node) {
      // Emscripten 3.1.6's ES-module glue still uses require/__dirname in node.
      const { createRequire } = await import('node:module');
      const { fileURLToPath } = await import('node:url');
      const path = await import('node:path');
      if (typeof globalThis.require === 'undefined') globalThis.require = createRequire(url);
      if (typeof globalThis.__dirname === 'undefined') globalThis.__dirname = path.dirname(fileURLToPath(url));
    }
    const args = Object.assign({}, opts.moduleArgs || {});
    if (typeof process === 'object' && process.versions && process.versions.node && !args.wasmBinary) {
      const fs = await import('node:fs');
      const { fileURLToPath } = await import('node:url');
      args.wasmBinary = fs.readFileSync(fileURLToPath(new URL('./mvg_core.wasm', url)));
    }
    const create = (await import(url)).default;
    const mod = await create(args);
    return new MVG(mod);
  }

  static stageName(i, method) {
    return (method === 'factorization' ? KAN_STAGES : STAGES)[i] || `stage ${i}`;
  }

  _statusName(code) { return this.m.UTF8ToString(this.m._mvg_wasm_status_name(code)); }
  _err(code, fallback) {
    const msg = this.m.UTF8ToString(this.m._mvg_wasm_error()) || fallback || '';
    return new MvgError(this._statusName(code), code, msg);
  }
  _f64(ptr, n) { return new Float64Array(this.m.HEAPF64.buffer, ptr, n).slice(); }
  _block(ptr) { if (!ptr) throw new MvgError('MVG_ENOMEM', 2, 'out of memory'); return ptr >> 3; }

  /** Heap bytes in use by malloc (for leak checks). */
  heapUsed() { return this.m._mvg_wasm_heap_used(); }
  /** Size of the WebAssembly memory (bytes). */
  memorySize() { return this.m.HEAPU8.length; }

  /** Synthetic scene (Hartley Table 1 / 2). opts: preset 1|2 (2),
   *  views, points (preset's when absent), sigma (px), seed (1). */
  synth(opts = {}) {
    const m = this.m;
    const ptr = m._mvg_wasm_synth(opts.preset === 1 ? 1 : 2, opts.views | 0, opts.points | 0,
      opts.sigma === undefined ? -1 : +opts.sigma, opts.seed === undefined ? 1 : opts.seed | 0);
    const b = this._block(ptr);
    try {
      const hp = m.HEAPF64;
      const st = hp[b];
      if (st !== 0) throw this._err(st, 'scene generation failed');
      const n = hp[b + 1], p = hp[b + 2];
      let o = b + 12;
      const take = (k) => { const a = hp.slice(o, o + k); o += k; return a; };
      const K = hp.slice(b + 3, b + 12);
      const R = take(9 * n), t = take(3 * n), C = take(3 * n), X = take(3 * p);
      const obs = take(4 * n * p);
      return { K, R, t, C, X, tracks: { nViews: n, nTracks: p, obs } };
    } finally { m._mvg_wasm_free(ptr); }
  }

  /** Parse track text.  format 'mvg' (text is the file) or 'oxford' (text
   *  is the .nview-corners file and opts.corners an array of the corner
   *  files' texts, view order). */
  parseTracks(text, format = 'mvg', opts = {}) {
    const m = this.m, FS = m.FS;
    const dir = '/mvgparse';
    try { FS.mkdir(dir); } catch (e) { /* exists */ }
    const name = opts.name || (format === 'oxford' ? 'tracks' : 'tracks.tracks');
    const written = [];
    const put = (p, s) => { FS.writeFile(p, s); written.push(p); };
    let path;
    if (format === 'oxford') {
      const base = name.replace(/\.nview-corners$/, '');
      path = `${dir}/${base}.nview-corners`;
      put(path, text);
      (opts.corners || []).forEach((c, i) => put(`${dir}/${base}.${String(i).padStart(3, '0')}.corners`, c));
    } else {
      path = `${dir}/${name}`;
      put(path, text);
    }
    const len = m.lengthBytesUTF8(path) + 1;
    const sp = m._mvg_wasm_malloc(len);
    m.stringToUTF8(path, sp, len);
    const ptr = m._mvg_wasm_parse(sp, format === 'oxford' ? 1 : 0);
    m._mvg_wasm_free(sp);
    try {
      const b = this._block(ptr);
      const hp = m.HEAPF64;
      const st = hp[b];
      if (st !== 0) throw this._err(st, 'parse error');
      const nObs = hp[b + 3];
      return { nViews: hp[b + 1], nTracks: hp[b + 2], obs: hp.slice(b + 4, b + 4 + 4 * nObs) };
    } finally {
      if (ptr) m._mvg_wasm_free(ptr);
      written.forEach((p) => { try { FS.unlink(p); } catch (e) { /* gone */ } });
    }
  }

  /** Euclidean reconstruction from uncalibrated tracks.
   *  opts: method ('hartley' (default): Hartley §10; 'factorization':
   *  Kanatani's route - projective factorization, dual-absolute-quadric
   *  upgrade, bundle adjustment; with missing tracks its projective stage is
   *  Hartley's sequential one), zeroSkew, squarePixels, bundle (true),
   *  seed (1; also of stage 1's RANSAC), robust (true: gross mismatches are
   *  found and left out; false: every observation trusted),
   *  inlierThreshold (px, 0 = automatic: a multiple of the robust noise
   *  estimate), onProgress(stage, name) (return true to stop; the
   *  factorization route has stages 1 projective, 2 DAQ, 3 bundle).
   *  The result's verdicts: inliers[k] is 1 when observation k (of
   *  tracks.obs) is an inlier of the final model, 0 for an outlier or an
   *  observation of a view or track not estimated; outliers lists the
   *  [view, track] of the outliers (of estimated views and points);
   *  noisePx, thresholdPx are null when nothing was tested (robust false,
   *  or report.verdicts false: a route that trusts every observation). */
  reconstruct(tracks, opts = {}) {
    const m = this.m;
    const nObs = tracks.obs.length / 4;
    if (!Number.isInteger(nObs)) throw new MvgError('MVG_EINVAL', 1, 'obs length is not a multiple of 4');
    const method = opts.method === undefined ? 'hartley' : opts.method;
    if (method !== 'hartley' && method !== 'factorization')
      throw new MvgError('MVG_EINVAL', 1, `method '${method}': expected 'hartley' or 'factorization'`);
    const q = m._mvg_wasm_malloc(8 * tracks.obs.length);
    m.HEAPF64.set(tracks.obs, q >> 3);
    const cb = opts.onProgress || this.onProgress;
    m.onProgress = cb ? (s) => !!cb(s, MVG.stageName(s, method)) : null;
    const thr = opts.inlierThreshold === undefined ? 0 : +opts.inlierThreshold;
    if (!(thr >= 0 && thr <= 1e30))
      throw new MvgError('MVG_EINVAL', 1, `inlierThreshold ${opts.inlierThreshold}: expected a distance in pixels >= 0 (0: automatic)`);
    const robust = opts.robust !== false;
    const flags = (opts.zeroSkew ? 1 : 0) | (opts.squarePixels ? 2 : 0) | (method === 'factorization' ? 4 : 0);
    let ptr = 0;
    try {
      ptr = m._mvg_wasm_reconstruct(q, tracks.nViews | 0, tracks.nTracks | 0, nObs, flags,
        opts.bundle === false ? 0 : 1, opts.seed === undefined ? 1 : opts.seed | 0, cb ? 1 : 0,
        robust ? 1 : 0, thr);
    } finally { m._mvg_wasm_free(q); m.onProgress = null; }
    const b = this._block(ptr);
    try {
      const hp = m.HEAPF64;
      const st = hp[b];
      const warnings = [];
      const wbits = hp[b + 2] >>> 0;
      for (let bit = 1; bit && bit <= 0x80000000; bit = (bit << 1) >>> 0) {
        if (wbits & bit) warnings.push(m.UTF8ToString(m._mvg_wasm_warning_text(bit)));
        if (bit === 0x80000000) break;
      }
      const report = {
        status: this._statusName(st), stage: hp[b + 1], stageName: MVG.stageName(hp[b + 1], method),
        warningBits: wbits, workspaceBytes: hp[b + 39],
        pair: [hp[b + 19], hp[b + 20]], projectiveRms: [hp[b + 21], hp[b + 22]],
        projectiveIterations: hp[b + 23], viewsOk: hp[b + 24], pointsOk: hp[b + 25],
        lpRows: hp[b + 26], lpChosen: hp[b + 27], signConflicts: hp[b + 28],
        planesTried: hp[b + 29], planesPositiveDefinite: hp[b + 30], p2eCost: hp[b + 31],
        rmsStage5: hp[b + 32], rmsStage6: hp[b + 33], bundleIterations: hp[b + 34],
        bundleStatus: this._statusName(hp[b + 35]), kinfNullRatio: hp[b + 36],
        kWeakBits: hp[b + 37], finalCandidates: hp[b + 38], method,
        readmitted: hp[b + 46], verdicts: hp[b + 47] !== 0,
      };
      if (method === 'factorization') {
        report.daqPoor = hp[b + 40] !== 0;          // the DAQ start was poor (or failed)
        report.searched = hp[b + 41] !== 0;         // ... so the plane came from the cheiral search
        report.sequentialProjective = hp[b + 42] !== 0;  // missing tracks, or outliers removed as missing: Hartley's §6 stage
      }
      if (st !== 0) {
        const e = this._err(st, 'reconstruction failed');
        e.report = report; e.warnings = warnings;
        throw e;
      }
      const n = tracks.nViews | 0, p = tracks.nTracks | 0;
      const K = hp.slice(b + 5, b + 14);
      const sd = hp.slice(b + 14, b + 19);
      let o = b + H;
      const take = (k) => { const a = hp.slice(o, o + k); o += k; return a; };
      const vok = take(n), vrms = take(n), R = take(9 * n), t = take(3 * n), C = take(3 * n);
      const pok = take(p), X = take(3 * p);
      const viewInliers = Int32Array.from(take(n)), inliers = Uint8Array.from(take(nObs));
      const cameras = [];
      for (let i = 0; i < n; i++) {
        cameras.push({ ok: vok[i] !== 0, rms: vrms[i], R: R.slice(9 * i, 9 * i + 9),
          t: t.slice(3 * i, 3 * i + 3), C: C.slice(3 * i, 3 * i + 3), inliers: viewInliers[i] });
      }
      const outliers = [], pin = new Int32Array(p);
      for (let k = 0; k < nObs; k++) {
        const v = tracks.obs[4 * k], j = tracks.obs[4 * k + 1];
        if (inliers[k]) pin[j]++;
        else if (vok[v] && pok[j]) outliers.push([v, j]);
      }
      const tested = report.verdicts && robust;
      return {
        K, Kstd: { ku: sd[0], s: sd[1], pu: sd[2], kv: sd[3], pv: sd[4] },
        cameras, points: { ok: Uint8Array.from(pok), X, inliers: pin },
        rms: hp[b + 3], refView: hp[b + 4], report, warnings,
        inliers, outliers, nOutliers: outliers.length, viewInliers,
        noisePx: tested ? hp[b + 44] : null, thresholdPx: tested ? hp[b + 45] : null,
      };
    } finally { m._mvg_wasm_free(ptr); }
  }
}

/** The result as JSON text (plain arrays). */
export function resultToJSON(r) {
  return JSON.stringify({
    K: Array.from(r.K), Kstd: r.Kstd, rms: r.rms, refView: r.refView,
    cameras: r.cameras.map((c) => ({ ok: c.ok, rms: c.rms, R: Array.from(c.R), t: Array.from(c.t), C: Array.from(c.C), inliers: c.inliers })),
    points: Array.from({ length: r.points.ok.length }, (_, j) => (r.points.ok[j]
      ? [r.points.X[3 * j], r.points.X[3 * j + 1], r.points.X[3 * j + 2]] : null)),
    nOutliers: r.nOutliers, noisePx: r.noisePx, thresholdPx: r.thresholdPx, outliers: r.outliers,
    report: r.report, warnings: r.warnings,
  }, null, 1);
}

/** The estimated points (those with two inlier observations or more) and
 *  the camera centres as ASCII PLY. */
export function resultToPLY(r) {
  const v = [];
  for (let j = 0; j < r.points.ok.length; j++) {
    if (r.points.ok[j] && r.points.inliers[j] >= 2) v.push(`${r.points.X[3 * j]} ${r.points.X[3 * j + 1]} ${r.points.X[3 * j + 2]} 200 200 200`);
  }
  for (const c of r.cameras) if (c.ok) v.push(`${c.C[0]} ${c.C[1]} ${c.C[2]} 255 0 0`);
  return `ply\nformat ascii 1.0\nelement vertex ${v.length}\nproperty float x\nproperty float y\n` +
    `property float z\nproperty uchar red\nproperty uchar green\nproperty uchar blue\nend_header\n${v.join('\n')}\n`;
}

/** Test data: a copy of the tracks with each observation replaced, with
 *  probability `fraction`, by a uniform random point of its view's image
 *  box (the extent of the view's observations), as a tracker's gross
 *  mismatches.  Seeded (a 32-bit xorshift-multiply generator).  Returns
 *  {tracks, bad: Uint8Array (1 = replaced), n}. */
export function injectMismatches(tracks, fraction, seed = 1) {
  let s = (seed >>> 0) ^ 0x9e3779b9;
  const rnd = () => {
    s = (s + 0x6d2b79f5) >>> 0;
    let z = Math.imul(s ^ (s >>> 15), 1 | s);
    z = (z + Math.imul(z ^ (z >>> 7), 61 | z)) ^ z;
    return ((z ^ (z >>> 14)) >>> 0) / 4294967296;
  };
  const obs = Float64Array.from(tracks.obs), nObs = obs.length / 4;
  const lo = new Float64Array(2 * tracks.nViews).fill(Infinity), hi = new Float64Array(2 * tracks.nViews).fill(-Infinity);
  for (let k = 0; k < nObs; k++) {
    const v = obs[4 * k];
    for (let c = 0; c < 2; c++) {
      lo[2 * v + c] = Math.min(lo[2 * v + c], obs[4 * k + 2 + c]);
      hi[2 * v + c] = Math.max(hi[2 * v + c], obs[4 * k + 2 + c]);
    }
  }
  const bad = new Uint8Array(nObs);
  let n = 0;
  for (let k = 0; k < nObs; k++) {
    const v = obs[4 * k], u = rnd(), x = rnd(), y = rnd();
    if (u >= fraction) continue;
    obs[4 * k + 2] = lo[2 * v] + (hi[2 * v] - lo[2 * v]) * x;
    obs[4 * k + 3] = lo[2 * v + 1] + (hi[2 * v + 1] - lo[2 * v + 1]) * y;
    bad[k] = 1; n++;
  }
  return { tracks: { nViews: tracks.nViews, nTracks: tracks.nTracks, obs }, bad, n };
}
