// The demo page: UI, the package's Worker API (createWorker), canvas orbit
// view, RMS bars, observations.
import { createWorker, injectMismatches, resultToJSON, resultToPLY } from './lib/mvg.js';

const $ = (id) => document.getElementById(id);
const mvg = createWorker();            // lib/worker.js: the reconstruction runs off the page's thread
let result = null, truth = null, files = { json: '', ply: '' };
let yaw = 0.6, pitch = 0.3, zoom = 1, drawn = 0;
// the observations, the result's inlier flags, the injected mismatches
let obs = null, inl = null, bad = null, sel = 0, obsDrawn = { inliers: 0, outliers: 0, view: -1 };
let running = null;                    // AbortController of the run in flight
const plain = (v) => JSON.parse(JSON.stringify(v, (k, x) => (ArrayBuffer.isView(x) ? Array.from(x) : x)));
window.mvgDemo = { state: () => ({ result: result && plain(result), truth, drawn, obsDrawn, error: $('error').textContent,
  stage: $('stage').textContent, outliers: $('outl').textContent, hint: $('hint').style.display !== 'none',
  warnings: Array.from(document.querySelectorAll('#warnings li'), (li) => li.textContent),
  ktable: $('ktable').rows.length, json: files.json, calibration: $('calmodel').textContent,
  candidates: Array.from(document.querySelectorAll('#calcands li'), (li) => li.textContent),
  ambiguity: $('calamb').textContent }), selectView: (v) => { sel = v; drawObs(); } };

// The calibration model the user asks for, as the API's options (the CLI's
// --full-k, --zero-skew, --square-pixels, --principal-point X Y); the
// principal point's text goes to the API as typed (a bad one is its error).
$('calib').onchange = () => { $('ppbox').hidden = $('calib').value !== 'zssppp'; };
function calibOptions() {
  const v = $('calib').value, num = (id) => ($(id).value.trim() === '' ? NaN : Number($(id).value));
  if (v === 'full') return { fullK: true };
  if (v === 'zs') return { zeroSkew: true };
  if (v === 'sp') return { squarePixels: true };
  if (v === 'zssp') return { zeroSkew: true, squarePixels: true };
  if (v === 'zssppp') return { zeroSkew: true, squarePixels: true, principalPoint: [num('ppx'), num('ppy')] };
  return {};
}

$('preset').onchange = () => {
  const t1 = $('preset').value === '1';
  $('views').value = t1 ? 3 : 15; $('points').value = 50;
};

// Forget the shown result: tables, lists, canvases, downloads.
function clearResult() {
  result = null; obs = inl = bad = null; files = { json: '', ply: '' };
  $('ktable').innerHTML = ''; $('rms').textContent = ''; $('outl').textContent = '';
  $('calmodel').textContent = ''; $('calcands').replaceChildren(); $('calamb').textContent = '';
  $('warnings').replaceChildren(); $('dljson').disabled = $('dlply').disabled = true;
  draw(); showBars(); drawObs();
}

function showWarnings(list) {
  $('warnings').replaceChildren(...list.map((w) => { const li = document.createElement('li'); li.textContent = w; return li; }));
}

// One run: tracks from getTracks() (in the worker), then the reconstruction.
async function run(getTracks) {
  if (running) running.abort();        // a new run stops the one in flight (its worker is replaced)
  const ctl = new AbortController();
  running = ctl;
  $('hint').style.display = 'none';
  $('error').textContent = ''; $('stage').textContent = 'starting';
  clearResult();
  const method = $('method').value;
  $('prog').max = method === 'factorization' ? 3 : 6;
  $('prog').value = 0;
  try {
    const tracks = await getTracks();
    if (ctl.signal.aborted) return;
    $('stage').textContent = `input: ${tracks.nViews} views, ${tracks.nTracks} tracks, ${tracks.obs.length / 4} observations`;
    const t0 = performance.now();
    const r = await mvg.reconstruct(tracks, {
      method, ...calibOptions(), robust: $('robust').checked, inlierThreshold: Math.max(0, +$('thr').value || 0), signal: ctl.signal,
      onProgress: (stage, name) => { $('prog').value = stage; $('stage').textContent = `stage ${stage}: ${name}`; },
    });
    if (ctl.signal.aborted) return;
    const ms = performance.now() - t0;
    result = r; obs = tracks.obs; inl = r.inliers;
    files = { json: resultToJSON(r, { viewNames: tracks.viewNames }), ply: resultToPLY(r) };
    // show the view with the most outliers first
    const nout = outliersPerView();
    sel = nout.reduce((b, c, i) => (c > nout[b] ? i : b), 0);
    $('prog').value = $('prog').max; $('stage').textContent = `done in ${ms.toFixed(0)} ms`;
    showK(); showCalibration(); showOutliers(); showBars(); draw(); drawObs();
    showWarnings(r.warnings.length ? r.warnings : ['no warnings']);
    $('dljson').disabled = $('dlply').disabled = false;
  } catch (e) {
    if (ctl.signal.aborted) return;    // replaced by a newer run
    clearResult();
    $('stage').textContent = 'failed';
    $('error').textContent = `Error ${e.message}`;
    if (e.warnings && e.warnings.length) showWarnings(e.warnings);
  } finally {
    if (running === ctl) running = null;
  }
}

function runSynth(opts) {
  truth = null;
  return run(async () => {
    const s = await mvg.synth(opts);
    truth = { K: Array.from(s.K) };
    if (!(opts.mismatches > 0)) return s.tracks;
    const j = injectMismatches(s.tracks, opts.mismatches / 100, opts.seed);   // a tracker's gross mismatches
    truth.injected = j.n; bad = j.bad;
    return j.tracks;
  });
}
const synthOpts = () => ({ preset: +$('preset').value, views: +$('views').value, points: +$('points').value,
  sigma: +$('sigma').value, seed: +$('seed').value, mismatches: +$('mism').value });
$('run').onclick = () => runSynth(synthOpts());
// the one-click sample: Table 2, 1 px noise, 10% mismatches
$('sample').onclick = () => {
  $('preset').value = '2'; $('views').value = 15; $('points').value = 50; $('sigma').value = 1; $('seed').value = 1;
  $('mism').value = 10; $('method').value = 'hartley'; $('robust').checked = true;
  runSynth(synthOpts());
};

async function loadFiles(list) {
  const arr = Array.from(list);
  const nv = arr.find((f) => f.name.endsWith('.nview-corners'));
  truth = null;
  if (nv) {
    const base = nv.name.replace(/\.nview-corners$/, '');
    const cs = arr.filter((f) => f.name.startsWith(base + '.') && f.name.endsWith('.corners')).sort((a, b) => (a.name < b.name ? -1 : 1));
    const text = await nv.text(), corners = await Promise.all(cs.map((f) => f.text()));
    const names = cs.map((f) => f.name.replace(/\.corners$/, ''));
    run(async () => Object.assign(await mvg.parseTracks(text, 'oxford', { name: nv.name, corners }), { viewNames: names }));
  } else if (arr.length) {
    const f = arr[0], text = await f.text();
    run(() => mvg.parseTracks(text, 'mvg', { name: f.name }));
  }
}
$('file').onchange = (e) => loadFiles(e.target.files);
$('drop').ondragover = (e) => { e.preventDefault(); $('drop').classList.add('over'); };
$('drop').ondragleave = () => $('drop').classList.remove('over');
$('drop').ondrop = (e) => { e.preventDefault(); $('drop').classList.remove('over'); loadFiles(e.dataTransfer.files); };

function showK() {
  const K = result.K, sd = result.Kstd;
  const rows = [['k_u', 0, sd && sd.ku], ['k_v', 4, sd && sd.kv], ['skew', 1, sd && sd.s], ['p_u', 2, sd && sd.pu], ['p_v', 5, sd && sd.pv]];
  $('ktable').innerHTML = '<tr><th></th><th>true</th><th>estimated</th><th>&plusmn;</th></tr>' + rows.map(([n, i, s]) =>
    `<tr><td>${n}</td><td>${truth ? truth.K[i].toFixed(2) : '-'}</td><td id="k_${n}">${K[i].toFixed(2)}</td><td>${typeof s === 'number' ? s.toFixed(2) : '-'}</td></tr>`).join('');
  $('rms').textContent = `RMS reprojection error ${result.rms.toFixed(4)} px; ${result.report.viewsOk} views, ${result.report.pointsOk} points`;
}

// The model and why: each candidate's criterion figures, the chosen one in
// bold, and whether another calibration fits as well.
function showCalibration() {
  const c = result.calibration, f = (x, d = 3) => (Number.isFinite(x) ? x.toPrecision(d) : '-');
  const how = { chosen: 'chosen from the data', forced: 'forced', none: 'no selection' }[c.selection];
  $('calmodel').textContent = `${c.model} (${how}): ${c.reason}` +
    (c.principalPoint ? `; principal point held at (${c.principalPoint.map((v) => v === null ? 'free' : +v.toPrecision(6)).join(', ')}) px, ${c.principalPointSource}` : '') +
    `; free: ${c.free.join(', ')}`;
  $('calcands').replaceChildren(...c.candidates.map((k) => {
    const li = document.createElement('li');
    if (k.model === c.model) li.className = 'chosen';
    const test = k.chi2Limit > 0 ? `, \u03c7\u00b2 ${f(k.chi2)} ${k.chi2 <= k.chi2Limit ? '\u2264' : '>'} ${f(k.chi2Limit)}` : '';
    li.textContent = `${k.model}: cost ${f(k.cost, 6)} px\u00b2, RMS ${f(k.rms)} px${test}, max sd ${f(100 * k.maxRelSd, 2)}%, ` +
      (k.determined ? 'determined' : `weak: ${k.weak}`) + (k.bundleStatus !== 'MVG_OK' ? ` (bundle ${k.bundleStatus})` : '');
    return li;
  }));
  const alt = c.alternatives.map((a) => `k_u ${f(a.K[0], 5)} k_v ${f(a.K[4], 5)} s ${f(a.K[1])} p (${f(a.K[2], 4)}, ${f(a.K[5], 4)}) ` +
    `at cost ${f(a.cost, 6)} px\u00b2${a.behind ? `, ${a.behind} observations behind a camera` : ''}`);
  $('calamb').textContent = c.ambiguous ? `ambiguous: another K fits within the noise (best cost ${f(c.bestCost, 6)} px\u00b2): ${alt.join('; ')}`
    : c.selection === 'none' ? '' : alt.length ? `not ambiguous; other solutions: ${alt.join('; ')}` : 'not ambiguous';
}

function outliersPerView() {
  const n = new Array(result.cameras.length).fill(0);
  for (const [v] of result.outliers) n[v]++;
  return n;
}

function showOutliers() {
  const r = result, nObs = obs.length / 4;
  let used = r.nOutliers;
  r.cameras.forEach((c) => { if (c.ok) used += c.inliers; });
  let s;
  if (r.noisePx === null) s = `outliers: not tested (${$('robust').checked ? 'this route trusts every observation' : 'rejection off'})`;
  else {
    s = `outliers: ${r.nOutliers} of ${used} observations (${(100 * r.nOutliers / Math.max(1, used)).toFixed(1)}%); ` +
      `noise ${r.noisePx.toFixed(3)} px, inlier threshold ${r.thresholdPx.toFixed(3)} px`;
    if (bad) {
      let hit = 0;
      const set = new Set(r.outliers.map(([v, j]) => `${v},${j}`));
      for (let k = 0; k < nObs; k++) if (bad[k] && set.has(`${obs[4 * k]},${obs[4 * k + 1]}`)) hit++;
      s += `; ${truth.injected} injected, ${hit} of them found`;
    }
  }
  $('outl').textContent = s;
}

function fit(c) { const r = c.getBoundingClientRect(); c.width = r.width * devicePixelRatio; c.height = r.height * devicePixelRatio; }

function showBars() {
  const c = $('bars'); fit(c); const g = c.getContext('2d');
  g.clearRect(0, 0, c.width, c.height);
  if (!result) return;
  const cams = result.cameras, n = cams.length;
  const mx = Math.max(1e-9, ...cams.map((q) => (q.ok ? q.rms : 0)));
  const w = c.width / n, dp = devicePixelRatio, nout = outliersPerView();
  g.font = `${11 * dp}px sans-serif`;
  cams.forEach((q, i) => {
    const h = q.ok ? (q.rms / mx) * (c.height - 44 * dp) : 0;
    if (i === sel) { g.fillStyle = '#eef'; g.fillRect(i * w, 14 * dp, w, c.height - 14 * dp); }
    g.fillStyle = q.ok ? '#4a7' : '#c44';
    g.fillRect(i * w + 2, c.height - 28 * dp - h, w - 4, h);
    g.fillStyle = '#000'; g.fillText(q.ok ? q.rms.toFixed(2) : '-', i * w + 3, c.height - 15 * dp);
    // outliers of the view, in the outlier colour
    g.fillStyle = '#d22'; g.fillText(q.ok && nout[i] ? `${nout[i]} \u2717` : '', i * w + 3, c.height - 2 * dp);
  });
  g.fillStyle = '#000';
  g.fillText(`per-view RMS (px), max ${mx.toFixed(3)}; outliers per view in red (click a view)`, 4, 12 * dp);
}

// The selected view's observations in image coordinates: inliers green,
// outliers red crosses, observations not used (view or track not
// estimated) grey; injected mismatches the rejection missed ringed.
function drawObs() {
  const c = $('obs'); fit(c); const g = c.getContext('2d'), dp = devicePixelRatio;
  g.fillStyle = '#fff'; g.fillRect(0, 0, c.width, c.height);
  obsDrawn = { inliers: 0, outliers: 0, view: sel };
  if (!result || !obs) return;
  const cam = result.cameras[sel], ptsOk = result.points.ok;
  const ks = [];
  for (let k = 0; k < obs.length / 4; k++) if (obs[4 * k] === sel) ks.push(k);
  if (!ks.length) return;
  let x0 = Infinity, x1 = -Infinity, y0 = Infinity, y1 = -Infinity;
  for (const k of ks) { x0 = Math.min(x0, obs[4 * k + 2]); x1 = Math.max(x1, obs[4 * k + 2]); y0 = Math.min(y0, obs[4 * k + 3]); y1 = Math.max(y1, obs[4 * k + 3]); }
  const top = 16 * dp, pad = 8 * dp;
  const s = Math.min((c.width - 2 * pad) / Math.max(1e-9, x1 - x0), (c.height - top - pad) / Math.max(1e-9, y1 - y0));
  const P = (k) => [pad + (obs[4 * k + 2] - x0) * s, top + (obs[4 * k + 3] - y0) * s];
  const r = 2.5 * dp;
  for (const k of ks) {
    const [u, v] = P(k), used = cam.ok && ptsOk[obs[4 * k + 1]] !== 0;
    if (inl[k]) {
      g.fillStyle = '#2a6'; g.fillRect(u - r / 2, v - r / 2, r, r); obsDrawn.inliers++;
      if (bad && bad[k]) { g.strokeStyle = '#d80'; g.beginPath(); g.arc(u, v, 2 * r, 0, 7); g.stroke(); }
    } else if (used) {
      g.strokeStyle = '#d22'; g.lineWidth = 1.5 * dp; g.beginPath();
      g.moveTo(u - r, v - r); g.lineTo(u + r, v + r); g.moveTo(u - r, v + r); g.lineTo(u + r, v - r); g.stroke();
      g.lineWidth = 1; obsDrawn.outliers++;
    } else { g.fillStyle = '#bbb'; g.fillRect(u - r / 2, v - r / 2, r, r); }
  }
  g.fillStyle = '#000'; g.font = `${11 * dp}px sans-serif`;
  g.fillText(`view ${sel}: ${obsDrawn.inliers} inliers (green), ${obsDrawn.outliers} outliers (red)` +
    (cam.ok ? '' : ', not estimated (grey)') + (bad ? '; ring: injected, kept' : ''), 4, 12 * dp);
}
$('bars').onclick = (e) => {
  if (!result) return;
  const rc = $('bars').getBoundingClientRect();
  sel = Math.min(result.cameras.length - 1, Math.max(0, Math.floor((e.clientX - rc.left) / rc.width * result.cameras.length)));
  showBars(); drawObs();
};

function draw() {
  const c = $('view'); fit(c); const g = c.getContext('2d');
  g.fillStyle = '#111'; g.fillRect(0, 0, c.width, c.height);
  if (!result) return;
  const pts = [];
  for (let j = 0; j < result.points.ok.length; j++)
    if (result.points.ok[j]) pts.push([result.points.X[3 * j], result.points.X[3 * j + 1], result.points.X[3 * j + 2]]);
  const cams = result.cameras.filter((q) => q.ok);
  const all = pts.concat(cams.map((q) => Array.from(q.C)));
  const ctr = [0, 1, 2].map((k) => all.reduce((a, p) => a + p[k], 0) / all.length);
  const rad = Math.max(1e-9, ...all.map((p) => Math.hypot(p[0] - ctr[0], p[1] - ctr[1], p[2] - ctr[2])));
  const cy = Math.cos(yaw), sy = Math.sin(yaw), cp = Math.cos(pitch), sp = Math.sin(pitch);
  const s = zoom * 0.45 * Math.min(c.width, c.height) / rad;
  const proj = (p) => {
    const x = p[0] - ctr[0], y = p[1] - ctr[1], z = p[2] - ctr[2];
    const x1 = cy * x + sy * z, z1 = -sy * x + cy * z;
    const y2 = cp * y - sp * z1, z2 = sp * y + cp * z1;
    const f = 3 * rad / (3 * rad + z2);
    return [c.width / 2 + s * f * x1, c.height / 2 + s * f * y2];
  };
  g.fillStyle = '#ddd';
  let n = 0;
  for (const p of pts) { const [u, v] = proj(p); g.fillRect(u - 1.5, v - 1.5, 3, 3); n++; }
  g.strokeStyle = '#f55';
  const d = 0.08 * rad;
  for (const q of cams) {
    // frustum: centre and four corners at depth d along the optical axis (R^T)
    const R = q.R, C = q.C;
    const w = (a, b, e) => [0, 1, 2].map((k) => C[k] + d * (a * R[k] + b * R[3 + k] + e * R[6 + k]));
    const corners = [w(-0.5, -0.4, 1), w(0.5, -0.4, 1), w(0.5, 0.4, 1), w(-0.5, 0.4, 1)].map(proj);
    const o = proj(Array.from(C));
    g.beginPath();
    for (const k of corners) { g.moveTo(o[0], o[1]); g.lineTo(k[0], k[1]); }
    g.moveTo(corners[3][0], corners[3][1]);
    for (const k of corners) g.lineTo(k[0], k[1]);
    g.stroke(); n++;
  }
  drawn = n;
}
let drag = null;
$('view').onmousedown = (e) => { drag = [e.clientX, e.clientY]; };
window.onmouseup = () => { drag = null; };
window.onmousemove = (e) => {
  if (!drag) return;
  yaw += (e.clientX - drag[0]) * 0.01; pitch += (e.clientY - drag[1]) * 0.01; drag = [e.clientX, e.clientY]; draw();
};
$('view').onwheel = (e) => { e.preventDefault(); zoom *= e.deltaY < 0 ? 1.1 : 1 / 1.1; draw(); };
window.onresize = () => { draw(); showBars(); drawObs(); };

const download = (name, text, type) => {
  const a = document.createElement('a');
  a.href = URL.createObjectURL(new Blob([text], { type })); a.download = name; a.click();
};
$('dljson').onclick = () => download('model.json', files.json, 'application/json');
$('dlply').onclick = () => download('points.ply', files.ply, 'text/plain');
draw();
