// wasm/test/browser_test.mjs - the demo in Debian's headless chromium via
// playwright-core (the package's Web Worker API underneath): the first-run
// hint and the one-click sample, Table-2 preset through the UI, K near the
// truth, the 3-D view drew, warnings as a list, the calibration model
// (the default run names the one chosen and why, forcing square pixels
// gives that model, a bad principal point a clear error), a malformed track file
// gives a readable error naming the file and clears the old result; at
// 1280 and 400 px wide no control leaves the viewport or is clipped, and
// the canvas stays usable; screenshots in build/wasm-test/ (CI artefacts).
// Serves wasm/demo on 127.0.0.1 itself.
import http from 'node:http';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { chromium } from 'playwright-core';
import Ajv2020 from 'ajv/dist/2020.js';

const root = path.resolve('wasm/demo');
const types = { '.html': 'text/html', '.js': 'text/javascript', '.mjs': 'text/javascript', '.wasm': 'application/wasm' };
const server = http.createServer((req, res) => {
  const p = path.join(root, decodeURIComponent(new URL(req.url, 'http://x').pathname));
  const f = p.endsWith('/') ? p + 'index.html' : p;
  if (!f.startsWith(root) || !fs.existsSync(f)) { res.writeHead(404); res.end(); return; }
  res.writeHead(200, { 'content-type': types[path.extname(f)] || 'application/octet-stream' });
  fs.createReadStream(f).pipe(res);
});
await new Promise((r) => server.listen(0, '127.0.0.1', r));
const url = `http://127.0.0.1:${server.address().port}/`;
const profile = fs.mkdtempSync(path.join(os.tmpdir(), 'mvg-chromium-'));
let failures = 0;
const check = (ok, what) => { console.log(`${ok ? 'ok  ' : 'FAIL'} ${what}`); if (!ok) failures++; };
// a fresh profile directory (playwright passes it as --user-data-dir)
const browser = await chromium.launchPersistentContext(profile, {
  executablePath: '/usr/bin/chromium', headless: true, viewport: { width: 1280, height: 800 },
  args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
    '--disable-background-networking', '--disable-component-update', '--disable-sync'],
});
try {
  const page = await browser.newPage();
  page.on('pageerror', (e) => { console.log('page error:', e.message); failures++; });
  fs.mkdirSync('build/wasm-test', { recursive: true });
  // every control inside the viewport, none clipped by a container, no sideways scrolling
  const layout = (w) => page.evaluate(() => {
    const W = document.documentElement.clientWidth, bad = [];
    const name = (el) => `${el.tagName.toLowerCase()}${el.id ? '#' + el.id : ''}`;
    for (const el of document.querySelectorAll('button, input, select, label, fieldset, legend, progress, table, canvas, #drop, #hint > div, h3, h4, ul, #error, #stage, #rms, #outl')) {
      const r = el.getBoundingClientRect();
      if (r.width === 0 && r.height === 0) continue;   // not shown
      if (r.left < -0.5 || r.right > W + 0.5) bad.push(`${name(el)} at ${r.left.toFixed(0)}..${r.right.toFixed(0)} of ${W}`);
      for (let a = el.parentElement; a && a !== document.body; a = a.parentElement) {
        if (getComputedStyle(a).overflowX === 'visible') continue;
        const ar = a.getBoundingClientRect();
        if (r.right > ar.right + 0.5 || r.left < ar.left - 0.5) bad.push(`${name(el)} clipped by ${name(a)}`);
        break;
      }
    }
    for (const el of document.querySelectorAll('#side, fieldset, #drop'))
      if (el.scrollWidth > el.clientWidth + 1) bad.push(`${name(el)} content ${el.scrollWidth} px wide in ${el.clientWidth}`);
    if (document.documentElement.scrollWidth > W) bad.push(`page scrolls sideways (${document.documentElement.scrollWidth} > ${W})`);
    const v = document.getElementById('view').getBoundingClientRect();
    return { bad, canvas: [Math.round(v.width), Math.round(v.height)], W };
  });
  const waitRun = async () => {
    await page.waitForFunction(() => window.mvgDemo.state().result || window.mvgDemo.state().error, null, { timeout: 120000 });
    return page.evaluate(() => window.mvgDemo.state());
  };

  await page.goto(url);
  // before any run: the hint and its one-click sample over the canvas
  await page.waitForSelector('#sample');
  const s0 = await page.evaluate(() => window.mvgDemo.state());
  const hintText = await page.textContent('#hint');
  check(s0.hint && s0.ktable === 0 && /sample/i.test(hintText) && await page.isVisible('#sample'), `first run: hint shown ("${hintText.trim().slice(0, 60)}...")`);
  const l0 = await layout();
  check(l0.bad.length === 0, `1280 px, first run: nothing overflows (${l0.bad.join('; ') || 'ok'}), canvas ${l0.canvas.join(' x ')}`);
  await page.screenshot({ path: 'build/wasm-test/demo-1280-first-run.png' });
  // the sample in one click: Table 2 with 10% mismatches; warnings as a list
  await page.click('#sample');
  const ss = await waitRun();
  check(!ss.error && !ss.hint && ss.result.nOutliers > 0 && /injected/.test(ss.outliers), `one-click sample: ${ss.stage}; ${ss.outliers}`);
  const lis = await page.$$eval('#warnings li', (l) => l.map((x) => x.textContent));
  check(lis.length === ss.result.warnings.length && lis.length > 0 && lis.every((t, i) => t === ss.result.warnings[i]),
    `warnings as a list: ${lis.length} items (${lis.map((t) => t.slice(0, 30)).join(' | ')})`);
  // the model.json the page offers for download validates against docs/model.schema.json
  const validate = new Ajv2020({ allErrors: true, strict: true, allowUnionTypes: true })
    .compile(JSON.parse(fs.readFileSync('docs/model.schema.json', 'utf8')));
  const dlModel = JSON.parse(ss.json);
  check(validate(dlModel) && dlModel.n_outliers === ss.result.nOutliers, `the page's model.json validates (${dlModel.message})${validate.errors ? ': ' + JSON.stringify(validate.errors[0]) : ''}`);
  const l1 = await layout();
  check(l1.bad.length === 0, `1280 px, result: nothing overflows (${l1.bad.join('; ') || 'ok'}), canvas ${l1.canvas.join(' x ')}`);
  await page.screenshot({ path: 'build/wasm-test/demo-1280.png' });
  await page.fill('#mism', '0');

  await page.selectOption('#preset', '2');
  await page.fill('#views', '15'); await page.fill('#points', '50'); await page.fill('#sigma', '1'); await page.fill('#seed', '1');
  await page.click('#run');
  await page.waitForFunction(() => window.mvgDemo.state().result || window.mvgDemo.state().error, null, { timeout: 120000 });
  const st = await page.evaluate(() => window.mvgDemo.state());
  check(!st.error, `Table-2 run: ${st.stage} ${st.error}`);
  const K = st.result.K, T = st.truth.K, sd = st.result.Kstd;
  // within 5 std devs (and 2%) of the truth
  const near = (i, s) => Math.abs(K[i] - T[i]) <= 5 * s + 1e-9 && Math.abs(K[i] - T[i]) <= 0.02 * Math.abs(T[4]);
  check(near(0, sd.ku) && near(4, sd.kv) && near(1, sd.s) && near(2, sd.pu) && near(5, sd.pv),
    `K near truth: k_u ${K[0].toFixed(2)}/${T[0]} k_v ${K[4].toFixed(2)}/${T[4]} s ${K[1].toFixed(2)}/${T[1]} p_u ${K[2].toFixed(2)}/${T[2]} p_v ${K[5].toFixed(2)}/${T[5]}`);
  check(st.drawn === 50 + 15, `3-D view drew ${st.drawn} items (50 points + 15 frusta)`);
  // the canvas really has non-background pixels
  const lit = await page.evaluate(() => {
    const c = document.getElementById('view'); const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
    let n = 0; for (let i = 0; i < d.length; i += 4) if (d[i] > 100) n++; return n;
  });
  check(lit > 100, `view canvas has ${lit} lit pixels`);
  const ktext = await page.textContent('#k_k_u');
  check(Math.abs(+ktext - K[0]) < 0.01, `K table shows k_u ${ktext}`);
  await page.screenshot({ path: 'build/wasm-test/demo.png' });
  // the calibration model: the default run names the model chosen and why
  const cal = st.result.calibration;
  check(typeof cal.model === 'string' && cal.model.length > 0 && st.result.calibrationModel === cal.model && cal.selection === 'chosen' && cal.candidates.length > 0 &&
    st.calibration.startsWith(`${cal.model} (chosen from the data)`) && st.candidates.length === cal.candidates.length,
  `default run: calibration model "${cal.model}" shown: ${st.calibration}; ${st.candidates.length} candidates (${st.candidates[0]})`);
  // forcing square pixels through the page: that model, K obeys it
  await page.selectOption('#calib', 'sp');
  await page.click('#run');
  const sq = await waitRun();
  const Ks = sq.result && sq.result.K;
  check(!sq.error && sq.result.calibrationModel === 'square-pixels' && sq.result.calibration.model === 'square-pixels' && sq.result.calibration.selection === 'forced' &&
    Ks[0] === Ks[4] && /^square-pixels \(forced\)/.test(sq.calibration),
  `forced square pixels: ${sq.error || sq.calibration} (k_u ${Ks && Ks[0].toFixed(3)} = k_v ${Ks && Ks[4].toFixed(3)})`);
  const lsq = await layout();
  check(lsq.bad.length === 0, `1280 px, calibration shown: nothing overflows (${lsq.bad.join('; ') || 'ok'})`);
  await page.screenshot({ path: 'build/wasm-test/demo-square-pixels.png' });
  // a bad option (a principal point that is not a number): a clear error, no result
  await page.selectOption('#calib', 'zssppp');
  check(await page.isVisible('#ppx'), 'principal point fields shown for the fixed-pp model');
  await page.fill('#ppx', 'abc'); await page.fill('#ppy', '400');
  await page.click('#run');
  const sbad = await waitRun();
  check(/MVG_EINVAL: principalPoint: expected \[x, y\]/.test(sbad.error) && sbad.result === null && sbad.calibration === '',
    `bad principal point: error shown "${sbad.error}", no result`);
  // the same model with a good principal point: held there
  await page.fill('#ppx', '500'); await page.fill('#ppy', '400');
  await page.click('#run');
  const spp = await waitRun();
  const cpp = spp.result && spp.result.calibration;
  check(!spp.error && cpp.model === 'zero-skew+square-pixels+fixed-pp' && cpp.principalPoint[0] === 500 && cpp.principalPoint[1] === 400 &&
    Math.abs(spp.result.K[2] - 500) < 1e-6 && Math.abs(spp.result.K[5] - 400) < 1e-6 && /held at \(500, 400\)/.test(spp.calibration),
  `principal point held: ${spp.error || spp.calibration}`);
  await page.selectOption('#calib', 'auto');
  check(!(await page.isVisible('#ppx')), 'principal point fields hidden again');
  // a three-view scene whose full K is weak: the page lists the models
  // tried, why each was left (its weak direction), the chosen one in bold
  await page.selectOption('#preset', '1');
  await page.fill('#views', '3'); await page.fill('#points', '50'); await page.fill('#sigma', '1'); await page.fill('#seed', '3');
  await page.click('#run');
  const s1 = await waitRun();
  const c1 = s1.result && s1.result.calibration;
  const bold = await page.$$eval('#calcands li.chosen', (l) => l.map((x) => x.textContent));
  check(!s1.error && c1.candidates.length >= 2 && s1.candidates.length === c1.candidates.length &&
    bold.length === 1 && bold[0].startsWith(`${c1.model}:`) && /weak: \S/.test(s1.candidates[0]) && /\u03c7\u00b2/.test(s1.candidates[1]),
  `Table 1 (weak full K): ${s1.calibration}; candidates: ${s1.candidates.join(' | ')}; ${s1.ambiguity}`);
  const l1t = await layout();
  check(l1t.bad.length === 0, `1280 px, candidates listed: nothing overflows (${l1t.bad.join('; ') || 'ok'})`);
  await page.screenshot({ path: 'build/wasm-test/demo-calibration.png' });
  await page.selectOption('#preset', '2');
  await page.fill('#views', '15'); await page.fill('#points', '50'); await page.fill('#sigma', '1'); await page.fill('#seed', '1');
  // the same scene by Kanatani's route, against Hartley's with every
  // observation trusted (on this clean scene the robust stage rejects one
  // observation at its 3.5-sigma threshold, which moves K a little)
  await page.uncheck('#robust');
  await page.click('#run');
  await page.waitForFunction(() => window.mvgDemo.state().result || window.mvgDemo.state().error, null, { timeout: 120000 });
  const sp = await page.evaluate(() => window.mvgDemo.state());
  check(!sp.error && /not tested/.test(sp.outliers), `robust off: ${sp.outliers}`);
  const Kp = sp.result.K;
  await page.check('#robust');
  await page.selectOption('#method', 'factorization');
  await page.click('#run');
  await page.waitForFunction(() => window.mvgDemo.state().result || window.mvgDemo.state().error, null, { timeout: 120000 });
  const sf = await page.evaluate(() => window.mvgDemo.state());
  check(!sf.error && sf.result.report.method === 'factorization', `factorization run: ${sf.stage} ${sf.error}`);
  if (!sf.error) {
    const Kf = sf.result.K;
    check([0, 1, 2, 4, 5].every((i) => Math.abs(Kf[i] - Kp[i]) <= 1e-6 * Math.abs(Kp[4])),
      `factorization K equals Hartley's on this scene: k_u ${Kf[0].toFixed(3)} k_v ${Kf[4].toFixed(3)} s ${Kf[1].toFixed(3)}`);
  }
  await page.selectOption('#method', 'hartley');
  // 10% gross mismatches: found, counted, drawn in the outlier colour
  await page.fill('#mism', '10');
  await page.click('#run');
  await page.waitForFunction(() => window.mvgDemo.state().result || window.mvgDemo.state().error, null, { timeout: 120000 });
  const sm = await page.evaluate(() => window.mvgDemo.state());
  check(!sm.error && sm.result.nOutliers > 0 && /injected/.test(sm.outliers), `mismatches run: ${sm.outliers}`);
  if (!sm.error) {
    const perView = sm.result.outliers.filter(([v]) => v === sm.obsDrawn.view).length;
    check(sm.obsDrawn.outliers === perView && perView > 0 && sm.obsDrawn.inliers === sm.result.cameras[sm.obsDrawn.view].inliers,
      `observation view ${sm.obsDrawn.view}: ${sm.obsDrawn.inliers} inliers, ${sm.obsDrawn.outliers} outliers drawn`);
    const red = await page.evaluate(() => {
      const c = document.getElementById('obs'); const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
      let n = 0; for (let i = 0; i < d.length; i += 4) if (d[i] > 180 && d[i + 1] < 80 && d[i + 2] < 80) n++; return n;
    });
    check(red > 20, `observation canvas has ${red} outlier-red pixels`);
    const k = await page.evaluate(() => window.mvgDemo.state().result.K);
    check(Math.abs(k[0] - 900) < 0.02 * 1000 && Math.abs(k[4] - 1000) < 0.02 * 1000, `K with mismatches: k_u ${k[0].toFixed(2)}, k_v ${k[4].toFixed(2)}`);
    await page.screenshot({ path: 'build/wasm-test/demo-outliers.png' });
  }
  await page.fill('#mism', '0');
  // malformed track file, after a good result: the error names the file as
  // given and the old result is gone
  await page.click('#run');
  const pre = await waitRun();
  check(!pre.error && pre.ktable > 0, 'a result on screen before the bad file');
  await page.setInputFiles('#file', { name: 'my bad (1).tracks', mimeType: 'text/plain', buffer: Buffer.from('mvg-tracks 1\nviews 3\ntracks 2\n0 0 12.5\n') });
  await page.waitForFunction(() => window.mvgDemo.state().error, null, { timeout: 30000 });
  const err = await page.textContent('#error');
  check(/MVG_EPARSE/.test(err) && /my bad \(1\)\.tracks:4:/.test(err) && !/mvgparse/.test(err), `malformed file error shown: ${err}`);
  const se = await page.evaluate(() => window.mvgDemo.state());
  const dl = await page.isDisabled('#dljson');
  const lit2 = await page.evaluate(() => {
    const c = document.getElementById('view'); const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
    let n = 0; for (let i = 0; i < d.length; i += 4) if (d[i] > 100) n++; return n;
  });
  check(se.result === null && se.ktable === 0 && se.warnings.length === 0 && dl && lit2 === 0 && se.outliers === '',
    `error cleared the old result (K table rows ${se.ktable}, warnings ${se.warnings.length}, download disabled ${dl}, lit pixels ${lit2})`);
  await page.screenshot({ path: 'build/wasm-test/demo-error.png' });

  // 400 px wide (a phone): stacked layout, the canvas usable, nothing overflows
  await page.setViewportSize({ width: 400, height: 800 });
  await page.click('#run');
  const sn = await waitRun();
  check(!sn.error, `400 px: run ${sn.stage}`);
  const l4 = await layout();
  check(l4.bad.length === 0, `400 px: nothing overflows (${l4.bad.join('; ') || 'ok'})`);
  check(l4.canvas[0] >= 360 && l4.canvas[1] >= 280, `400 px: 3-D canvas ${l4.canvas.join(' x ')} px (>= 360 x 280)`);
  const lit4 = await page.evaluate(() => {
    const c = document.getElementById('view'); const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
    let n = 0; for (let i = 0; i < d.length; i += 4) if (d[i] > 100) n++; return n;
  });
  check(lit4 > 100 && sn.drawn === 65, `400 px: view drew ${sn.drawn} items, ${lit4} lit pixels`);
  await page.screenshot({ path: 'build/wasm-test/demo-400.png', fullPage: true });
  await page.goto(url);
  const l4f = await layout();
  const sb = await page.evaluate(() => { const r = document.getElementById('sample').getBoundingClientRect(); return [r.top, r.bottom, innerHeight]; });
  check(l4f.bad.length === 0 && await page.isVisible('#sample') && sb[0] >= 0 && sb[1] <= sb[2],
    `400 px, first run: hint and sample button in the first screen (button at ${sb[0].toFixed(0)}..${sb[1].toFixed(0)} of ${sb[2]} px), nothing overflows (${l4f.bad.join('; ') || 'ok'})`);
  await page.screenshot({ path: 'build/wasm-test/demo-400-first-run.png', fullPage: true });
} finally {
  await browser.close();
  server.close();
  fs.rmSync(profile, { recursive: true, force: true });
}
if (failures) { console.log(`browser_test: ${failures} FAILED`); process.exit(1); }
console.log('browser_test: all passed (screenshots in build/wasm-test/)');
