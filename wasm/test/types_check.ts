// wasm/test/types_check.ts - type-checked (tsc --strict, never run) in the scratch app
// by package_test.mjs: a user's program against mvg.d.ts through the
// package's exports; the @ts-expect-error lines must be errors.
import { MVG, createWorker, resultToJSON, resultToModel, MvgError, STATUS } from 'mvg-wasm';
import type { Result, Model, ProgressDetail, Tracks, Calibration } from 'mvg-wasm';
const mvg: MVG = await MVG.load();
const s = mvg.synth({ preset: 2, sigma: 1 });
const t: Tracks = mvg.parseTracks('mvg-tracks 1\n', 'mvg', { name: 'a.tracks' });
const r: Result = mvg.reconstruct(s.tracks, { method: 'factorization', onProgress: (stage: number, name: string) => stage > 3 });
const k: number = r.K[0];
const sd = r.Kstd;
if (sd) { const x: number = sd.ku; }
const w = createWorker();
w.addEventListener('progress', (e) => { const d: ProgressDetail = (e as CustomEvent<ProgressDetail>).detail; });
const r2: Promise<Result> = w.reconstruct(t, { signal: new AbortController().signal });
const m: Model = resultToModel(r);
const j: string = resultToJSON(r, { viewNames: ['a'] });
try { mvg.reconstruct(s.tracks); } catch (e) { if (e instanceof MvgError) { const st: string = e.status; const n: number = e.code; } }
const c: number = STATUS.MVG_ECALLBACK;
const rc: Result = mvg.reconstruct(s.tracks, { zeroSkew: true, squarePixels: true, principalPoint: [320, 240] });
const cal: Calibration = rc.calibration;
const why: string = cal.candidates.length ? cal.candidates[0].weak : cal.reason;
const sel: 'chosen' | 'forced' | 'none' = cal.selection;
const modelName: string = rc.calibrationModel;
const alt: number = cal.alternatives.length ? cal.alternatives[0].cost : 0;
mvg.reconstruct(s.tracks, { fullK: true });
// @ts-expect-error: a principal point is two numbers
mvg.reconstruct(s.tracks, { principalPoint: [320] });
// @ts-expect-error: fullK is a boolean
mvg.reconstruct(s.tracks, { fullK: 1 });
// @ts-expect-error: bestCost may be null (no selection)
const bc: number = cal.bestCost;
// @ts-expect-error: no such method
mvg.reconstruct(s.tracks, { method: 'bogus' });
// @ts-expect-error: Kstd may be null
const bad: number = r.Kstd.ku;
// @ts-expect-error: the worker's calls are promises
const notSync: Result = w.reconstruct(t);
export { k, r2, m, j, c, bad, notSync, why, sel, alt, bc, modelName };
