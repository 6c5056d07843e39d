// The demo page: UI, Web Worker driving, canvas orbit view, RMS bars.
const $ = (id) => document.getElementById(id);
const worker = new Worker('worker.js', { type: 'module' });
let result = null, truth = null, files = { json: '', ply: '' };
let yaw = 0.6, pitch = 0.3, zoom = 1, drawn = 0;
window.mvgDemo = { state: () => ({ result, truth, drawn, error: $('error').textContent, stage: $('stage').textContent }) };

$('preset').onchange = () => {
  const t1 = $('preset').value === '1';
  $('views').value = t1 ? 3 : 15; $('points').value = 50;
};
function start(msg) {
  $('error').textContent = ''; $('warnings').textContent = ''; $('stage').textContent = 'starting';
  $('prog').max = $('method').value === 'factorization' ? 3 : 6;
  $('prog').value = 0; result = null;
  worker.postMessage(Object.assign({ method: $('method').value, zeroSkew: $('zeroSkew').checked,
    squarePixels: $('squarePixels').checked }, msg));
}
$('run').onclick = () => start({ cmd: 'synth', options: {
  preset: +$('preset').value, views: +$('views').value, points: +$('points').value,
  sigma: +$('sigma').value, seed: +$('seed').value } });

async function loadFiles(list) {
  const arr = Array.from(list);
  const nv = arr.find((f) => f.name.endsWith('.nview-corners'));
  if (nv) {
    const base = nv.name.replace(/\.nview-corners$/, '');
    const cs = arr.filter((f) => f.name.startsWith(base + '.') && f.name.endsWith('.corners')).sort((a, b) => (a.name < b.name ? -1 : 1));
    start({ cmd: 'parse', format: 'oxford', name: nv.name, text: await nv.text(), corners: await Promise.all(cs.map((f) => f.text())) });
  } else if (arr.length) {
    truth = null;
    start({ cmd: 'parse', format: 'mvg', name: arr[0].name.replace(/[^A-Za-z0-9._-]/g, '_'), text: await arr[0].text() });
  }
}
$('file').onchange = (e) => loadFiles(e.target.files);
$('drop').ondragover = (e) => e.preventDefault();
$('drop').ondrop = (e) => { e.preventDefault(); loadFiles(e.dataTransfer.files); };

worker.onmessage = (ev) => {
  const m = ev.data;
  if (m.type === 'progress') { $('prog').value = m.stage; $('stage').textContent = `stage ${m.stage}: ${m.name}`; }
  else if (m.type === 'error') { $('stage').textContent = 'failed'; $('error').textContent = `Error ${m.message}`; }
  else if (m.type === 'result') {
    result = JSON.parse(m.json); truth = m.truth; files = { json: m.json, ply: m.ply };
    $('prog').value = $('prog').max; $('stage').textContent = `done in ${m.ms.toFixed(0)} ms`;
    showK(); showBars(); draw();
    $('warnings').textContent = result.warnings.length ? 'warnings:\n' + result.warnings.join('\n') : 'no warnings';
    $('dljson').disabled = $('dlply').disabled = false;
  }
};

function showK() {
  const K = result.K, sd = result.Kstd;
  const rows = [['k_u', 0, sd.ku], ['k_v', 4, sd.kv], ['skew', 1, sd.s], ['p_u', 2, sd.pu], ['p_v', 5, sd.pv]];
  $('ktable').innerHTML = '<tr><th></th><th>true</th><th>estimated</th><th>&plusmn;</th></tr>' + rows.map(([n, i, s]) =>
    `<tr><td>${n}</td><td>${truth ? truth.K[i].toFixed(2) : '-'}</td><td id="k_${n}">${K[i].toFixed(2)}</td><td>${s.toFixed(2)}</td></tr>`).join('');
  $('rms').textContent = `RMS reprojection error ${result.rms.toFixed(4)} px; ${result.report.viewsOk} views, ${result.report.pointsOk} points`;
}

function fit(c) { const r = c.getBoundingClientRect(); c.width = r.width * devicePixelRatio; c.height = r.height * devicePixelRatio; }

function showBars() {
  const c = $('bars'); fit(c); const g = c.getContext('2d');
  g.clearRect(0, 0, c.width, c.height);
  const cams = result.cameras, n = cams.length;
  const mx = Math.max(1e-9, ...cams.map((q) => (q.ok ? q.rms : 0)));
  const w = c.width / n;
  g.font = `${11 * devicePixelRatio}px sans-serif`;
  cams.forEach((q, i) => {
    const h = q.ok ? (q.rms / mx) * (c.height - 30 * devicePixelRatio) : 0;
    g.fillStyle = q.ok ? '#4a7' : '#c44';
    g.fillRect(i * w + 2, c.height - 15 * devicePixelRatio - h, w - 4, h);
    g.fillStyle = '#000'; g.fillText(q.ok ? q.rms.toFixed(2) : '-', i * w + 3, c.height - 2 * devicePixelRatio);
  });
  g.fillText(`per-view RMS (px), max ${mx.toFixed(3)}`, 4, 12 * devicePixelRatio);
}

function draw() {
  const c = $('view'); fit(c); const g = c.getContext('2d');
  g.fillStyle = '#111'; g.fillRect(0, 0, c.width, c.height);
  if (!result) return;
  const pts = result.points.filter((p) => p);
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
window.onresize = () => { if (result) { draw(); showBars(); } };

const download = (name, text, type) => {
  const a = document.createElement('a');
  a.href = URL.createObjectURL(new Blob([text], { type })); a.download = name; a.click();
};
$('dljson').onclick = () => download('mvg-result.json', files.json, 'application/json');
$('dlply').onclick = () => download('mvg-points.ply', files.ply, 'text/plain');
draw();
