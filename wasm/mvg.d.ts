// wasm/mvg.d.ts - types of the mvg-wasm package (both entries: mvg.js for
// the browser, node.js for node; node's adds wasmPath and worker_threads).
//
// Arrays: R is row-major 3x3 (x ~ K (R X + t)), K row-major 3x3; obs is
// (view, track, x, y) quadruples; every typed array is the caller's copy.

/** mvg status names and numbers (include/mvg/core.h). */
export type StatusName =
  | 'MVG_OK' | 'MVG_EINVAL' | 'MVG_ENOMEM' | 'MVG_ESINGULAR' | 'MVG_ENOTPD'
  | 'MVG_EDEGENERATE' | 'MVG_ENOCONV' | 'MVG_EINFEASIBLE' | 'MVG_EUNBOUNDED'
  | 'MVG_ECALLBACK' | 'MVG_ENONFINITE' | 'MVG_EIO' | 'MVG_EPARSE' | 'MVG_EUNSUPPORTED';
export declare const STATUS: Readonly<Record<StatusName, number>>;

/** Point tracks: observation k is obs[4k..4k+3] = view, track, x, y (pixels). */
export interface Tracks {
  nViews: number;
  nTracks: number;
  obs: Float64Array;
}

export interface SynthOptions {
  /** Hartley's Table 1 (3 views) or Table 2 (15 views) scene (default 2). */
  preset?: 1 | 2;
  /** Views, points (default: the preset's). */
  views?: number;
  points?: number;
  /** Image noise in pixels (default: the preset's); NaN is rejected. */
  sigma?: number;
  /** Seed (default 1). */
  seed?: number;
}

export interface SynthScene {
  K: Float64Array;        // 9
  R: Float64Array;        // 9 nViews
  t: Float64Array;        // 3 nViews
  C: Float64Array;        // 3 nViews (camera centres)
  X: Float64Array;        // 3 nTracks
  tracks: Tracks;         // every point in every view
}

export interface ParseOptions {
  /** The file's name, used in error messages ("NAME:LINE: what"); for
   *  'oxford' the .nview-corners file's name. */
  name?: string;
  /** 'oxford': the corner files' texts, in view order. */
  corners?: string[];
}

export type Method = 'hartley' | 'factorization';

/** A K entry: k_u, skew s, p_u, k_v, p_v (K = [k_u s p_u; 0 k_v p_v; 0 0 1]). */
export type KEntry = 'k_u' | 'skew' | 'p_u' | 'k_v' | 'p_v';

/** The calibration model's name: its constraints joined by '+' ("full" when none). */
export type CalibrationModelName = 'full' | 'zero-skew' | 'zero-skew+square-pixels' |
  'zero-skew+square-pixels+fixed-pv' | 'zero-skew+square-pixels+fixed-pu' |
  'zero-skew+square-pixels+fixed-pp' | string;

/**
 * Options of reconstruct.  The calibration model is set as `mvg reconstruct`
 * sets it from its flags: any of zeroSkew, squarePixels, principalPoint
 * forces the model they make (and wins over fullK); fullK alone keeps the
 * five K entries free without selection; none of them (the default): the
 * model is chosen from the data, the richest one they determine (Hartley's
 * route; the factorization route runs no selection and estimates the full
 * K).  result.calibration says which and why.  An unknown option, an option
 * of the wrong type or a bad principalPoint throws MvgError MVG_EINVAL.
 */
export interface ReconstructOptions {
  /** 'hartley' (default): Hartley's route; 'factorization': Kanatani's. */
  method?: Method;
  /** Force s = 0 (--zero-skew). */
  zeroSkew?: boolean;
  /** Force k_u = k_v (--square-pixels). */
  squarePixels?: boolean;
  /** All five K entries free, no model selection (--full-k). */
  fullK?: boolean;
  /** Hold (p_u, p_v) at [x, y] px in the final bundle (--principal-point X
   *  Y): two finite numbers; Hartley's route only (with method
   *  'factorization': MVG_EINVAL).  null or absent: not held. */
  principalPoint?: [number, number] | null;
  /** Run the final Euclidean bundle (default true). */
  bundle?: boolean;
  /** Seed of the random choices (default 1). */
  seed?: number;
  /** Find and leave out gross mismatches (default true). */
  robust?: boolean;
  /** Inlier threshold in pixels, 0 (default): automatic. Must be >= 0. */
  inlierThreshold?: number;
  /** Called at each stage.  Synchronous call: return true to stop
   *  (MVG_ECALLBACK).  Worker call: the return value is ignored. */
  onProgress?: (stage: number, name: string) => boolean | void;
}

export interface WorkerReconstructOptions extends ReconstructOptions {
  /** Aborting terminates the worker: every call in flight rejects with
   *  MVG_ECALLBACK; the next call starts a fresh worker. */
  signal?: AbortSignal;
}

export interface Report {
  status: StatusName;
  stage: number;
  stageName: string;
  method: Method;
  warningBits: number;
  workspaceBytes: number;
  pair: [number, number];
  projectiveRms: [number, number];
  projectiveIterations: number;
  viewsOk: number;
  pointsOk: number;
  lpRows: number;
  lpChosen: number;
  signConflicts: number;
  planesTried: number;
  planesPositiveDefinite: number;
  p2eCost: number;
  rmsStage5: number;
  rmsStage6: number;
  bundleIterations: number;
  bundleStatus: StatusName;
  kinfNullRatio: number;
  kWeakBits: number;
  finalCandidates: number;
  readmitted: number;
  /** The route gave robust verdicts. */
  verdicts: boolean;
  /** The K standard deviations exist (Kstd not null). */
  covarianceOk: boolean;
  /** Factorization route only. */
  daqPoor?: boolean;
  searched?: boolean;
  sequentialProjective?: boolean;
  outliersAsMissing?: boolean;
}

export interface Camera {
  ok: boolean;
  /** RMS reprojection error of the view's inliers (px). */
  rms: number;
  R: Float64Array;        // 9
  t: Float64Array;        // 3
  C: Float64Array;        // 3 (centre, -R^T t)
  inliers: number;
}

/** Standard deviations of the K entries (px): k_u, skew, p_u, k_v, p_v. */
export interface KStd { ku: number; s: number; pu: number; kv: number; pv: number; }

/** One model of the calibration ladder whose stages 3-6 ran, with the
 *  criterion's figures (include/mvg/recon.h mvg_recon_calib_figures). */
export interface CalibrationCandidate {
  model: CalibrationModelName;
  /** Its constraints: MVG_RECON_ZERO_SKEW 1 | SQUARE_PIXELS 2 | FIXED_PU 8 |
   *  FIXED_PV 16 (FIXED_PP 24: both). */
  flags: number;
  /** Its place on the ladder: 0 full, 1 zero skew, 2 + square pixels, 3 +
   *  the weak principal-point coordinate held (p_u or p_v), 4 + principal
   *  point held; -1 for a forced model off it (square pixels alone, ...). */
  ladderIndex: number;
  /** The K entries it estimates. */
  free: KEntry[];
  /** Of its run, and of its final bundle (MVG_ENOCONV: the iteration limit). */
  status: StatusName;
  bundleStatus: StatusName;
  /** K entries it fixes against the full model. */
  nFixed: number;
  /** Observations of its final bundle. */
  nObs: number;
  /** C: its final bundle's sum of squared residuals (px^2). */
  cost: number;
  /** RMS reprojection error (px) and residual standard deviation (px). */
  rms: number;
  sigma: number;
  /** (C_m - C_0) / sigma_0^2 against chi2Limit = chi^2_0.99(nFixed); both 0 for the full model. */
  chi2: number;
  chi2Limit: number;
  /** Largest relative standard deviation of a free K entry. */
  maxRelSd: number;
  /** Least eigenvalue of the free entries' correlation matrix. */
  minCorrEig: number;
  /** Its K is determined by the data (no weak direction, bundle converged). */
  determined: boolean;
  /** The weak direction in words, e.g. "the skew s and k_v trade off"; "none" when determined. */
  weak: string;
  /** That direction over (k_u, s, p_u, k_v, p_v). */
  weakDirection: Float64Array;
  /** Its K (9, row-major) and standard deviations (0 for a fixed entry). */
  K: Float64Array;
  Kstd: KStd;
  /** Its verdict on the ladder (MVG_RECON_CAND_* code, and model.json's words). */
  verdictCode: number;
  verdict: string;
  /** MVG_RECON_IMPL_* bits of its K (0: plausible) and in words: "plausible",
   *  else the first rule its K breaks (include/mvg/recon.h, "plausible"). */
  implausible: number;
  plausible: string;
  /** The figures the plausibility is judged from: k_u/k_v, |s|/k_u, the
   *  field of view (degrees), the principal point's offset from the frame's
   *  centre (frame sizes). */
  aspect: number;
  skewOverKu: number;
  fieldDeg: number;
  ppOffsetFrames: number;
  /** The ladder index, and the name, of the model its chi^2 is against (-1 / null: none). */
  chi2RefIndex: number;
  chi2Against: CalibrationModelName | null;
}

/** Another stage-6 result of the returned model with a different K. */
export interface CalibrationAlternative {
  K: Float64Array;        // 9
  /** C (px^2) and RMS (px) of its bundle. */
  cost: number;
  rms: number;
  /** Observations behind a camera. */
  behind: number;
  /** MVG_RECON_IMPL_* bits of its K by the ladder's rule (0: plausible) and
   *  in words; only a plausible alternative makes the calibration ambiguous. */
  implausible: number;
  plausible: string;
}

/** The calibration model of the result and why (model.json's
 *  "calibration_model" and "calibration"). */
export interface Calibration {
  model: CalibrationModelName;
  /** MVG_RECON_* constraints of the model: ZERO_SKEW 1 | SQUARE_PIXELS 2 |
   *  FIXED_PU 8 | FIXED_PV 16 (FIXED_PP 24: both). */
  flags: number;
  free: KEntry[];
  /** The ladder index of the model (-1: a forced model off the ladder, e.g. square pixels alone). */
  ladderIndex: number;
  /** 'chosen' from the data; 'forced' by the options; 'none': the route has
   *  no selection (factorization: no candidates, bestCost null). */
  selection: 'chosen' | 'forced' | 'none';
  /** Why, in model.json's words, and its MVG_RECON_CALIB_* code. */
  reason: string;
  reasonCode: number;
  /** Where the model holds (p_u, p_v) (px; a coordinate it leaves free:
   *  null), null when both are free. */
  principalPoint: [number | null, number | null] | null;
  principalPointSource: 'none' | 'given' | 'image centre' | "centre of the observations' bounding box";
  /** The models tried, in ladder order (forced: the forced model alone). */
  candidates: CalibrationCandidate[];
  /** Another plausible K fits within the noise (the MVG_RECON_W_AMBIGUOUS warning):
   *  C_alt - C_best <= chi^2_0.99(free entries) sigma^2 with no more points behind a camera. */
  ambiguous: boolean;
  /** C of the answer's bundle (px^2); null without selection. */
  bestCost: number | null;
  /** The other stage-6 results with a different K, by cost (up to 3). */
  alternatives: CalibrationAlternative[];
}

export interface Result {
  K: Float64Array;
  /** null when the bundle computed none (bundle false, singular system). */
  Kstd: KStd | null;
  /** The calibration model's name (= calibration.model), e.g. "full", "zero-skew". */
  calibrationModel: CalibrationModelName;
  /** The calibration model: which, why, the candidates' figures, ambiguity. */
  calibration: Calibration;
  rms: number;
  refView: number;
  cameras: Camera[];
  points: { ok: Uint8Array; X: Float64Array; inliers: Int32Array };
  report: Report;
  warnings: string[];
  /** 1 per observation of tracks.obs that is an inlier of the final model. */
  inliers: Uint8Array;
  /** [view, track] of the outliers (of estimated views and points). */
  outliers: Array<[number, number]>;
  nOutliers: number;
  viewInliers: Int32Array;
  /** null when nothing was tested (robust false, or a route without verdicts). */
  noisePx: number | null;
  thresholdPx: number | null;
}

export declare class MvgError extends Error {
  constructor(status: StatusName | string, code: number, message: string);
  name: 'MvgError';
  status: StatusName | string;
  code: number;
  /** The message without the "STATUS: " prefix. */
  detail: string;
  /** reconstruct failures: the report and warnings of the failed run. */
  report?: Report;
  warnings?: string[];
}

export interface LoadOptions {
  /** The module's bytes. */
  wasmBinary?: ArrayBuffer | Uint8Array;
  /** Browser: where to fetch mvg_core.wasm (default: beside the glue, or
   *  after bundling beside the bundle). */
  wasmUrl?: string | URL;
  /** Node entry only: the file to read (path or file: URL; default the package's). */
  wasmPath?: string | URL;
  /** Passed to the Emscripten factory. */
  moduleArgs?: Record<string, unknown>;
}

/** One module instance; every call is synchronous (blocks its thread). */
export declare class MVG {
  static load(opts?: LoadOptions): Promise<MVG>;
  static stageName(stage: number, method?: Method): string;
  /** Default progress callback, used when a call gives none. */
  onProgress: ((stage: number, name: string) => boolean | void) | null;
  synth(opts?: SynthOptions): SynthScene;
  parseTracks(text: string, format?: 'mvg' | 'oxford', opts?: ParseOptions): Tracks;
  /** Throws MvgError (with .report and .warnings when the run failed). */
  reconstruct(tracks: Tracks, opts?: ReconstructOptions): Result;
  heapUsed(): number;
  memorySize(): number;
}

export interface ProgressDetail { id: number; cmd: string; stage: number; name: string; }

/** The calls of MVG, run in a Worker; 'progress' events carry ProgressDetail. */
export declare class MvgWorker extends EventTarget {
  synth(opts?: SynthOptions): Promise<SynthScene>;
  parseTracks(text: string, format?: 'mvg' | 'oxford', opts?: ParseOptions): Promise<Tracks>;
  reconstruct(tracks: Tracks, opts?: WorkerReconstructOptions): Promise<Result>;
  /** End the worker; calls in flight reject with MVG_ECALLBACK. */
  terminate(): void;
}

export interface WorkerOptions {
  /** Browser: the URL of the package's worker.js (default: beside mvg.js). */
  workerUrl?: string | URL;
  /** Node entry: as LoadOptions.wasmPath. */
  wasmPath?: string | URL;
}
/** Browser: a module Web Worker; node entry: a worker_threads Worker
 *  (terminate() it when done). */
export declare function createWorker(opts?: WorkerOptions): MvgWorker;

/** The worker side of the protocol (used by worker.js / worker-node.js). */
export declare function serveWorker(listen: (fn: (msg: unknown) => void) => void,
  post: (msg: unknown) => void, load: () => Promise<MVG>): void;

/** A model.json document (docs/model.schema.json). */
export interface Model {
  format: 'mvg-model 1';
  status: string;
  message: string;
  K: Array<Array<number | null>>;
  K_std: { k_u: number | null; k_v: number | null; skew: number | null; p_u: number | null; p_v: number | null } | null;
  rms_px: number | null;
  warnings: string[];
  noise_px?: number | null;
  threshold_px?: number | null;
  n_outliers?: number;
  views: Array<{ name: string; R: number[][]; t: number[]; rms_px: number | null; ok: boolean; inliers?: number }>;
  points: Array<{ X: number[]; track: number; inliers?: number }>;
  outliers?: Array<[number, number]>;
  /** On success (both routes): the model's name and why (docs/model.schema.json). */
  calibration_model?: CalibrationModelName;
  calibration?: {
    free: KEntry[];
    reason: string;
    principal_point_held: [number | null, number | null] | null;
    principal_point_source: string;
    candidates: Array<{
      model: string; status: string; bundle_status: string; n_fixed: number; n_obs: number;
      cost_px2: number | null; rms_px: number | null; sigma_px: number | null; chi2: number | null;
      chi2_limit: number | null; max_rel_sd: number | null; min_corr_eig: number | null;
      determined: boolean; weak: string; K: Array<number | null>;
      K_std: { k_u: number | null; skew: number | null; p_u: number | null; k_v: number | null; p_v: number | null };
    }>;
  };
  [extra: string]: unknown;
}
export interface ModelOptions { viewNames?: string[]; }
/** The model of a result, or of the MvgError reconstruct threw. */
export declare function resultToModel(r: Result | MvgError, opts?: ModelOptions): Model;
/** resultToModel as JSON text, laid out as `mvg reconstruct`'s model.json. */
export declare function resultToJSON(r: Result | MvgError, opts?: ModelOptions): string;
/** ASCII PLY: the points with two inliers or more (grey), the camera centres (red). */
export declare function resultToPLY(r: Result): string;
/** Test data: gross mismatches injected into a copy of the tracks. */
export declare function injectMismatches(tracks: Tracks, fraction: number, seed?: number):
  { tracks: Tracks; bad: Uint8Array; n: number };
