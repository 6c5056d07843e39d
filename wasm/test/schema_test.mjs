// wasm/test/schema_test.mjs - docs/model.schema.json against both writers:
// the CLI's model.json (`mvg reconstruct`: synthetic scenes clean, with
// mismatches, by both routes, without rejection, a failure, the
// calibration model chosen and forced each way (CLI flags against the JS
// options); the Oxford
// house when the data are there; `mvg synth`'s truth.json) and the JS
// resultToJSON of the same inputs (results and a failure's MvgError).  Both
// must validate (ajv, draft 2020-12); every field of the schema the CLI
// wrote, the JS wrote too, with the same value on the same input
// (numbers to 1e-7, the WASM and native builds' agreement, see
// node_test.mjs); documents broken on purpose must not validate.
// usage: node wasm/test/schema_test.mjs build/double/tools/mvg
import { execFileSync } from 'node:child_process';
import fs from 'node:fs';
import path from 'node:path';
import Ajv2020 from 'ajv/dist/2020.js';
import { MVG, resultToJSON } from '../node.js';

const cli = process.argv[2] || 'build/double/tools/mvg';
const work = 'build/wasm-schema';
let failures = 0;
const check = (ok, what) => { console.log(`${ok ? 'ok  ' : 'FAIL'} ${what}`); if (!ok) failures++; };

const schema = JSON.parse(fs.readFileSync('docs/model.schema.json', 'utf8'));
const ajv = new Ajv2020({ allErrors: true, strict: true, allowUnionTypes: true });
const validate = ajv.compile(schema);
const errs = () => (validate.errors || []).slice(0, 4).map((e) => `${e.instancePath} ${e.message}`).join('; ');
const mvg = await MVG.load();

// same value: numbers within 1e-7 of max(|x|, 1), the rest equal
const same = (a, b, where, bad) => {
  if (typeof a === 'number' && typeof b === 'number') {
    if (Math.abs(a - b) > 1e-7 * Math.max(Math.abs(b), 1)) bad.push(`${where}: ${a} vs ${b}`);
  } else if (Array.isArray(a) && Array.isArray(b)) {
    if (a.length !== b.length) bad.push(`${where}: length ${a.length} vs ${b.length}`);
    else a.forEach((x, i) => same(x, b[i], `${where}[${i}]`, bad));
  } else if (a && b && typeof a === 'object' && typeof b === 'object') {
    for (const k of Object.keys(b)) same(a[k], b[k], `${where}.${k}`, bad);
  } else if (a !== b) bad.push(`${where}: ${JSON.stringify(a)} vs ${JSON.stringify(b)}`);
};
// the schema's fields the CLI wrote: present in the JS document, same value
const parity = (js, nat, name) => {
  const bad = [];
  for (const k of Object.keys(schema.properties)) {
    if (!(k in nat)) continue;
    if (!(k in js)) { bad.push(`${k} missing`); continue; }
    if (k === 'views' || k === 'points') {
      const sub = schema.properties[k].items.properties;
      if (js[k].length !== nat[k].length) { bad.push(`${k}: ${js[k].length} vs ${nat[k].length}`); continue; }
      nat[k].forEach((o, i) => { for (const f of Object.keys(sub)) if (f in o) same(js[k][i][f], o[f], `${k}[${i}].${f}`, bad); });
    } else if (k === 'outliers') {
      const key = (l) => l.map(([v, j]) => `${v},${j}`).sort().join(' ');
      if (key(js[k]) !== key(nat[k])) bad.push('outliers differ');
    } else if (k === 'warnings') {
      // the CLI's COLMAP export (which JS does not write) adds its own
      // warning, e.g. K's skew dropped: every other warning must agree
      same(js[k], nat[k].filter((w) => !w.startsWith('COLMAP export:')), k, bad);
    } else if (k === 'calibration') {
      // the schema's fields of the block and of each candidate (a writer
      // may add more: compared only when the schema lists them)
      const cs = schema.properties.calibration.properties, ks = cs.candidates.items.properties;
      for (const f of Object.keys(cs)) {
        if (!(f in nat[k])) continue;
        if (f !== 'candidates') { same(js[k][f], nat[k][f], `${k}.${f}`, bad); continue; }
        if (js[k][f].length !== nat[k][f].length) { bad.push(`${k}.${f}: ${js[k][f].length} vs ${nat[k][f].length}`); continue; }
        nat[k][f].forEach((o, i) => { for (const g of Object.keys(ks)) if (g in o) same(js[k][f][i][g], o[g], `${k}.${f}[${i}].${g}`, bad); });
      }
    } else if (k !== 'message' || nat.status === 'MVG_OK') same(js[k], nat[k], k, bad);
  }
  check(bad.length === 0, `${name}: JS document has the CLI's fields and values${bad.length ? ': ' + bad.slice(0, 4).join('; ') : ''}`);
};

const docs = [];   // [name, document] that must validate
const cases = [
  ['table2', ['--table2', '--noise', '1', '--seed', '1'], [], {}],
  ['mismatches', ['--table2', '--noise', '1', '--seed', '4', '--mismatches', '0.1'], [], {}],
  ['mismatches-fact', ['--table2', '--noise', '1', '--seed', '4', '--mismatches', '0.1'], ['--method', 'factorization'], { method: 'factorization' }],
  ['table2-fact', ['--table2', '--noise', '1', '--seed', '1'], ['--method', 'factorization'], { method: 'factorization' }],
  ['no-robust', ['--table1', '--noise', '0.5', '--seed', '2'], ['--no-robust'], { robust: false }],
  ['two-views', ['--table2', '--views', '2', '--points', '8', '--seed', '1'], [], {}],
  // the calibration model: chosen (Table 1: a reduced model after the
  // full one), and each way of forcing one, the CLI's flags against the
  // JS options
  ['table1-select', ['--table1', '--noise', '1', '--seed', '3'], [], {}],
  ['full-k', ['--table2', '--noise', '1', '--seed', '2'], ['--full-k'], { fullK: true }],
  ['square-pixels', ['--table2', '--noise', '1', '--seed', '2'], ['--square-pixels'], { squarePixels: true }],
  ['zero-skew-fact', ['--table2', '--noise', '1', '--seed', '2'], ['--zero-skew', '--method', 'factorization'], { zeroSkew: true, method: 'factorization' }],
  ['principal-point', ['--table2', '--noise', '1', '--seed', '2'], ['--zero-skew', '--square-pixels', '--principal-point', '500.5', '402'],
    { zeroSkew: true, squarePixels: true, principalPoint: [500.5, 402] }],
];
for (const [name, sargs, rargs, opts] of cases) {
  const dir = path.join(work, name);
  fs.mkdirSync(dir, { recursive: true });
  execFileSync(cli, ['synth', ...sargs, '--out', dir], { stdio: 'ignore' });
  try { execFileSync(cli, ['reconstruct', path.join(dir, 'scene.tracks'), ...rargs, '--out', dir, '--quiet'], { stdio: 'ignore' }); } catch (e) { /* a failure writes model.json too */ }
  const nat = JSON.parse(fs.readFileSync(path.join(dir, 'model.json'), 'utf8'));
  const truth = JSON.parse(fs.readFileSync(path.join(dir, 'truth.json'), 'utf8'));
  const tracks = mvg.parseTracks(fs.readFileSync(path.join(dir, 'scene.tracks'), 'utf8'), 'mvg', { name: 'scene.tracks' });
  let r;
  try { r = mvg.reconstruct(tracks, opts); } catch (e) { r = e; }
  const text = resultToJSON(r);
  const js = JSON.parse(text);
  docs.push([`${name}: CLI model.json (${nat.status})`, nat], [`${name}: mvg synth truth.json`, truth],
    [`${name}: resultToJSON (${js.status})`, js]);
  check(js.status === nat.status, `${name}: status ${js.status} as the CLI's`);
  if (nat.status === 'MVG_OK')
    check(typeof nat.calibration_model === 'string' && js.calibration_model === nat.calibration_model,
      `${name}: calibration model ${js.calibration_model} as the CLI's (${nat.calibration_model})`);
  parity(js, nat, name);
}
const ox = path.join(process.env.MVG_DATA || '../shared/data', 'oxford-house', 'house.nview-corners');
if (fs.existsSync(ox)) {
  const dir = path.join(work, 'house');
  execFileSync(cli, ['reconstruct', ox, '--out', dir, '--quiet'], { stdio: 'ignore' });
  docs.push(['house: CLI model.json', JSON.parse(fs.readFileSync(path.join(dir, 'model.json'), 'utf8'))]);
  const base = path.dirname(ox), corners = [];
  for (let i = 0; fs.existsSync(path.join(base, `house.${String(i).padStart(3, '0')}.corners`)); i++)
    corners.push(fs.readFileSync(path.join(base, `house.${String(i).padStart(3, '0')}.corners`), 'utf8'));
  const t = mvg.parseTracks(fs.readFileSync(ox, 'utf8'), 'oxford', { name: 'house.nview-corners', corners });
  const js = JSON.parse(resultToJSON(mvg.reconstruct(t), { viewNames: corners.map((_, i) => `house.${String(i).padStart(3, '0')}`) }));
  docs.push(['house: resultToJSON', js]);
} else console.log('skip oxford house (data absent)');
// a JS-side failure (rejected before the library) has the schema too
try { mvg.reconstruct({ nViews: 3, nTracks: 1, obs: new Float64Array(5) }); } catch (e) { docs.push(['JS input error: resultToJSON', JSON.parse(resultToJSON(e))]); }

for (const [name, d] of docs) check(validate(d), `${name} validates${validate.errors ? ': ' + errs() : ''}`);

// the schema has teeth: each broken copy of a valid document is rejected
const good = docs.find(([n]) => /^mismatches: CLI/.test(n))[1];
const broken = [
  ['format changed', (d) => { d.format = 'mvg-model 2'; }],
  ['K missing', (d) => { delete d.K; }],
  ['K 3x2', (d) => { d.K[0].pop(); }],
  ['K null with MVG_OK', (d) => { d.K[1][1] = null; }],
  ['rms_px a string', (d) => { d.rms_px = '1.2'; }],
  ['negative K_std', (d) => { d.K_std.k_u = -1; }],
  ['view without R', (d) => { delete d.views[1].R; }],
  ['view ok not boolean', (d) => { d.views[0].ok = 1; }],
  ['point track negative', (d) => { d.points[0].track = -1; }],
  ['outlier a triple', (d) => { d.outliers[0] = [0, 1, 2]; }],
  ['outliers without n_outliers', (d) => { delete d.n_outliers; }],
  ['status lower case', (d) => { d.status = 'ok'; }],
  ['failure with views', (d) => { d.status = 'MVG_EDEGENERATE'; }],
  ['calibration_model without calibration', (d) => { delete d.calibration; }],
  ['calibration without calibration_model', (d) => { delete d.calibration_model; }],
  ['calibration_model unknown', (d) => { d.calibration_model = 'pinhole'; }],
  ['free entry unknown', (d) => { d.calibration.free.push('f'); }],
  ['free entry twice', (d) => { d.calibration.free.push(d.calibration.free[0]); }],
  ['principal point of 3', (d) => { d.calibration.principal_point_held = [1, 2, 3]; }],
  ['candidate without chi2', (d) => { delete d.calibration.candidates[0].chi2; }],
  ['candidate K of 8', (d) => { d.calibration.candidates[0].K.pop(); }],
  ['candidate determined a string', (d) => { d.calibration.candidates[0].determined = 'yes'; }],
  ['candidate negative cost', (d) => { d.calibration.candidates[0].cost_px2 = -1; }],
  ['failure with a calibration', (d) => { d.status = 'MVG_ENOCONV'; d.views = []; d.points = []; }],
];
for (const [what, f] of broken) {
  const d = structuredClone(good);
  f(d);
  check(!validate(d), `broken (${what}) rejected: ${errs()}`);
}

if (failures) { console.log(`schema_test: ${failures} FAILED`); process.exit(1); }
console.log(`schema_test: all passed (${docs.length} documents)`);
