// wasm/test/node_test.mjs - the WASM API against the native CLI on the
// same scenes (1e-9 relative), error reporting, and a 1000-call leak check.
// usage: node wasm/test/node_test.mjs build/double/tools/mvg
import { execFileSync } from 'node:child_process';
import fs from 'node:fs';
import path from 'node:path';
import { MVG, MvgError, STATUS, createWorker, injectMismatches, resultToJSON, resultToPLY } from '../node.js';

const cli = process.argv[2] || 'build/double/tools/mvg';
const work = 'build/wasm-test';
let failures = 0;
const check = (ok, what) => { console.log(`${ok ? 'ok  ' : 'FAIL'} ${what}`); if (!ok) failures++; };
const rel = (a, b) => Math.abs(a - b) / Math.max(Math.abs(b), 1e-300);

const mvg = await MVG.load();

// Scenes: [name, synth args]
const scenes = [
  ['table2-s1', ['--table2', '--noise', '1', '--seed', '1']],
  ['table2-s0', ['--table2', '--noise', '0', '--seed', '3']],
  ['table1-s05', ['--table1', '--noise', '0.5', '--seed', '2']],
  ['v20p80-s1', ['--table2', '--views', '20', '--points', '80', '--noise', '1', '--seed', '5']],
];
let allIdentical = true;
let expectErrLater = null, expectErrLater2 = null;
for (const [name, args] of scenes) {
  const dir = path.join(work, name);
  fs.mkdirSync(dir, { recursive: true });
  execFileSync(cli, ['synth', ...args, '--out', dir], { stdio: 'ignore' });
  execFileSync(cli, ['reconstruct', path.join(dir, 'scene.tracks'), '--out', dir, '--quiet'], { stdio: 'ignore' });
  const nat = JSON.parse(fs.readFileSync(path.join(dir, 'model.json'), 'utf8'));
  const text = fs.readFileSync(path.join(dir, 'scene.tracks'), 'utf8');
  const tr = mvg.parseTracks(text, 'mvg');
  // the WASM synth gives the same observations as the native one
  const preset = args.includes('--table1') ? 1 : 2;
  const num = (k) => { const i = args.indexOf(k); return i >= 0 ? +args[i + 1] : undefined; };
  const sc = mvg.synth({ preset, views: num('--views'), points: num('--points'), sigma: num('--noise'), seed: num('--seed') });
  let smax = 0;
  for (let i = 0; i < tr.obs.length; i++) smax = Math.max(smax, rel(sc.tracks.obs[i], tr.obs[i]) * (tr.obs[i] === 0 ? 0 : 1));
  check(sc.tracks.obs.length === tr.obs.length && smax <= 1e-12, `${name}: wasm synth = native synth (libm may differ in the last bit) (max rel ${smax.toExponential(2)})`);
  const r = mvg.reconstruct(tr, {});
  const Kn = nat.K.flat();
  let worst = 0, identical = true, worstWhat = '';
  const cmp = (a, b, what) => {
    if (a !== b) identical = false;
    if (b !== 0 || a !== 0) {
      const d = Math.abs(a - b) / Math.max(Math.abs(b), 1);
      if (d > worst) { worst = d; worstWhat = what; }
    }
  };
  for (let i = 0; i < 9; i++) cmp(r.K[i], Kn[i], 'K');
  // The RMS is at a minimum of the bundle's cost: first-order insensitive to
  // where, within its stopping rule, each build stopped - it must agree to
  // rounding (libm differs in the last bit between the builds); noise-free
  // the RMS is itself a rounding error (~1e-12 px), hence the absolute term.
  check(Math.abs(r.rms - nat.rms_px) <= 1e-12 * nat.rms_px + 1e-10,
    `${name}: RMS ${nat.rms_px.toExponential(3)} px agrees with native to ${Math.abs(r.rms - nat.rms_px).toExponential(2)} px`);
  const sd = nat.K_std;
  cmp(r.Kstd.ku, sd.k_u, 'Kstd'); cmp(r.Kstd.kv, sd.k_v, 'Kstd'); cmp(r.Kstd.s, sd.skew, 'Kstd'); cmp(r.Kstd.pu, sd.p_u, 'Kstd'); cmp(r.Kstd.pv, sd.p_v, 'Kstd');
  nat.views.forEach((v, i) => {
    check(r.cameras[i].ok === v.ok, `${name}: view ${i} ok flag`);
    if (!v.ok) return;
    v.R.flat().forEach((x, k) => cmp(r.cameras[i].R[k], x, 'R'));
    v.t.forEach((x, k) => cmp(r.cameras[i].t[k], x, 't'));
    cmp(r.cameras[i].rms, v.rms_px, 'view RMS');
  });
  let npts = 0;
  for (const p of nat.points) { npts++; p.X.forEach((x, k) => cmp(r.points.X[3 * p.track + k], x, 'X')); }
  check(npts === r.points.ok.reduce((a, b) => a + b, 0), `${name}: same points estimated (${npts})`);
  // Relative to max(|x|, 1): pixel, rotation and unit-scale quantities.  The
  // parameters themselves are only determined to the bundle's stopping rule
  // (relative cost decrease ftol = 1e-12, src/recon/recon_ebundle.c): with
  // n ~ 1600 residuals that leaves them ~sqrt(2 ftol n) ~ 6e-5 of their
  // standard deviation, itself <= 1e-3 of their size here, so two builds whose
  // libm differs in the last bit may stop ~1e-7 apart.
  check(worst <= 1e-7, `${name}: K, Kstd, R, t, X agree with native to ${worst.toExponential(2)}, worst in ${worstWhat} (${identical ? 'bit-identical' : 'not bit-identical'})`);
  if (!identical) allIdentical = false;
  check(nat.status === r.report.status, `${name}: status ${r.report.status}`);
}
console.log(`bit-identical with native on all scenes: ${allIdentical ? 'yes' : 'no'}`);

// Kanatani's route (method 'factorization') against `mvg reconstruct --method factorization`.
{
  const dir = path.join(work, 'table2-s1');
  execFileSync(cli, ['reconstruct', path.join(dir, 'scene.tracks'), '--method', 'factorization', '--out',
    path.join(dir, 'fact'), '--quiet'], { stdio: 'ignore' });
  const nat = JSON.parse(fs.readFileSync(path.join(dir, 'fact', 'model.json'), 'utf8'));
  const tr = mvg.parseTracks(fs.readFileSync(path.join(dir, 'scene.tracks'), 'utf8'), 'mvg');
  const stages = [];
  const r = mvg.reconstruct(tr, { method: 'factorization', onProgress: (s, name) => { stages.push(name); return false; } });
  let worst = 0;
  const cmp = (a, b) => { if (b !== 0 || a !== 0) worst = Math.max(worst, Math.abs(a - b) / Math.max(Math.abs(b), 1)); };
  nat.K.flat().forEach((x, i) => cmp(r.K[i], x));
  cmp(r.rms, nat.rms_px);
  for (const p of nat.points) p.X.forEach((x, k) => cmp(r.points.X[3 * p.track + k], x));
  check(worst <= 1e-9 && r.report.method === 'factorization', `factorization: K, RMS, X agree with native to ${worst.toExponential(2)} (daqPoor ${r.report.daqPoor}, searched ${r.report.searched})`);
  check(stages.join('|') === 'projective reconstruction (factorization)|dual absolute quadric|Euclidean bundle', `factorization stages: ${stages.join(', ')}`);
  expectErrLater = () => mvg.reconstruct(tr, { method: 'bogus' });
}

// Gross mismatches.  (a) `mvg synth --mismatches 0.1`: the same verdicts as
// the native CLI (outliers, counts, noise, threshold) and they are the
// injected ones (truth.json lists them).
{
  const dir = path.join(work, 'mism-native');
  fs.mkdirSync(dir, { recursive: true });
  execFileSync(cli, ['synth', '--table2', '--noise', '1', '--seed', '4', '--mismatches', '0.1', '--out', dir], { stdio: 'ignore' });
  execFileSync(cli, ['reconstruct', path.join(dir, 'scene.tracks'), '--out', dir, '--quiet'], { stdio: 'ignore' });
  const nat = JSON.parse(fs.readFileSync(path.join(dir, 'model.json'), 'utf8'));
  const truth = JSON.parse(fs.readFileSync(path.join(dir, 'truth.json'), 'utf8'));
  const tr = mvg.parseTracks(fs.readFileSync(path.join(dir, 'scene.tracks'), 'utf8'), 'mvg');
  const r = mvg.reconstruct(tr, {});
  const key = (o) => o.map(([v, j]) => `${v},${j}`).sort().join(' ');
  check(r.nOutliers === nat.n_outliers && key(r.outliers) === key(nat.outliers),
    `native mismatches: ${r.nOutliers} outliers, the same [view, track] list as the CLI's model.json (${nat.n_outliers})`);
  check(rel(r.noisePx, nat.noise_px) <= 1e-7 && rel(r.thresholdPx, nat.threshold_px) <= 1e-7,
    `native mismatches: noise ${r.noisePx.toFixed(4)} px, threshold ${r.thresholdPx.toFixed(4)} px as native (${nat.noise_px.toFixed(4)}, ${nat.threshold_px.toFixed(4)})`);
  check(nat.views.every((v, i) => v.inliers === r.viewInliers[i] && r.cameras[i].inliers === v.inliers),
    `native mismatches: per-view inliers ${Array.from(r.viewInliers).join(' ')}`);
  execFileSync(cli, ['reconstruct', path.join(dir, 'scene.tracks'), '--method', 'factorization', '--out', path.join(dir, 'fact'), '--quiet'], { stdio: 'ignore' });
  const natf = JSON.parse(fs.readFileSync(path.join(dir, 'fact', 'model.json'), 'utf8'));
  const rf = mvg.reconstruct(tr, { method: 'factorization' });
  check(rf.nOutliers === natf.n_outliers && key(rf.outliers) === key(natf.outliers) && rf.report.sequentialProjective &&
    rf.warnings.some((w) => /mismatch/.test(w)),
    `native mismatches, factorization route: ${rf.nOutliers} outliers as the CLI's, outliers as missing data (sequential stage)`);
  const inj = new Set(truth.outliers.map(([v, j]) => `${v},${j}`));
  const hit = r.outliers.filter(([v, j]) => inj.has(`${v},${j}`)).length;
  check(hit >= 0.9 * r.nOutliers && hit >= 0.9 * truth.n_outliers,
    `native mismatches: precision ${(hit / r.nOutliers).toFixed(3)}, recall ${(hit / truth.n_outliers).toFixed(3)} (${truth.n_outliers} injected)`);
}

// (b) injected on the JS side into a WASM synth scene (seeded): found;
// flags per observation agree with the outlier list and the counts.
{
  const sc = mvg.synth({ preset: 2, sigma: 1, seed: 9 });
  const { tracks, bad, n } = injectMismatches(sc.tracks, 0.1, 9);
  const again = injectMismatches(sc.tracks, 0.1, 9);
  check(n > 40 && n < 110 && again.n === n && again.tracks.obs.every((x, i) => x === tracks.obs[i]),
    `injectMismatches: ${n} of ${bad.length} observations replaced, reproducibly`);
  const r = mvg.reconstruct(tracks, {});
  let tp = 0, flagged = 0;
  const perView = new Int32Array(tracks.nViews);
  for (let k = 0; k < bad.length; k++) {
    const v = tracks.obs[4 * k], used = r.cameras[v].ok && r.points.ok[tracks.obs[4 * k + 1]];
    if (r.inliers[k]) perView[v]++;
    if (used && !r.inliers[k]) { flagged++; tp += bad[k]; }
  }
  check(r.nOutliers > 0 && flagged === r.nOutliers && perView.every((c, i) => c === r.viewInliers[i]),
    `JS mismatches: nOutliers ${r.nOutliers} = flags set to 0; per-view inliers agree`);
  check(tp >= 0.9 * flagged && tp >= 0.9 * n, `JS mismatches: ${tp} of ${flagged} flagged are injected (precision ${(tp / flagged).toFixed(3)}, recall ${(tp / n).toFixed(3)})`);
  check(r.noisePx > 0.7 && r.noisePx < 1.6 && r.thresholdPx > 2 * r.noisePx && r.warnings.some((w) => /mismatch/.test(w)),
    `JS mismatches: noise ${r.noisePx.toFixed(3)} px (sigma 1), threshold ${r.thresholdPx.toFixed(3)} px, warning said`);
  const plyPts = resultToPLY(r).split('\n').filter((l) => / 200 200 200$/.test(l)).length;
  check(plyPts === Array.from(r.points.inliers).filter((c, j) => r.points.ok[j] && c >= 2).length, `JS mismatches: PLY has the ${plyPts} points with two inliers`);
  const r4 = mvg.reconstruct(tracks, { inlierThreshold: 4 });
  check(r4.thresholdPx === 4 && r4.nOutliers > 0, `inlierThreshold 4: threshold ${r4.thresholdPx} px, ${r4.nOutliers} outliers`);
  const rn = mvg.reconstruct(sc.tracks, { robust: false });
  check(rn.nOutliers === 0 && rn.noisePx === null && rn.thresholdPx === null, `robust false: nothing tested (nOutliers ${rn.nOutliers}, noisePx ${rn.noisePx})`);
  const rc = mvg.reconstruct(sc.tracks, {});
  check(rc.nOutliers <= 3, `clean scene: ${rc.nOutliers} outliers flagged`);
  expectErrLater2 = () => mvg.reconstruct(tracks, { inlierThreshold: -1 });
}

// The calibration model (mvg/recon.h "the calibration model chosen"):
// chosen by default, forced by the options exactly as the CLI's flags
// (the same K and figures as its model.json), the factorization route's
// "no selection", an ambiguous three-view scene with its alternative.
const calibErrs = [];
{
  const sc = mvg.synth({ preset: 2, sigma: 1, seed: 2 });
  const dir = path.join(work, 'calib');
  fs.mkdirSync(dir, { recursive: true });
  execFileSync(cli, ['synth', '--table2', '--noise', '1', '--seed', '2', '--out', dir], { stdio: 'ignore' });
  const tr = mvg.parseTracks(fs.readFileSync(path.join(dir, 'scene.tracks'), 'utf8'), 'mvg');
  const cases = [
    ['default', [], {}],
    ['full K', ['--full-k'], { fullK: true }],
    ['square pixels', ['--square-pixels'], { squarePixels: true }],
    ['zero skew', ['--zero-skew'], { zeroSkew: true }],
    ['principal point', ['--principal-point', '500.5', '402'], { principalPoint: [500.5, 402] }],
    ['zero skew + square pixels + principal point', ['--zero-skew', '--square-pixels', '--principal-point', '500.5', '402'],
      { zeroSkew: true, squarePixels: true, principalPoint: [500.5, 402] }],
    ['factorization', ['--method', 'factorization'], { method: 'factorization' }],
    ['factorization, square pixels', ['--method', 'factorization', '--square-pixels'], { method: 'factorization', squarePixels: true }],
  ];
  for (const [name, flags, opts] of cases) {
    const out = path.join(dir, name.replace(/[^a-z]+/g, '-'));
    execFileSync(cli, ['reconstruct', path.join(dir, 'scene.tracks'), ...flags, '--out', out, '--quiet'], { stdio: 'ignore' });
    const nat = JSON.parse(fs.readFileSync(path.join(out, 'model.json'), 'utf8'));
    const r = mvg.reconstruct(tr, opts), c = r.calibration, Kn = nat.K.flat();
    const fact = opts.method === 'factorization';
    const kSame = Kn.every((x, i) => Math.abs(r.K[i] - x) <= 1e-7 * Math.abs(Kn[4]));
    const forced = flags.some((f) => f !== '--method' && f !== 'factorization');
    check(c.model === nat.calibration_model && r.calibrationModel === c.model && kSame && c.reason === nat.calibration.reason &&
      c.candidates.length === nat.calibration.candidates.length &&
      c.selection === (fact ? 'none' : forced ? 'forced' : 'chosen'),
    `calibration, ${name}: ${c.model} (${c.selection}: ${c.reason}), ${c.candidates.length} candidates, K as the CLI's ${flags.join(' ') || '(no flag)'}`);
    // the K obeys the model named
    // (MVG_RECON_FIXED_PU 8, FIXED_PV 16: the coordinate held where
    // c.principalPoint says, the given point when forced)
    const fl = c.flags, pp = c.principalPoint;
    const obeys = (!(fl & 1) || r.K[1] === 0) && (!(fl & 2) || r.K[0] === r.K[4]) &&
      (!(fl & 8) || Math.abs(r.K[2] - pp[0]) <= 1e-9 * r.K[4]) &&
      (!(fl & 16) || Math.abs(r.K[5] - pp[1]) <= 1e-9 * r.K[4]) &&
      (!(fl & 24) || forced || (pp[0] === null) === !(fl & 8)) &&
      ((fl & 1) || r.K[1] !== 0) && ((fl & 2) || r.K[0] !== r.K[4]);
    check(obeys && c.free.length === 5 - ((fl & 1) ? 1 : 0) - ((fl & 2) ? 1 : 0) - ((fl & 8) ? 1 : 0) - ((fl & 16) ? 1 : 0),
      `calibration, ${name}: K obeys ${c.model} (k_u ${r.K[0].toFixed(2)} k_v ${r.K[4].toFixed(2)} s ${r.K[1].toFixed(3)} p ${r.K[2].toFixed(2)}, ${r.K[5].toFixed(2)}), free ${c.free.join(' ')}`);
    if (fact) {
      check(c.candidates.length === 0 && c.bestCost === null && !c.ambiguous && c.alternatives.length === 0 && /^no selection/.test(c.reason),
        `calibration, ${name}: no figures (candidates [], bestCost null)`);
    } else {
      // the figures: C = n_obs RMS^2 (the RMS over the bundle's observations), sigma^2 = C / dof < C / (n_obs - params)
      const k = c.candidates[c.candidates.length - 1];
      check(k.model === c.model && k.ladderIndex === c.ladderIndex && Math.abs(k.cost - k.nObs * k.rms * k.rms) <= 1e-9 * k.cost && k.sigma > 0 &&
        k.K.every((x, i) => Math.abs(x - r.K[i]) <= 0.01 * r.K[4]) && k.Kstd.kv > 0 && (fl & 8 ? k.Kstd.pu === 0 : k.Kstd.pu > 0),
      `calibration, ${name}: candidate ${k.model} cost ${k.cost.toFixed(2)} px^2 = ${k.nObs} x RMS^2 (${k.rms.toFixed(4)} px), sigma ${k.sigma.toFixed(4)}, sd(k_v) ${k.Kstd.kv.toFixed(3)}`);
      // each candidate's verdict and the figures it is judged by, as the CLI's model.json has them
      const near = (x, y) => (x === null ? y === null : Math.abs(x - y) <= 1e-9 * Math.max(1, Math.abs(y)));
      const bad = c.candidates.filter((q, i) => {
        const n = nat.calibration.candidates[i];
        return !(q.verdict === n.verdict && q.plausible === n.plausible && q.chi2Against === n.chi2_against &&
          near(q.aspect, n.aspect) && near(q.skewOverKu, n.skew_over_k_u) && near(q.fieldDeg, n.field_deg) &&
          near(q.ppOffsetFrames, n.pp_offset_frames) && typeof q.verdictCode === 'number' && (q.implausible === 0) === (q.plausible === 'plausible'));
      });
      check(bad.length === 0 && c.alternatives.length === nat.calibration.alternatives.length &&
        c.alternatives.every((q, i) => q.plausible === nat.calibration.alternatives[i].plausible),
      `calibration, ${name}: verdicts as model.json's (${c.candidates.map((q) => `${q.model}: ${q.verdict}; ${q.plausible}; aspect ${q.aspect.toFixed(3)}; chi2 against ${q.chi2Against}`).join(' | ')})`);
      const given = forced && (fl & 24) === 24;
      check(c.principalPointSource === (given ? 'given' : fl & 24 ? c.principalPointSource : 'none') &&
        (given ? c.principalPoint[0] === 500.5 && c.principalPoint[1] === 402
          : fl & 24 ? c.principalPointSource !== 'none' && c.principalPointSource !== 'given' : c.principalPoint === null),
      `calibration, ${name}: principal point held ${JSON.stringify(c.principalPoint)} (${c.principalPointSource})`);
    }
  }
  // Table 1, sigma 1, seed 3: the full K is weak, a reduced model is taken;
  // every candidate before the chosen one was weakly determined (why the
  // descent went on) and names its weak direction
  const t1 = mvg.reconstruct(mvg.synth({ preset: 1, sigma: 1, seed: 3 }).tracks).calibration;
  const iChosen = t1.candidates.findIndex((k) => k.model === t1.model);
  check(t1.selection === 'chosen' && t1.model !== 'full' && iChosen > 0 &&
    t1.candidates.slice(0, iChosen).every((k) => !k.determined && k.weak !== 'none' && k.weak.length > 0) &&
    t1.candidates.slice(1).every((k) => k.chi2Limit > 0 && k.nFixed > 0),
  `calibration, Table 1 sigma 1 seed 3: ${t1.model} chosen after ${t1.candidates.slice(0, iChosen).map((k) => `${k.model} (weak: ${k.weak})`).join(', ')}; chi2 ${t1.candidates.slice(1).map((k) => `${k.chi2.toFixed(2)}/${k.chi2Limit}`).join(', ')}`);
  // Table 1, sigma 1, seed 10: ambiguous - another plausible K within the noise
  // (sigma 0.5 was it until session 8's stage-5 analytic Jacobian; as tests/test_calib_select.c)
  const ra = mvg.reconstruct(mvg.synth({ preset: 1, sigma: 1, seed: 10 }).tracks), ca = ra.calibration;
  const kc = ca.candidates.find((k) => k.model === ca.model), a = ca.alternatives[0];
  const chi2_99 = { 5: 15.0863, 4: 13.2767, 3: 11.3449 };   // chi^2_0.99 by the model's free entries
  const lim = (c) => chi2_99[c.free.length] * c.candidates.find((k) => k.model === c.model).sigma ** 2;
  check(ca.ambiguous && (ra.report.warningBits & 0x8000) !== 0 && ra.warnings.some((w) => /ambiguous/.test(w)) && a &&
    a.cost >= ca.bestCost && a.cost - ca.bestCost <= lim(ca) && a.behind === 0 && a.implausible === 0 && a.plausible === 'plausible' &&
    [0, 1, 2, 4, 5].some((i) => Math.abs(a.K[i] - ra.K[i]) > 0.01 * ra.K[4]) && kc,
  `calibration ambiguous (Table 1 sigma 1 seed 10, ${ca.model}): best C ${ca.bestCost.toFixed(3)}, alternative C ${a && a.cost.toFixed(3)} ` +
    `(${a && a.plausible}; p_v ${a && a.K[5].toFixed(1)} against ${ra.K[5].toFixed(1)})`);
  // Table 1, sigma 2, seed 44: the alternative within the noise has p_v ~ -870 -
  // implausible (the principal point far off the frame): listed, not ambiguous
  const rb = mvg.reconstruct(mvg.synth({ preset: 1, sigma: 2, seed: 44 }).tracks), cb = rb.calibration;
  const b = cb.alternatives.find((q) => q.cost - cb.bestCost <= lim(cb));
  check(!cb.ambiguous && (rb.report.warningBits & 0x8000) === 0 && b && b.implausible !== 0 && /principal point/.test(b.plausible),
    `calibration not ambiguous (Table 1 sigma 2 seed 44, ${cb.model}): alternative C ${b && b.cost.toFixed(3)} within the margin, ` +
    `p_v ${b && b.K[5].toFixed(1)}: ${b && b.plausible}`);
  // bad options: a clear MVG_EINVAL before any work (kept for expectErr below)
  calibErrs.push(
    [() => mvg.reconstruct(tr, { fullk: true }), /option 'fullk' unknown/, 'unknown option'],
    [() => mvg.reconstruct(tr, { squarePixels: 'yes' }), /squarePixels: expected true or false, got 'yes'/, 'squarePixels a string'],
    [() => mvg.reconstruct(tr, { principalPoint: [320] }), /principalPoint: expected \[x, y\]/, 'principalPoint of one number'],
    [() => mvg.reconstruct(tr, { principalPoint: [NaN, 240] }), /principalPoint: expected \[x, y\]/, 'principalPoint NaN'],
    [() => mvg.reconstruct(tr, { principalPoint: '320,240' }), /principalPoint: expected \[x, y\]/, 'principalPoint a string'],
    [() => mvg.reconstruct(tr, { method: 'factorization', principalPoint: [320, 240] }), /Hartley's route only/, 'principalPoint on the factorization route'],
    [() => mvg.reconstruct(tr, 'fast'), /options: expected an object/, 'options a string']);
}

// Errors: readable, with the status name.
const expectErr = (f, status, re, what) => {
  try { f(); check(false, `${what}: no error thrown`); } catch (e) {
    check(e instanceof MvgError && e instanceof Error && e.status === status && re.test(e.message), `${what}: ${e.message}`);
  }
};
expectErr(() => mvg.parseTracks('mvg-tracks 1\nviews 3\ntracks 2\n0 0 1.0\n', 'mvg'), 'MVG_EPARSE', /:4:/, 'malformed track line');
expectErr(() => mvg.parseTracks('hello\n', 'mvg'), 'MVG_EPARSE', /tracks/, 'bad magic');
expectErr(() => mvg.parseTracks('0 1\n* 0\n', 'oxford', { corners: ['1 2\n'] }), 'MVG_EIO', /corners/, 'oxford: missing corner file');
expectErr(() => mvg.reconstruct({ nViews: 2, nTracks: 3, obs: new Float64Array([0, 0, 1, 2, 5, 0, 1, 2]) }), 'MVG_EINVAL', /./, 'observation out of range');
expectErr(() => mvg.reconstruct({ nViews: 2, nTracks: 8, obs: mvg.synth({ views: 2, points: 8 }).tracks.obs }), 'MVG_EDEGENERATE', /stage/, 'two views only');
expectErr(() => mvg.synth({ preset: 2, sigma: NaN }), 'MVG_EINVAL', /invalid/, 'synth: negative sigma');
expectErr(expectErrLater, 'MVG_EINVAL', /expected 'hartley' or 'factorization'/, 'unknown method');
expectErr(expectErrLater2, 'MVG_EINVAL', /inlierThreshold -1/, 'negative inlier threshold');
for (const [f, re, what] of calibErrs) expectErr(f, 'MVG_EINVAL', re, what);

// Oxford layout through MEMFS
const ox = path.join(process.env.MVG_DATA || '../shared/data', 'oxford-house');
if (fs.existsSync(ox)) {
  const nv = fs.readdirSync(ox).find((f) => f.endsWith('.nview-corners'));
  if (nv) {
    const base = nv.replace(/\.nview-corners$/, '');
    const corners = fs.readdirSync(ox).filter((f) => f.startsWith(base + '.') && f.endsWith('.corners')).sort()
      .map((f) => fs.readFileSync(path.join(ox, f), 'utf8'));
    const t = mvg.parseTracks(fs.readFileSync(path.join(ox, nv), 'utf8'), 'oxford', { name: nv, corners });
    check(t.nViews === corners.length && t.nTracks > 0, `oxford house parsed: ${t.nViews} views, ${t.nTracks} tracks, ${t.obs.length / 4} observations`);
    // the default run holds only the weak coordinate p_v (ladder model 3,
    // mvg/recon.h): p_u free and estimated, principalPoint [null, v]
    const h = mvg.reconstruct(t), hc = h.calibration, last = hc.candidates[hc.candidates.length - 1];
    check(hc.model === 'zero-skew+square-pixels+fixed-pv' && hc.flags === (1 | 2 | 16) && hc.ladderIndex === 3 &&
      hc.free.join(' ') === 'p_u k_v' && hc.principalPoint[0] === null && Math.abs(hc.principalPoint[1] - h.K[5]) <= 1e-9 * h.K[4] &&
      last.ladderIndex === 3 && last.Kstd.pv === 0 && last.Kstd.pu > 0 && last.nFixed === 3,
    `oxford house default: ${hc.model} (${hc.reason}), free ${hc.free.join(' ')}, principal point held ${JSON.stringify(hc.principalPoint)}, ` +
      `candidates ${hc.candidates.map((q) => `${q.model} [${q.ladderIndex}] chi2 ${q.chi2.toFixed(2)}/${q.chi2Limit.toFixed(2)}`).join(', ')}`);
    const hm = JSON.parse(resultToJSON(h));
    check(hm.calibration_model === hc.model && hm.calibration.principal_point_held[0] === null &&
      hm.calibration.principal_point_held[1] === hc.principalPoint[1],
    `oxford house default, model.json: principal_point_held ${JSON.stringify(hm.calibration.principal_point_held)}`);
  }
} else console.log('skip oxford house (data absent)');

// Progress reaches every stage, in order; stopping gives MVG_ECALLBACK.
const small = mvg.synth({ preset: 1, sigma: 0.5, seed: 4 }).tracks;
const tiny = mvg.synth({ preset: 1, points: 12, sigma: 0.5, seed: 4 }).tracks;
const seen = [];
mvg.reconstruct(small, { onProgress: (s) => { seen.push(s); return false; } });
check(seen[0] === 1 && seen[1] === 2 && seen[seen.length - 1] === 6 && seen.every((x, i) => i === 0 || x >= seen[i - 1] || x === 5), `progress stages ${seen.join(',')}`);
expectErr(() => mvg.reconstruct(small, { onProgress: (s) => s === 3 }), 'MVG_ECALLBACK', /stage 3/, 'progress stop');

// Leak check: 1000 calls, heap in use and memory size flat.
const before = mvg.heapUsed(), mem0 = mvg.memorySize();
for (let i = 0; i < 1000; i++) {
  mvg.reconstruct(tiny, { bundle: i % 2 === 0 });
  if (i % 100 === 0) { try { mvg.parseTracks('bad', 'mvg'); } catch (e) { /* expected */ } mvg.synth({ preset: 1 }); }
}
const after = mvg.heapUsed(), mem1 = mvg.memorySize();
check(after === before && mem1 === mem0, `1000 calls: malloc in use ${before} -> ${after} bytes, memory ${mem0} -> ${mem1} bytes`);

// Parse errors name the file the caller gave, never the MEMFS path.
expectErr(() => mvg.parseTracks('mvg-tracks 1\nviews 3\ntracks 2\n0 0 1.0\n', 'mvg', { name: 'my scan (2).tracks' }),
  'MVG_EPARSE', /^MVG_EPARSE: my scan \(2\)\.tracks:4: /, 'parse error names the given file');
try { mvg.parseTracks('bad', 'mvg', { name: 'x.tracks' }); } catch (e) { check(!/mvgparse/.test(e.message), `no internal path in "${e.message}"`); }
expectErr(() => mvg.parseTracks('0 1\n0 *\n', 'oxford', { name: 'scan.nview-corners', corners: ['1 2\n', 'oops\n'] }),
  'MVG_EPARSE', /scan\.001\.corners/, 'oxford: the corner file named as the caller would');
expectErr(() => mvg.parseTracks('x', 'bogus'), 'MVG_EINVAL', /format 'bogus'/, 'unknown format');
// The readers' messages in the module (its own strtod and snprintf,
// wasm/libc_small.c) are the native CLI's, word for word, on malformed
// files: numbers strtod stops inside, overflow, counts, long lines, the
// Oxford reader's %03d corner names and %ld counts.
{
  const dir = path.join(work, 'parse-errors');
  fs.mkdirSync(dir, { recursive: true });
  const head = 'mvg-tracks 1\nviews 3\ntracks 2\n';
  const cases = [
    ['mvg', head + '0 0 1.0\n'], ['mvg', 'hello\n'], ['mvg', 'mvg-tracks 2\n'],
    ['mvg', 'mvg-tracks 1\n  viewsx 3\n'], ['mvg', 'mvg-tracks 1\nviews\n'], ['mvg', 'mvg-tracks 1\nviews 99999999999\n'],
    ['mvg', 'mvg-tracks 1\n\tviews 3 x\n'], ['mvg', head + '0 0 1e999 2\n'], ['mvg', head + '0 0 1.5e 2\n'],
    ['mvg', head + '0 0 - 2\n'], ['mvg', head + '0 0 0x1p3q 2\n'], ['mvg', head + '0 0 infx 2\n'],
    ['mvg', head + '0 0 nan(1 2\n'], ['mvg', head + '0 5 1 2\n'], ['mvg', head + '0 0 1 2 3\n'],
    ['mvg', 'mvg-tracks 1\n' + 'x'.repeat(9000) + '\n'], ['mvg', head + '0 0 1 2\n0 0 3 4\n'],
    ['oxford', '0 5\n', ['1 2\n', '3 4\n']], ['oxford', '0 0\n', ['1 2\n', '3 4.5.6\n']],
    ['oxford', '0 *\n* 0\n1 x\n', ['1 2\n3 4\n', '5 6\n']],
  ];
  cases.forEach(([format, text, corners], i) => {
    const name = format === 'oxford' ? `c${i}.nview-corners` : `c${i}.tracks`;
    const file = path.join(dir, name);
    fs.writeFileSync(file, text);
    (corners || []).forEach((c, j) => fs.writeFileSync(path.join(dir, `c${i}.${String(j).padStart(3, '0')}.corners`), c));
    let native = null;
    try { execFileSync(cli, ['reconstruct', file, '--out', dir, '--quiet'], { stdio: ['ignore', 'ignore', 'pipe'] }); }
    catch (e) { native = String(e.stderr).trim(); }
    let wasm = null;
    try { mvg.parseTracks(text, format, { name, corners }); } catch (e) { wasm = e.message; }
    const pre = `mvg reconstruct: ${dir}/`;
    const nat = native && native.startsWith(pre) ? native.slice(pre.length) : null;
    check(nat !== null && wasm !== null && wasm.replace(/^MVG_E[A-Z]+: /, '') === nat,
      `parse error ${i} (${format}) as the native CLI's: ${wasm} | native: ${native}`);
  });
}
expectErr(() => mvg.reconstruct(null), 'MVG_EINVAL', /tracks/, 'reconstruct(null)');
{
  const r = mvg.reconstruct(small, { bundle: false });
  check(r.Kstd === null && r.report.covarianceOk === false, 'no bundle: Kstd null (no covariance)');
  const r2 = mvg.reconstruct(small, {});
  check(r2.Kstd !== null && r2.Kstd.ku > 0 && r2.report.covarianceOk, `bundle: Kstd k_u ${r2.Kstd.ku.toFixed(3)}`);
}

// The Worker API (worker_threads here; a Web Worker in browser_test.mjs):
// the same results as the synchronous calls, progress as callbacks and
// events, failures as MvgError with the report, abort and terminate.
{
  const before = new Set(Object.getOwnPropertyNames(globalThis));
  const w = createWorker();
  const sc = await w.synth({ preset: 2, sigma: 1, seed: 1 });
  const ref = mvg.synth({ preset: 2, sigma: 1, seed: 1 });
  check(sc.tracks.obs instanceof Float64Array && sc.tracks.obs.every((x, i) => x === ref.tracks.obs[i]), 'worker synth = synchronous synth');
  const cbs = [], evs = [];
  const onEv = (e) => evs.push(e.detail.stage);
  w.addEventListener('progress', onEv);
  const rw = await w.reconstruct(sc.tracks, { onProgress: (st, name) => cbs.push(`${st}:${name}`) });
  w.removeEventListener('progress', onEv);
  const rs = mvg.reconstruct(ref.tracks, {});
  check(rw.K.every((x, i) => x === rs.K[i]) && rw.rms === rs.rms && rw.nOutliers === rs.nOutliers &&
    rw.inliers instanceof Uint8Array && rw.points.X.every((x, i) => x === rs.points.X[i]),
  `worker reconstruct = synchronous reconstruct bit for bit (k_u ${rw.K[0].toFixed(4)}, ${rw.nOutliers} outliers)`);
  check(cbs.length >= 5 && cbs[0] === '1:projective reconstruction' && evs.join() === cbs.map((c) => c.split(':')[0]).join(),
    `worker progress: ${cbs.length} callbacks = events (${evs.join(',')})`);
  check(resultToJSON(rw) === resultToJSON(rs), 'resultToJSON of the worker result = of the synchronous one');
  try { await w.reconstruct({ nViews: 2, nTracks: 8, obs: mvg.synth({ views: 2, points: 8 }).tracks.obs }); check(false, 'worker: two views accepted'); }
  catch (e) { check(e instanceof MvgError && e.status === 'MVG_EDEGENERATE' && e.report && e.report.stage === 0 && e.warnings.length > 0, `worker failure: ${e.message} (report stage ${e.report && e.report.stage}, ${e.warnings && e.warnings.length} warnings)`); }
  try { await w.parseTracks('hello\n', 'mvg', { name: 'w.tracks' }); check(false, 'worker: bad file parsed'); }
  catch (e) { check(e instanceof MvgError && e.status === 'MVG_EPARSE' && /w\.tracks/.test(e.message), `worker parse error: ${e.message}`); }
  // abort: the running call rejects with MVG_ECALLBACK (the code the synchronous stop gives); the next call starts a fresh worker
  const big = mvg.synth({ preset: 2, views: 30, points: 300, sigma: 1, seed: 2 }).tracks;
  const ctl = new AbortController();
  let stageAtAbort = -1;
  const pr = w.reconstruct(big, { signal: ctl.signal, onProgress: (st) => { if (stageAtAbort < 0) { stageAtAbort = st; ctl.abort(); } } });
  let code = null;
  try { await pr; } catch (e) { code = e.code; check(e instanceof MvgError && e.status === 'MVG_ECALLBACK', `abort at stage ${stageAtAbort}: ${e.message}`); }
  check(code === STATUS.MVG_ECALLBACK && code === 9, `abort code ${code} = MVG_ECALLBACK`);
  const again = await w.reconstruct(small);
  check(again.report.status === 'MVG_OK', 'after abort the next call runs in a fresh worker');
  const pending = w.reconstruct(big);
  w.terminate();
  try { await pending; check(false, 'terminate: call resolved'); } catch (e) { check(e.status === 'MVG_ECALLBACK', `terminate rejects the call in flight: ${e.message}`); }
  const added = Object.getOwnPropertyNames(globalThis).filter((k) => !before.has(k));
  check(added.length === 0 && typeof globalThis.require === 'undefined' && typeof globalThis.__dirname === 'undefined',
    `nothing written to globalThis (${added.join(', ') || 'none'}; require, __dirname undefined)`);
}

if (failures) { console.log(`node_test: ${failures} FAILED`); process.exit(1); }
console.log('node_test: all passed');
