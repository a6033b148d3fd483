// Where the page's update time goes, by hand (not in CI): a CPU profile (Chrome DevTools protocol)
// over scripted slider moves, summarised as self and total time per function.
//
//   node tests/page/profile.mjs [DIST] [SLIDER] [MOVES]   (default target/dist-release, lqr.q.0, 100)
//
// Build DIST with the wasm's names kept to see the crate's functions, e.g.
//   SPRUNG_WASM_NAMES=1 CARGO_PROFILE_WASM_RELEASE_STRIP=none CARGO_TARGET_DIR=target/prof-target \
//     trunk build --release --dist target/dist-prof
import path from 'node:path';
import { openPage, scriptedMoves, serve } from './serve.mjs';
const args = process.argv.slice(2);
const dist = path.resolve(args[0] || 'target/dist-release');
const slider = args[1] || 'lqr.q.0';
const moves = Number(args[2] || 100);
const { server, base } = await serve(dist);
const { browser, page, errors } = await openPage();
await page.goto(base, { waitUntil: 'load' });
await page.waitForFunction(() => document.querySelector('#status')?.dataset.warm === '1', null, { timeout: 30000 });
const cdp = await page.context().newCDPSession(page);
await cdp.send('Profiler.enable');
await cdp.send('Profiler.setSamplingInterval', { interval: 50 });
await cdp.send('Profiler.start');
const samples = await scriptedMoves(page, slider, moves);
const { profile } = await cdp.send('Profiler.stop');
await browser.close(); server.close();
const med = (xs) => { const s = [...xs].sort((a, b) => a - b); return s[Math.floor(s.length / 2)]; };
console.log(`${slider}: ${moves} moves, compute median ${med(samples.map((x) => x.c)).toFixed(2)} ms, draw median ${med(samples.map((x) => x.d)).toFixed(2)} ms`);
// Self time per node from the samples' time deltas; total time by walking each node's ancestors once.
const byId = new Map(profile.nodes.map((n) => [n.id, n]));
const parent = new Map();
for (const n of profile.nodes) for (const c of n.children || []) parent.set(c, n.id);
const selfT = new Map();
for (let i = 0; i < profile.samples.length; i++) selfT.set(profile.samples[i], (selfT.get(profile.samples[i]) || 0) + (profile.timeDeltas[i + 1] || 0) / 1000);
const key = (n) => `${n.callFrame.functionName || '(anon)'} ${n.callFrame.url ? path.basename(n.callFrame.url) : ''}`.trim();
const self = new Map(), total = new Map();
for (const [id, t] of selfT) {
  const n = byId.get(id);
  self.set(key(n), (self.get(key(n)) || 0) + t);
  const seen = new Set();
  for (let a = id; a !== undefined; a = parent.get(a)) {
    const k = key(byId.get(a));
    if (seen.has(k)) continue;
    seen.add(k);
    total.set(k, (total.get(k) || 0) + t);
  }
}
const top = (m, n) => [...m].sort((a, b) => b[1] - a[1]).slice(0, n);
console.log('\nself ms per move');
for (const [k, t] of top(self, Number(process.env.TOP || 45))) console.log(`${(t / moves).toFixed(3).padStart(8)}  ${k}`);
console.log('\ntotal ms per move');
for (const [k, t] of top(total, Number(process.env.TOP || 45))) console.log(`${(t / moves).toFixed(3).padStart(8)}  ${k}`);
if (errors.length) console.log('errors', errors);
// TREE=name: the call tree under the functions whose name contains `name`, to depth DEPTH (default 3).
if (process.env.TREE) {
  const incl = new Map();
  const walk = (id) => { const n = byId.get(id); let t = selfT.get(id) || 0; for (const c of n.children || []) t += walk(c); incl.set(id, t); return t; };
  walk(profile.nodes[0].id);
  const agg = (ids, depth, indent) => {
    const m = new Map();
    for (const id of ids) for (const c of byId.get(id).children || []) { const k = key(byId.get(c)); (m.get(k) || m.set(k, []).get(k)).push(c); }
    for (const [k, cs] of [...m].sort((a, b) => cs_t(b[1]) - cs_t(a[1]))) {
      if (cs_t(cs) / moves < 0.02) continue;
      console.log(`${indent}${(cs_t(cs) / moves).toFixed(3)}  ${k.slice(0, 150)}`);
      if (depth > 1) agg(cs, depth - 1, indent + '  ');
    }
  };
  const cs_t = (cs) => cs.reduce((s, c) => s + incl.get(c), 0);
  const roots = profile.nodes.filter((n) => key(n).includes(process.env.TREE)).map((n) => n.id).filter((id) => { for (let a = parent.get(id); a !== undefined; a = parent.get(a)) if (key(byId.get(a)).includes(process.env.TREE)) return false; return true; });
  console.log(`\ntree under ${process.env.TREE}: ${(cs_t(roots) / moves).toFixed(3)} ms per move`);
  agg(roots, Number(process.env.DEPTH || 3), '  ');
}
// CALLERS=name: where the time of the functions whose name contains `name` comes from, by their callers'
// chains DEPTH (default 3) deep.
if (process.env.CALLERS) {
  const depth = Number(process.env.DEPTH || 3), by = new Map();
  let all = 0;
  for (const [id, t] of selfT) {
    let a = id;
    while (a !== undefined && !key(byId.get(a)).includes(process.env.CALLERS)) a = parent.get(a);
    if (a === undefined) continue;
    all += t;
    const chain = [];
    for (let p = parent.get(a); p !== undefined && chain.length < depth; p = parent.get(p)) chain.push(key(byId.get(p)).replace(/::h[0-9a-f]{16}/, '').replace(/ sprung_bg\.wasm$/, ''));
    by.set(chain.join(' < '), (by.get(chain.join(' < ')) || 0) + t);
  }
  console.log(`\ncallers of ${process.env.CALLERS}: ${(all / moves).toFixed(3)} ms per move`);
  for (const [k, t] of top(by, 25)) console.log(`${(t / moves).toFixed(3).padStart(8)}  ${k.slice(0, 240)}`);
}
