// wasm/mvg.js - the mvg-wasm package's environment-neutral entry (the
// browser's; node's is node.js, which adds the file loading and
// worker_threads).  No node: import is reachable from here and nothing is
// written to globalThis.  Types: mvg.d.ts.
//
//   import { MVG, createWorker, resultToJSON } from 'mvg-wasm';
//   const mvg = await MVG.load();                 // build/mvg_core.wasm beside the glue
//   const scene = mvg.synth({ preset: 2, sigma: 1, seed: 1 });
//   const r = mvg.reconstruct(scene.tracks, { squarePixels: true });   // blocks
//   // r.K (Float64Array 9, row-major), r.Kstd {ku, s, pu, kv, pv} (null
//   // when the bundle gave none), r.cameras [{ok, R, t, C, rms, inliers}],
//   // r.points {ok: Uint8Array, X: Float64Array 3m, inliers: Int32Array m},
//   // r.rms, r.report {...}, r.warnings [string], r.calibrationModel
//   // ("full", "zero-skew", ...), r.calibration (the
//   // model chosen or forced, why, each candidate's figures, ambiguity),
//   // the robust verdicts
//   // r.inliers (Uint8Array, 1 per inlier observation), r.outliers
//   // [[view, track]], r.nOutliers, r.noisePx, r.thresholdPx, r.viewInliers
//   const w = createWorker();                     // the same calls, async, in a Worker
//   const r2 = await w.reconstruct(scene.tracks, { onProgress: (s, name) => ... });
//   w.addEventListener('progress', (e) => e.detail.stage);
//   const json = resultToJSON(r2);                // docs/model.schema.json, as `mvg reconstruct`
//   const t = mvg.parseTracks(text, 'mvg');      // or 'oxford' with files
//
// Tracks are {nViews, nTracks, obs: Float64Array of (view, track, x, y)
// quadruples}.  Errors are thrown as MvgError (an Error) with .status (the
// mvg status name, e.g. "MVG_EPARSE"), .code (its number) and a message.
// No pointer ever escapes: every call frees what it allocated.

import createMvgModule from './build/mvg_core.mjs';

const STAGES = ['input checks', 'projective reconstruction', 'cheiral LP',
  'K from the plane at infinity', 'plane search', 'projective to Euclidean LM',
  'Euclidean bundle'];
const KAN_STAGES = ['input checks', 'projective reconstruction (factorization)',
  'dual absolute quadric', 'Euclidean bundle'];

/** The mvg status codes (include/mvg/core.h), name -> number. */
export const STATUS = Object.freeze({ MVG_OK: 0, MVG_EINVAL: 1, MVG_ENOMEM: 2, MVG_ESINGULAR: 3,
  MVG_ENOTPD: 4, MVG_EDEGENERATE: 5, MVG_ENOCONV: 6, MVG_EINFEASIBLE: 7, MVG_EUNBOUNDED: 8,
  MVG_ECALLBACK: 9, MVG_ENONFINITE: 10, MVG_EIO: 11, MVG_EPARSE: 12, MVG_EUNSUPPORTED: 13 });

export class MvgError extends Error {
  constructor(status, code, message) {
    super(`${status}: ${message}`);
    this.name = 'MvgError';
    this.status = status;
    this.code = code;
    this.detail = message;   // the message without the status prefix
  }
}

// The reconstruct block (wasm/mvg_wasm.c): 50 header doubles, then the
// calibration section at CAL (its first slot: where the arrays start).
const CAL = 50;
const C = { NMODELS: 1, ALTMAX: 2, MODEL: 3, INDEX: 4, REASON: 5, PP0: 6, PP1: 7, PP_SRC: 8,
  NO_SELECTION: 9, NAME: 10, AMBIGUOUS: 11, BEST_COST: 12, NALT: 13, N: 16 };
const KC = { FLAGS: 0, TRIED: 1, STATUS: 2, BA_STATUS: 3, NFIXED: 4, NOBS: 5, COST: 6, RMS: 7, SIGMA: 8,
  CHI2: 9, CHI2_LIMIT: 10, REL_SD: 11, CORR_EIG: 12, DETERMINED: 13, NAME: 14, WEAK_TEXT: 15,
  WEAK_DIR: 16, K: 21, SD: 30, VERDICT: 35, VERDICT_TEXT: 36, IMPLAUSIBLE: 37, PLAUSIBLE_TEXT: 38,
  ASPECT: 39, SKEW_RATIO: 40, FIELD: 41, PP_OFFSET: 42, CHI2_REF: 43, N: 44 };
const AC = { K: 0, COST: 9, RMS: 10, BEHIND: 11, IMPLAUSIBLE: 12, PLAUSIBLE_TEXT: 13, N: 14 };
// option bits of mvg_wasm_reconstruct's flags
const F_ZERO_SKEW = 1, F_SQUARE_PIXELS = 2, F_FACTORIZATION = 4, F_FULL_K = 8, F_FIXED_PP = 16;
// the words of model.json's "calibration" block (src/io/model_io.c,
// write_calib_block): why the model, where the held principal point came from
const CALIB_REASONS = ['forced by the options', 'the richest plausible model whose K the data determine',
  "K weakly determined, but a further model's cost increase over the reference exceeds chi^2_0.99",
  'the last accepted model of the ladder (K still weakly determined)',
  "K weakly determined, and the next model's run failed",
  'no model of the ladder converged to a plausible K: the last one with a result'];
const CALIB_NO_SELECTION = 'no selection: the factorization route estimates the K its options give ' +
  '(the full K unless constrained)';
const PP_SOURCES = ['none', 'given', 'image centre', "centre of the observations' bounding box"];
const K_NAMES = ['k_u', 'skew', 'p_u', 'k_v', 'p_v'];
const RECONSTRUCT_OPTIONS = ['method', 'zeroSkew', 'squarePixels', 'fullK', 'principalPoint', 'bundle',
  'seed', 'robust', 'inlierThreshold', 'onProgress'];
const invalid = (msg) => new MvgError('MVG_EINVAL', STATUS.MVG_EINVAL, msg);

// a model's constraints (MVG_RECON_ZERO_SKEW, SQUARE_PIXELS, FIXED_PU,
// FIXED_PV of mvg/recon.h; FIXED_PP both) and the K entries (k_u, s, p_u,
// k_v, p_v) they leave free
const M_ZERO_SKEW = 1, M_SQUARE_PIXELS = 2, M_FIXED_PU = 8, M_FIXED_PV = 16, M_FIXED_PP = M_FIXED_PU | M_FIXED_PV;
const M_ZS_SQ = M_ZERO_SKEW | M_SQUARE_PIXELS;
// ladder index of a model's flags (model 3 holds p_u or p_v, the weak one)
const ladderIndex = (fl) => fl === 0 ? 0 : fl === M_ZERO_SKEW ? 1 : fl === M_ZS_SQ ? 2 :
  fl === (M_ZS_SQ | M_FIXED_PU) || fl === (M_ZS_SQ | M_FIXED_PV) ? 3 : fl === (M_ZS_SQ | M_FIXED_PP) ? 4 : -1;
const freeEntries = (fl) => K_NAMES.filter((_, k) => !((k === 1 && (fl & M_ZERO_SKEW)) ||
  (k === 0 && (fl & M_SQUARE_PIXELS)) || (k === 2 && (fl & M_FIXED_PU)) || (k === 4 && (fl & M_FIXED_PV))));

export class MVG {
  constructor(mod) { this.m = mod; this.onProgress = null; }

  /** Load the module (one instance per call; calls on it are synchronous).
   *  opts.wasmBinary: the module's bytes (ArrayBuffer or typed array), or
   *  opts.wasmUrl: where to fetch them (default: mvg_core.wasm beside the
   *  glue build/mvg_core.mjs, i.e. new URL('mvg_core.wasm', its
   *  import.meta.url) - after bundling, beside the bundle).  In node, import
   *  the package's node entry (node.js), which reads the file itself.
   *  opts.moduleArgs: passed to the Emscripten factory as they are. */
  static async load(opts = {}) {
    const args = Object.assign({}, opts.moduleArgs || {});
    if (opts.wasmBinary) args.wasmBinary = opts.wasmBinary;
    if (opts.wasmUrl && !args.wasmBinary && !args.locateFile) {
      const u = String(opts.wasmUrl);
      args.locateFile = (p, dir) => (p.endsWith('.wasm') ? u : dir + p);
    }
    const mod = await createMvgModule(args);
    return new this(mod);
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

  // the calibration section of a reconstruct block (mvg/recon.h, "the
  // calibration model chosen"; mvg.d.ts Calibration)
  _calibration(hp, b) {
    const c = b + CAL, str = (a) => this.m.UTF8ToString(a);
    // the layout this file reads is the one mvg_wasm.c wrote (its header size)
    if (hp[c] !== CAL + C.N + hp[c + C.NMODELS] * KC.N + hp[c + C.ALTMAX] * AC.N)
      throw new MvgError('MVG_EINVAL', STATUS.MVG_EINVAL, 'internal: the module\'s result layout differs from mvg.js\'s (a stale build?)');
    const kstd = (a) => ({ ku: a[0], s: a[1], pu: a[2], kv: a[3], pv: a[4] });
    const fl = hp[c + C.MODEL], noSel = hp[c + C.NO_SELECTION] !== 0, reason = hp[c + C.REASON];
    const candidates = [];
    for (let i = 0; i < hp[c + C.NMODELS]; i++) {
      const d = c + C.N + i * KC.N;
      if (!hp[d + KC.TRIED]) continue;   // not run: no figures
      const determined = hp[d + KC.DETERMINED] !== 0;
      candidates.push({
        model: str(hp[d + KC.NAME]), flags: hp[d + KC.FLAGS], ladderIndex: ladderIndex(hp[d + KC.FLAGS]),
        free: freeEntries(hp[d + KC.FLAGS]),
        status: this._statusName(hp[d + KC.STATUS]), bundleStatus: this._statusName(hp[d + KC.BA_STATUS]),
        nFixed: hp[d + KC.NFIXED], nObs: hp[d + KC.NOBS], cost: hp[d + KC.COST], rms: hp[d + KC.RMS],
        sigma: hp[d + KC.SIGMA], chi2: hp[d + KC.CHI2], chi2Limit: hp[d + KC.CHI2_LIMIT],
        maxRelSd: hp[d + KC.REL_SD], minCorrEig: hp[d + KC.CORR_EIG], determined,
        weak: determined ? 'none' : str(hp[d + KC.WEAK_TEXT]),
        weakDirection: hp.slice(d + KC.WEAK_DIR, d + KC.WEAK_DIR + 5),
        K: hp.slice(d + KC.K, d + KC.K + 9), Kstd: kstd(hp.subarray(d + KC.SD, d + KC.SD + 5)),
        verdictCode: hp[d + KC.VERDICT], verdict: str(hp[d + KC.VERDICT_TEXT]),
        implausible: hp[d + KC.IMPLAUSIBLE], plausible: str(hp[d + KC.PLAUSIBLE_TEXT]),
        aspect: hp[d + KC.ASPECT], skewOverKu: hp[d + KC.SKEW_RATIO], fieldDeg: hp[d + KC.FIELD],
        ppOffsetFrames: hp[d + KC.PP_OFFSET], chi2RefIndex: hp[d + KC.CHI2_REF],
      });
    }
    // the model each chi^2 is against, by name (model.json's chi2_against)
    for (const k of candidates) {
      const ref = k.chi2RefIndex >= 0 ? c + C.N + k.chi2RefIndex * KC.N : -1;
      k.chi2Against = ref >= 0 ? str(hp[ref + KC.NAME]) : null;
    }
    const alternatives = [];
    const a0 = c + C.N + hp[c + C.NMODELS] * KC.N;
    for (let i = 0; i < hp[c + C.NALT] && i < hp[c + C.ALTMAX]; i++) {
      const d = a0 + i * AC.N;
      alternatives.push({ K: hp.slice(d + AC.K, d + AC.K + 9), cost: hp[d + AC.COST], rms: hp[d + AC.RMS],
        behind: hp[d + AC.BEHIND], implausible: hp[d + AC.IMPLAUSIBLE], plausible: str(hp[d + AC.PLAUSIBLE_TEXT]) });
    }
    return {
      model: str(hp[c + C.NAME]), flags: fl, free: freeEntries(fl), ladderIndex: hp[c + C.INDEX],
      selection: noSel ? 'none' : reason === 0 ? 'forced' : 'chosen',
      reasonCode: reason, reason: noSel ? CALIB_NO_SELECTION : CALIB_REASONS[reason] || 'unknown',
      principalPoint: fl & M_FIXED_PP ? [fl & M_FIXED_PU ? hp[c + C.PP0] : null, fl & M_FIXED_PV ? hp[c + C.PP1] : null] : null,
      principalPointSource: PP_SOURCES[hp[c + C.PP_SRC]] || 'unknown',
      candidates, ambiguous: hp[c + C.AMBIGUOUS] !== 0,
      bestCost: noSel ? null : hp[c + C.BEST_COST], alternatives,
    };
  }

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
    if (format !== 'mvg' && format !== 'oxford')
      throw new MvgError('MVG_EINVAL', STATUS.MVG_EINVAL, `format '${format}': expected 'mvg' or 'oxford'`);
    if (typeof text !== 'string') throw new MvgError('MVG_EINVAL', STATUS.MVG_EINVAL, 'text: expected a string');
    const dir = '/mvgparse';
    try { FS.mkdir(dir); } catch (e) { /* exists */ }
    // the user's file name in messages; a safe one inside MEMFS
    const name = String(opts.name || (format === 'oxford' ? 'tracks.nview-corners' : 'tracks.tracks')).replace(/^.*[\\/]/, '');
    const written = [];
    const put = (p, s) => { FS.writeFile(p, s); written.push(p); };
    let path, shown, inner;
    if (format === 'oxford') {
      shown = name.replace(/\.nview-corners$/, '');
      inner = `${dir}/${shown.replace(/[^A-Za-z0-9._-]/g, '_') || 'tracks'}`;
      path = `${inner}.nview-corners`;
      put(path, text);
      (opts.corners || []).forEach((c, i) => put(`${inner}.${String(i).padStart(3, '0')}.corners`, String(c)));
    } else {
      shown = name;
      inner = path = `${dir}/${name.replace(/[^A-Za-z0-9._-]/g, '_') || 'tracks'}`;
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
      if (st !== 0) {
        const e = this._err(st, 'parse error');
        throw new MvgError(e.status, e.code, e.detail.split(inner).join(shown));
      }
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
   *  Hartley's sequential one); the calibration model, mapped as `mvg
   *  reconstruct` maps its flags: zeroSkew (--zero-skew), squarePixels
   *  (--square-pixels), principalPoint [x, y] (px; --principal-point X Y,
   *  Hartley's route only) force the model they make (any constraint wins
   *  over fullK), fullK (--full-k) keeps all five K entries free without
   *  selection, none of them: the model is chosen from the data (the
   *  richest one they determine; result.calibration says which and why);
   *  bundle (true),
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
   *  or report.verdicts false: a route that trusts every observation).
   *  Options of the wrong type, unknown options, a principalPoint that is
   *  not two finite numbers throw MvgError MVG_EINVAL before any work. */
  reconstruct(tracks, opts = {}) {
    const m = this.m;
    if (opts === null) opts = {};
    if (typeof opts !== 'object') throw invalid(`options: expected an object, got ${typeof opts}`);
    if (!tracks || !tracks.obs || typeof tracks.obs.length !== 'number')
      throw new MvgError('MVG_EINVAL', 1, 'tracks: expected {nViews, nTracks, obs}');
    const nObs = tracks.obs.length / 4;
    if (!Number.isInteger(nObs)) throw new MvgError('MVG_EINVAL', 1, 'obs length is not a multiple of 4');
    const method = opts.method === undefined ? 'hartley' : opts.method;
    if (method !== 'hartley' && method !== 'factorization')
      throw new MvgError('MVG_EINVAL', 1, `method '${method}': expected 'hartley' or 'factorization'`);
    const thr = opts.inlierThreshold === undefined ? 0 : +opts.inlierThreshold;
    if (!(thr >= 0 && thr <= 1e30))
      throw new MvgError('MVG_EINVAL', 1, `inlierThreshold ${opts.inlierThreshold}: expected a distance in pixels >= 0 (0: automatic)`);
    for (const k of Object.keys(opts)) {
      if (!RECONSTRUCT_OPTIONS.includes(k))
        throw invalid(`option '${k}' unknown (expected one of ${RECONSTRUCT_OPTIONS.join(', ')})`);
    }
    for (const k of ['zeroSkew', 'squarePixels', 'fullK', 'bundle', 'robust']) {
      if (opts[k] !== undefined && typeof opts[k] !== 'boolean')
        throw invalid(`${k}: expected true or false, got ${typeof opts[k] === 'string' ? `'${opts[k]}'` : String(opts[k])}`);
    }
    // the calibration model, as `mvg reconstruct` maps its flags: a
    // constraint forces its model (--zero-skew, --square-pixels,
    // --principal-point X Y), fullK keeps the five entries free without
    // selection (--full-k), none of them: the model is chosen from the data
    const pp = opts.principalPoint;
    const ppSet = pp !== undefined && pp !== null;
    if (ppSet && !(Array.isArray(pp) && pp.length === 2 && pp.every((x) => typeof x === 'number' && Number.isFinite(x))))
      throw invalid(`principalPoint: expected [x, y], two finite numbers in pixels, got ${JSON.stringify(pp)}`);
    if (ppSet && method === 'factorization')
      throw invalid("principalPoint: the factorization route holds no principal point (Hartley's route only)");
    const q = m._mvg_wasm_malloc(8 * tracks.obs.length);
    if (!q) throw new MvgError('MVG_ENOMEM', 2, 'out of memory');
    m.HEAPF64.set(tracks.obs, q >> 3);
    const cb = opts.onProgress || this.onProgress;
    m.onProgress = cb ? (s) => !!cb(s, MVG.stageName(s, method)) : null;
    const robust = opts.robust !== false;
    const flags = (opts.zeroSkew ? F_ZERO_SKEW : 0) | (opts.squarePixels ? F_SQUARE_PIXELS : 0) |
      (method === 'factorization' ? F_FACTORIZATION : 0) | (opts.fullK ? F_FULL_K : 0) | (ppSet ? F_FIXED_PP : 0);
    let ptr = 0;
    try {
      ptr = m._mvg_wasm_reconstruct(q, tracks.nViews | 0, tracks.nTracks | 0, nObs, flags,
        opts.bundle === false ? 0 : 1, opts.seed === undefined ? 1 : opts.seed | 0, cb ? 1 : 0,
        robust ? 1 : 0, thr, ppSet ? pp[0] : 0, ppSet ? pp[1] : 0);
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
        readmitted: hp[b + 46], verdicts: hp[b + 47] !== 0, covarianceOk: hp[b + 48] !== 0,
      };
      if (method === 'factorization') {
        report.daqPoor = hp[b + 40] !== 0;          // the DAQ start was poor (or failed)
        report.searched = hp[b + 41] !== 0;         // ... so the plane came from the cheiral search
        report.sequentialProjective = hp[b + 42] !== 0;  // missing tracks, or outliers removed as missing: Hartley's §6 stage
        report.outliersAsMissing = hp[b + 49] !== 0;     // ... the latter
        // the route's own warnings, as `mvg reconstruct --method factorization` words them
        if (report.outliersAsMissing)
          warnings.push("outliers found: removed as missing data, so the projective stage is Hartley's " +
            'robust sequential one, not factorization (which needs complete, clean tracks)');
        if (nObs !== (tracks.nViews | 0) * (tracks.nTracks | 0))
          warnings.push("tracks incomplete: projective stage by Hartley's sequential method, not factorization");
        if (report.daqPoor)
          warnings.push('the dual-absolute-quadric start was poor (camera off its zero-skew, unit-aspect model, ' +
            (report.searched ? 'or near-critical motion): the plane at infinity came from the cheiral search (Hartley §9)'
              : 'or near-critical motion): compare with --method hartley'));
      }
      if (st !== 0) {
        const e = this._err(st, 'reconstruction failed');
        e.report = report; e.warnings = warnings;
        throw e;
      }
      const n = tracks.nViews | 0, p = tracks.nTracks | 0;
      const K = hp.slice(b + 5, b + 14);
      const sd = hp.slice(b + 14, b + 19);
      let o = b + hp[b + CAL];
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
      const calibration = this._calibration(hp, b);
      return {
        K, Kstd: report.covarianceOk ? { ku: sd[0], s: sd[1], pu: sd[2], kv: sd[3], pv: sd[4] } : null,
        calibrationModel: calibration.model, calibration,
        cameras, points: { ok: Uint8Array.from(pok), X, inliers: pin },
        rms: hp[b + 3], refView: hp[b + 4], report, warnings,
        inliers, outliers, nOutliers: outliers.length, viewInliers,
        noisePx: tested ? hp[b + 44] : null, thresholdPx: tested ? hp[b + 45] : null,
      };
    } finally { m._mvg_wasm_free(ptr); }
  }
}

const rows3 = (a) => [[a[0], a[1], a[2]], [a[3], a[4], a[5]], [a[6], a[7], a[8]]];
const numOrNull = (x) => (typeof x === 'number' && Number.isFinite(x) ? x : null);

/** The model (docs/model.schema.json: the document `mvg reconstruct`
 *  writes to model.json) of a result of reconstruct(), or of the MvgError
 *  it threw (then status and message say why, K is null entries, views and
 *  points are empty, as the CLI writes).  opts.viewNames: the views' names
 *  (default view000, view001, ...).  Beside the CLI's fields it has
 *  "report" (the result's report object, camelCase) and "ref_view". */
export function resultToModel(r, opts = {}) {
  const names = opts.viewNames || [];
  const vname = (i) => (names[i] !== undefined ? String(names[i]) : `view${String(i).padStart(3, '0')}`);
  if (r instanceof Error) {
    const rep = r.report;
    const stage = rep ? `reconstruction failed at stage ${rep.stage} (${rep.stageName}): ` : '';
    return {
      format: 'mvg-model 1', status: r.status || 'MVG_EINVAL', message: stage + String(r.detail !== undefined ? r.detail : r.message).replace(/^reconstruction failed at stage \d+: /, ''),
      K: rows3(new Array(9).fill(null)), K_std: null, rms_px: null, warnings: Array.from(r.warnings || []),
      views: [], points: [], ...(rep ? { report: rep } : {}),
    };
  }
  const nv = r.cameras.length, np = r.points.ok.length;
  let nvok = 0, npok = 0;
  for (const c of r.cameras) nvok += c.ok ? 1 : 0;
  for (let j = 0; j < np; j++) npok += r.points.ok[j] ? 1 : 0;
  const route = r.report.method === 'factorization' ? 'factorization route' : 'Hartley route';
  const sd = r.Kstd;
  const points = [];
  for (let j = 0; j < np; j++) {
    if (!r.points.ok[j]) continue;
    points.push({ X: [r.points.X[3 * j], r.points.X[3 * j + 1], r.points.X[3 * j + 2]].map(numOrNull), track: j, inliers: r.points.inliers[j] });
  }
  return {
    format: 'mvg-model 1', status: r.report.status,
    message: `reconstructed ${nvok} of ${nv} views and ${npok} of ${np} tracks (${route})`,
    K: rows3(Array.from(r.K, numOrNull)),
    K_std: sd ? { k_u: numOrNull(sd.ku), k_v: numOrNull(sd.kv), skew: numOrNull(sd.s), p_u: numOrNull(sd.pu), p_v: numOrNull(sd.pv) } : null,
    rms_px: numOrNull(r.rms), warnings: Array.from(r.warnings),
    ...(r.calibration ? calibrationBlock(r.calibration) : {}),
    noise_px: numOrNull(r.noisePx), threshold_px: numOrNull(r.thresholdPx), n_outliers: r.nOutliers,
    views: r.cameras.map((c, i) => ({ name: vname(i), R: rows3(Array.from(c.R, numOrNull)), t: Array.from(c.t, numOrNull),
      rms_px: c.ok ? numOrNull(c.rms) : null, ok: !!c.ok, inliers: c.inliers })),
    points,
    outliers: r.outliers.map(([v, j]) => [v, j]),
    ref_view: r.refView, report: r.report,
  };
}

// model.json's "calibration_model" and "calibration" (src/io/model_io.c)
function calibrationBlock(c) {
  const sdo = (s) => ({ k_u: numOrNull(s.ku), skew: numOrNull(s.s), p_u: numOrNull(s.pu), k_v: numOrNull(s.kv), p_v: numOrNull(s.pv) });
  return {
    calibration_model: c.model,
    calibration: {
      free: c.free.slice(), reason: c.reason,
      principal_point_held: c.principalPoint ? c.principalPoint.map((v) => v === null ? null : numOrNull(v)) : null,
      principal_point_source: c.principalPointSource,
      candidates: c.candidates.map((k) => ({
        model: k.model, status: k.status, bundle_status: k.bundleStatus, n_fixed: k.nFixed, n_obs: k.nObs,
        cost_px2: numOrNull(k.cost), rms_px: numOrNull(k.rms), sigma_px: numOrNull(k.sigma), chi2: numOrNull(k.chi2),
        chi2_limit: numOrNull(k.chi2Limit), max_rel_sd: numOrNull(k.maxRelSd), min_corr_eig: numOrNull(k.minCorrEig),
        verdict: k.verdict, plausible: k.plausible, aspect: numOrNull(k.aspect), skew_over_k_u: numOrNull(k.skewOverKu),
        field_deg: numOrNull(k.fieldDeg), pp_offset_frames: numOrNull(k.ppOffsetFrames), chi2_against: k.chi2Against,
        determined: k.determined, weak: k.weak, K: Array.from(k.K, numOrNull), K_std: sdo(k.Kstd),
      })),
      ambiguous: c.ambiguous, best_cost_px2: c.bestCost === null ? null : numOrNull(c.bestCost),
      alternatives: c.alternatives.map((a) => ({
        K: Array.from(a.K, numOrNull), cost_px2: numOrNull(a.cost), rms_px: numOrNull(a.rms), behind: a.behind,
        plausible: a.plausible,
      })),
    },
  };
}

/** resultToModel(r, opts) as JSON text, laid out as the CLI's model.json
 *  (one view, point or ten outlier pairs a line). */
export function resultToJSON(r, opts = {}) {
  const mo = resultToModel(r, opts);
  const J = (v) => JSON.stringify(v);
  const lines = Object.keys(mo).map((k) => {
    const v = mo[k];
    if ((k === 'views' || k === 'points') && v.length) return `  ${J(k)}: [\n    ${v.map(J).join(',\n    ')}\n  ]`;
    if (k === 'outliers' && v.length > 10) {
      const rows = [];
      for (let i = 0; i < v.length; i += 10) rows.push(v.slice(i, i + 10).map(J).join(', '));
      return `  ${J(k)}: [${rows.join(',\n    ')}]`;
    }
    return `  ${J(k)}: ${J(v)}`;
  });
  return `{\n${lines.join(',\n')}\n}\n`;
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

// ---------------------------------------------------------------- Worker
//
// createWorker() runs the same calls in a Worker (a Web Worker here; a
// worker_threads Worker from the node entry) and returns promises.  The
// protocol (internal): {id, cmd, args} in; {id, type: 'progress', stage,
// name} | {id, type: 'result', value} | {id, type: 'error', error} out.

/** The worker's side: answers the messages of an MvgWorker.  listen(fn)
 *  registers fn(message); post(message) answers; load() gives the MVG. */
export function serveWorker(listen, post, load) {
  let ready = null;
  listen(async (msg) => {
    const { id, cmd, args } = msg || {};
    try {
      if (!ready) ready = load();
      const mvg = await ready;
      let value;
      if (cmd === 'synth') value = mvg.synth(args[0] || {});
      else if (cmd === 'parseTracks') value = mvg.parseTracks(args[0], args[1], args[2] || {});
      else if (cmd === 'reconstruct') {
        const opts = Object.assign({}, args[1] || {});
        opts.onProgress = (stage, name) => { post({ id, type: 'progress', stage, name }); return false; };
        value = mvg.reconstruct(args[0], opts);
      } else if (cmd === 'ping') value = 'pong';
      else throw new MvgError('MVG_EINVAL', STATUS.MVG_EINVAL, `unknown worker command '${cmd}'`);
      post({ id, type: 'result', value });
    } catch (e) {
      post({ id, type: 'error', error: { status: e.status || 'Error', code: e.code === undefined ? -1 : e.code,
        detail: e.detail !== undefined ? e.detail : String(e.message || e), report: e.report, warnings: e.warnings } });
    }
  });
}

function errorFrom(x) {
  const e = new MvgError(x.status, x.code, x.detail);
  if (x.report) e.report = x.report;
  if (x.warnings) e.warnings = x.warnings;
  return e;
}

/** Client of a worker running serveWorker.  spawn() gives {post(msg),
 *  listen(onMessage, onError), terminate()}; it is called again after a
 *  terminate or an abort (the next call starts a fresh worker). */
export class MvgWorker extends EventTarget {
  constructor(spawn) {
    super();
    this._spawn = spawn; this._w = null; this._next = 1; this._pending = new Map();
  }

  _worker() {
    if (!this._w) {
      const w = this._spawn();
      this._w = w;
      w.listen((m) => this._onMessage(m), (err) => { if (this._w === w) this._stop(err); });
    }
    return this._w;
  }

  _onMessage(m) {
    const p = this._pending.get(m.id);
    if (!p) return;
    if (m.type === 'progress') {
      if (p.onProgress) p.onProgress(m.stage, m.name);
      this.dispatchEvent(new CustomEvent('progress', { detail: { id: m.id, cmd: p.cmd, stage: m.stage, name: m.name } }));
      return;
    }
    this._pending.delete(m.id);
    if (p.unlisten) p.unlisten();
    if (m.type === 'result') p.resolve(m.value); else p.reject(errorFrom(m.error));
  }

  // end the worker; every call still running rejects with err
  _stop(err) {
    const w = this._w;
    this._w = null;
    if (w) w.terminate();
    const all = Array.from(this._pending.values());
    this._pending.clear();
    for (const p of all) { if (p.unlisten) p.unlisten(); p.reject(err); }
  }

  _call(cmd, args, opts = {}) {
    return new Promise((resolve, reject) => {
      const signal = opts.signal;
      const stopped = () => new MvgError('MVG_ECALLBACK', STATUS.MVG_ECALLBACK, `${cmd} stopped: the worker was terminated`);
      if (signal && signal.aborted) { reject(stopped()); return; }
      const id = this._next++;
      const p = { cmd, resolve, reject, onProgress: opts.onProgress, unlisten: null };
      const w = this._worker();   // throws (rejecting this call) when no worker can start
      this._pending.set(id, p);
      if (signal) {
        const onAbort = () => { if (this._pending.has(id)) this._stop(stopped()); };
        signal.addEventListener('abort', onAbort);
        p.unlisten = () => signal.removeEventListener('abort', onAbort);
      }
      w.post({ id, cmd, args });
    });
  }

  /** As MVG.synth, in the worker. */
  synth(opts = {}) { return this._call('synth', [opts]); }
  /** As MVG.parseTracks, in the worker. */
  parseTracks(text, format = 'mvg', opts = {}) { return this._call('parseTracks', [text, format, opts]); }
  /** As MVG.reconstruct, in the worker: resolves to the same result, or
   *  rejects with the MvgError (with .report and .warnings).  Progress:
   *  opts.onProgress(stage, name) (its return value is ignored) and a
   *  'progress' event (detail {id, cmd, stage, name}) per stage.
   *  opts.signal (AbortSignal): aborting terminates the worker - every call
   *  in flight rejects with MVG_ECALLBACK - and the next call starts a new one. */
  reconstruct(tracks, opts = {}) {
    const { onProgress, signal, ...rest } = opts;
    return this._call('reconstruct', [tracks, rest], { onProgress, signal });
  }
  /** End the worker (calls in flight reject with MVG_ECALLBACK). */
  terminate() {
    this._stop(new MvgError('MVG_ECALLBACK', STATUS.MVG_ECALLBACK, 'the worker was terminated'));
  }
}

/** A Web Worker running the package's worker.js (module worker).
 *  opts.workerUrl: where worker.js is served (default: beside this file;
 *  a bundler that does not copy it needs this). */
export function createWorker(opts = {}) {
  const url = opts.workerUrl || new URL('./worker.js', import.meta.url);
  return new MvgWorker(() => {
    const w = new Worker(url, { type: 'module' });
    return {
      post: (m) => w.postMessage(m),
      listen: (onMessage, onError) => {
        w.onmessage = (e) => onMessage(e.data);
        w.onerror = (e) => { e.preventDefault(); onError(new MvgError('MVG_EIO', STATUS.MVG_EIO, `worker failed: ${e.message || 'cannot load it'}`)); };
      },
      terminate: () => w.terminate(),
    };
  });
}
