// wasm/test/package_test.mjs - the npm package as a user gets it (make
// wasm-package): `npm pack`, the tarball installed into a scratch app
// (build/wasm-pkg/app, offline), bundled there by esbuild for the browser
// (no node: import, no require, node's entry and worker not in the bundle)
// and for node, then run from the scratch app in node (the package's node
// entry: load, reconstruct, worker, nothing written to globalThis); the
// exported names match mvg.d.ts; package.json's version is
// include/mvg/version.h's when that header exists.
import { execFileSync } from 'node:child_process';
import fs from 'node:fs';
import path from 'node:path';
import * as esbuild from 'esbuild';

const root = path.resolve('.');
const wasm = path.join(root, 'wasm');
const work = path.join(root, 'build/wasm-pkg');
let failures = 0;
const check = (ok, what) => { console.log(`${ok ? 'ok  ' : 'FAIL'} ${what}`); if (!ok) failures++; };
const pkg = JSON.parse(fs.readFileSync(path.join(wasm, 'package.json'), 'utf8'));

// version: package.json = include/mvg/version.h (when it exists)
{
  const vh = path.join(root, 'include/mvg/version.h');
  if (fs.existsSync(vh)) {
    const h = fs.readFileSync(vh, 'utf8');
    const def = (n) => { const m = h.match(new RegExp(`#\\s*define\\s+MVG_VERSION_${n}\\s+\\(?\\s*(\\d+)`)); return m ? m[1] : null; };
    let v = [def('MAJOR'), def('MINOR'), def('PATCH')];
    v = v.every((x) => x !== null) ? v.join('.') : ((h.match(/#\s*define\s+MVG_VERSION(?:_STRING)?\s+"([^"]+)"/) || [])[1] || null);
    check(v !== null && v === pkg.version, `package.json version ${pkg.version} = include/mvg/version.h's ${v}`);
  } else console.log('skip version check (include/mvg/version.h absent)');
}
check(!pkg.private && /^\d+\.\d+\.\d+$/.test(pkg.version) && pkg.exports && pkg.exports['.'] && pkg.types,
  `package.json publishable: ${pkg.name}@${pkg.version}, exports, types ${pkg.types}`);

// npm pack
fs.rmSync(work, { recursive: true, force: true });
fs.mkdirSync(work, { recursive: true });
const packed = JSON.parse(execFileSync('npm', ['pack', '--json', '--pack-destination', work], { cwd: wasm, encoding: 'utf8' }))[0];
const tgz = path.join(work, packed.filename);
const files = packed.files.map((f) => f.path).sort();
const want = ['README.md', 'build/mvg_core.mjs', 'build/mvg_core.wasm', 'mvg.d.ts', 'mvg.js', 'node.js', 'package.json', 'worker-node.js', 'worker.js'];
check(fs.existsSync(tgz) && want.every((f) => files.includes(f)) && files.length === want.length,
  `npm pack: ${packed.filename}, ${(packed.size / 1024).toFixed(0)} KiB, files: ${files.join(' ')}`);

// a scratch app with the tarball installed (no dependency: offline)
const app = path.join(work, 'app');
fs.mkdirSync(app, { recursive: true });
fs.writeFileSync(path.join(app, 'package.json'), JSON.stringify({ name: 'scratch-app', private: true, type: 'module' }));
execFileSync('npm', ['install', '--offline', '--no-audit', '--no-fund', '--no-package-lock', tgz], { cwd: app, stdio: 'inherit' });
const inst = path.join(app, 'node_modules', pkg.name);
check(fs.existsSync(path.join(inst, 'build/mvg_core.wasm')), `installed into ${path.relative(root, app)}`);

// bundled for the browser by esbuild
fs.writeFileSync(path.join(app, 'entry.mjs'), `import { MVG, createWorker, resultToJSON, MvgError } from '${pkg.name}';
export async function main(wasmUrl) {
  const mvg = await MVG.load({ wasmUrl });
  const s = mvg.synth({ preset: 2, sigma: 1, seed: 1 });
  const r = mvg.reconstruct(s.tracks);
  return { k: r.K[0], json: resultToJSON(r), worker: typeof createWorker, err: MvgError.name };
}
`);
const web = await esbuild.build({ absWorkingDir: app, entryPoints: ['entry.mjs'], bundle: true, platform: 'browser',
  format: 'esm', outfile: 'dist/app.js', metafile: true, logLevel: 'silent' });
const out = fs.readFileSync(path.join(app, 'dist/app.js'), 'utf8');
const inputs = Object.keys(web.metafile.inputs);
check(web.errors.length === 0 && inputs.some((f) => f.endsWith(`${pkg.name}/mvg.js`)) && inputs.some((f) => f.endsWith('build/mvg_core.mjs')),
  `esbuild --platform=browser: dist/app.js ${(out.length / 1024).toFixed(0)} KiB from ${inputs.length} inputs (${inputs.map((f) => path.basename(f)).join(', ')})`);
check(!inputs.some((f) => /node\.js$|worker-node\.js$/.test(f)), 'browser bundle: node entry and node worker not reachable');
check(!/["'`]node:/.test(out) && !/\brequire\s*\(/.test(out) && !/__dirname|globalThis\.\w+\s*=/.test(out),
  'browser bundle: no "node:" specifier, no require(), no __dirname, no globalThis assignment');
// the browser entry bundled alone (what a browser app gets) runs: it is
// environment-neutral, so node can import it, given the module's bytes
// (its own fetch of wasmUrl is the browser's part: browser_test.mjs)
{
  await esbuild.build({ absWorkingDir: app, stdin: { contents: `export * from '${pkg.name}';`, resolveDir: app },
    bundle: true, platform: 'browser', format: 'esm', outfile: 'dist/lib.js', logLevel: 'silent' });
  const { MVG } = await import(path.join(inst, 'node.js'));
  const ref = await MVG.load();
  const rr = ref.reconstruct(ref.synth({ preset: 2, sigma: 1, seed: 1 }).tracks);
  const B = await import(path.join(app, 'dist/lib.js'));
  const b = await B.MVG.load({ wasmBinary: fs.readFileSync(path.join(inst, 'build/mvg_core.wasm')) });
  const rb = b.reconstruct(b.synth({ preset: 2, sigma: 1, seed: 1 }).tracks);
  check(rb.K.every((x, i) => x === rr.K[i]) && rb.rms === rr.rms,
    `bundled browser entry gives the node entry's K and RMS bit for bit (k_u ${rb.K[0].toFixed(4)}, RMS ${rb.rms.toFixed(4)} px)`);
}

// bundled for node: the node entry
const nodeb = await esbuild.build({ absWorkingDir: app, entryPoints: ['entry.mjs'], bundle: true, platform: 'node',
  format: 'esm', outfile: 'dist/app-node.js', metafile: true, logLevel: 'silent' });
check(Object.keys(nodeb.metafile.inputs).some((f) => f.endsWith(`${pkg.name}/node.js`)), 'esbuild --platform=node: resolves the node entry');

// run from the scratch app in node: the "node" export condition
fs.writeFileSync(path.join(app, 'run.mjs'), `const before = new Set(Object.getOwnPropertyNames(globalThis));
const m = await import('${pkg.name}');
const mvg = await m.MVG.load();
const s = mvg.synth({ preset: 1, sigma: 0.5, seed: 4 });
const r = mvg.reconstruct(s.tracks);
const w = m.createWorker();
const stages = [];
w.addEventListener('progress', (e) => stages.push(e.detail.stage));
const rw = await w.reconstruct(s.tracks);
w.terminate();
const added = Object.getOwnPropertyNames(globalThis).filter((k) => !before.has(k));
console.log(JSON.stringify({ k: r.K[0], kw: rw.K[0], stages, added, names: Object.keys(m).sort() }));
`);
const ran = JSON.parse(execFileSync('node', ['run.mjs'], { cwd: app, encoding: 'utf8' }).trim().split('\n').pop());
check(ran.k === ran.kw && ran.stages.length >= 5, `scratch app in node: K k_u ${ran.k.toFixed(3)} sync = worker, worker progress stages ${ran.stages.join(',')}`);
check(ran.added.length === 0, `nothing written to globalThis by load, reconstruct, createWorker (${ran.added.join(', ') || 'none'})`);

// the exported names = the names mvg.d.ts declares (both entries)
{
  const dts = fs.readFileSync(path.join(inst, 'mvg.d.ts'), 'utf8');
  const declared = [...dts.matchAll(/^export declare (?:class|function|const) (\w+)/gm)].map((x) => x[1]).sort();
  const web2 = Object.keys(await import(path.join(inst, 'mvg.js'))).sort();
  check(declared.join(' ') === ran.names.join(' ') && declared.join(' ') === web2.join(' '),
    `mvg.d.ts declares what both entries export: ${declared.join(' ')}`);
}

// mvg.d.ts through the package's exports: a user's program type-checks
// (tsc --strict, node16 and bundler resolution), and its misuses do not
{
  const tsc = path.join(wasm, 'node_modules/.bin/tsc');
  fs.copyFileSync(path.join(wasm, 'test/types_check.ts'), path.join(app, 'types_check.ts'));
  for (const [mod, res] of [['nodenext', 'nodenext'], ['esnext', 'bundler']]) {
    let outp = '', rc = 0;
    try {
      outp = execFileSync(tsc, ['--noEmit', '--strict', '--target', 'es2022', '--module', mod, '--moduleResolution', res,
        '--lib', 'es2022,dom', '--types', '', 'types_check.ts'], { cwd: app, encoding: 'utf8' });
    } catch (e) { rc = e.status; outp = String(e.stdout || '') + String(e.stderr || ''); }
    check(rc === 0, `tsc --strict --moduleResolution ${res}: types_check.ts type-checks${rc ? ': ' + outp.trim().split('\n').slice(0, 3).join(' | ') : ''}`);
  }
}

// the browser bundle in a browser: dist/app.js fetches the module by
// wasmUrl, and the package's worker.js (served from the installed package)
// runs as a Web Worker
const chromiumPath = '/usr/bin/chromium';
if (fs.existsSync(path.join(wasm, 'node_modules/playwright-core')) && fs.existsSync(chromiumPath)) {
  const { chromium } = await import('playwright-core');
  const http = await import('node:http');
  const os = await import('node:os');
  fs.writeFileSync(path.join(app, 'index.html'), `<!doctype html><meta charset="utf-8"><script type="module">
import { main } from './dist/app.js';
import { createWorker } from './dist/lib.js';
window.run = async () => {
  const a = await main(new URL('./node_modules/${pkg.name}/build/mvg_core.wasm', location.href).href);
  const w = createWorker({ workerUrl: new URL('./node_modules/${pkg.name}/worker.js', location.href) });
  const stages = [];
  const s = await w.synth({ preset: 2, sigma: 1, seed: 1 });
  const r = await w.reconstruct(s.tracks, { onProgress: (st) => stages.push(st) });
  w.terminate();
  return { k: a.k, kw: r.K[0], stages, model: JSON.parse(a.json).format };
};
window.ready = true;
</script>`);
  const types = { '.html': 'text/html', '.js': 'text/javascript', '.mjs': 'text/javascript', '.wasm': 'application/wasm' };
  const server = http.createServer((req, res) => {
    const f = path.join(app, decodeURIComponent(new URL(req.url, 'http://x').pathname));
    if (!f.startsWith(app) || !fs.existsSync(f) || fs.statSync(f).isDirectory()) { res.writeHead(404); res.end(); return; }
    res.writeHead(200, { 'content-type': types[path.extname(f)] || 'application/octet-stream' });
    fs.createReadStream(f).pipe(res);
  });
  await new Promise((r) => server.listen(0, '127.0.0.1', r));
  const profile = fs.mkdtempSync(path.join(os.tmpdir(), 'mvg-pkg-chromium-'));
  const browser = await chromium.launchPersistentContext(profile, {
    executablePath: chromiumPath, headless: true,
    args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
      '--disable-background-networking', '--disable-component-update', '--disable-sync'],
  });
  try {
    const page = await browser.newPage();
    const errors = [];
    page.on('pageerror', (e) => errors.push(e.message));
    await page.goto(`http://127.0.0.1:${server.address().port}/index.html`);
    await page.waitForFunction(() => window.ready, null, { timeout: 30000 });
    const got = await page.evaluate(() => window.run());
    check(errors.length === 0 && got.k === got.kw && got.model === 'mvg-model 1' && got.stages.length >= 5,
      `bundle in chromium: K k_u ${got.k.toFixed(4)} on the page = in the package's Web Worker; progress ${got.stages.join(',')}${errors.length ? '; ' + errors.join('; ') : ''}`);
  } finally {
    await browser.close();
    server.close();
    fs.rmSync(profile, { recursive: true, force: true });
  }
} else console.log('skip the bundle in chromium (needs npm ci in wasm/ and /usr/bin/chromium)');

if (failures) { console.log(`package_test: ${failures} FAILED`); process.exit(1); }
console.log('package_test: all passed');
