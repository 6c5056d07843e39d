// wasm/test/bench.mjs - reconstruction time, WASM in node vs the native CLI,
// same scenes, median of repeated runs.  usage: node wasm/test/bench.mjs CLI
import { execFileSync } from 'node:child_process';
import fs from 'node:fs';
import path from 'node:path';
import { MVG } from '../node.js';

const cli = process.argv[2] || 'build/double/tools/mvg';
const reps = +(process.env.REPS || 5);
const mvg = await MVG.load();
const median = (a) => { const b = [...a].sort((x, y) => x - y); return b[b.length >> 1]; };
const rows = [];
for (const [name, args, opts] of [
  ['Table 2 (15 x 50, sigma 1)', ['--table2', '--noise', '1'], { preset: 2, sigma: 1 }],
  ['30 x 500 (sigma 1)', ['--table2', '--views', '30', '--points', '500', '--noise', '1'], { preset: 2, views: 30, points: 500, sigma: 1 }],
]) {
  const dir = path.join('build/wasm-bench', name.replace(/[^A-Za-z0-9]+/g, '_'));
  fs.mkdirSync(dir, { recursive: true });
  execFileSync(cli, ['synth', ...args, '--out', dir], { stdio: 'ignore' });
  const tracks = mvg.parseTracks(fs.readFileSync(path.join(dir, 'scene.tracks'), 'utf8'));
  const tw = [], tn = [];
  mvg.reconstruct(tracks); // warm-up (JIT tiers)
  for (let i = 0; i < reps; i++) {
    let t0 = process.hrtime.bigint(); mvg.reconstruct(tracks); tw.push(Number(process.hrtime.bigint() - t0) / 1e6);
    // native: the CLI's own timer of load + reconstruction ("time: X s")
    const out = execFileSync(cli, ['reconstruct', path.join(dir, 'scene.tracks')], { encoding: 'utf8', stdio: ['ignore', 'pipe', 'ignore'] });
    tn.push(1000 * +/time: ([0-9.]+) s/.exec(out)[1]);
  }
  const w = median(tw), n = median(tn);
  rows.push(`| ${name} | ${n.toFixed(1)} | ${w.toFixed(1)} | ${(w / n).toFixed(2)} |`);
  console.log(rows[rows.length - 1]);
}
console.log(`\n| scene | native ms | WASM (node ${process.version}) ms | WASM / native |\n|---|---|---|---|\n${rows.join('\n')}`);
console.log(`median of ${reps} runs each`);
