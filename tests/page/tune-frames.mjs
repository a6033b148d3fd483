// Tune PID's frames on a built page, by hand (not in CI):
//
//   node tests/page/tune-frames.mjs [DIST] [RUNS]     (DIST default target/dist-release, RUNS 5)
//
// Each run reloads the paper's case, clicks Tune PID and waits until the tuned gains' update is drawn.
// It prints the time to the tuned gains, the longest frame of the page's own work (`data-tick-max-ms`
// of #tune-progress: the tuner's frames, then those that load and update the tuned gains) and the
// frames after the tuner's last slice (`data-follow-up-ms`), and the longest interval between two animation
// frames (which also holds the browser's own style, layout and paint). The budgets (BENCHMARKS.md): 3 s
// and 16 ms.
import { chromium } from 'playwright-core';
import http from 'node:http';
import fs from 'node:fs';
import path from 'node:path';
const args = process.argv.slice(2);
const dist = path.resolve(args[0] || 'target/dist-release');
const runs = Number(args[1] || 5);
const SUB = '/sprung';
const types = { '.html': 'text/html', '.js': 'text/javascript', '.wasm': 'application/wasm', '.css': 'text/css', '.json': 'application/json', '.svg': 'image/svg+xml', '.png': 'image/png' };
const server = http.createServer((req, res) => {
  const url = new URL(req.url, 'http://x');
  let file = path.join(dist, decodeURIComponent(url.pathname.slice(SUB.length)));
  if (fs.existsSync(file) && fs.statSync(file).isDirectory()) file = path.join(file, 'index.html');
  fs.readFile(file, (err, data) => { if (err) { res.writeHead(404); res.end(); return; } res.writeHead(200, { 'Content-Type': types[path.extname(file)] || 'application/octet-stream', 'Cache-Control': 'no-store' }); res.end(data); });
});
await new Promise((r) => server.listen(0, '127.0.0.1', r));
const base = `http://127.0.0.1:${server.address().port}${SUB}/`;
const browser = await chromium.launch({ executablePath: '/usr/bin/chromium', args: ['--no-sandbox', '--disable-gpu', '--disable-dev-shm-usage', '--no-first-run'] });
const context = await browser.newContext({ viewport: { width: 1280, height: 800 }, deviceScaleFactor: 1 });
const page = await context.newPage();
const errors = [];
page.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
const results = [];
for (let i = 0; i < runs; i++) {
  await page.goto(base + '#v=1', { waitUntil: 'load' });
  await page.reload({ waitUntil: 'load' });
  await page.waitForFunction(() => document.querySelector('#status')?.dataset.warm === '1', null, { timeout: 30000 });
  results.push(await page.evaluate(async () => {
    const p = document.querySelector('#tune-progress');
    const st = document.querySelector('#status');
    const kp = () => document.querySelector('input[name="pid.body.kp"][data-role=number]')?.value;
    const before = kp();
    const t0 = performance.now();
    document.querySelector('#tune-pid').click();
    let frames = 0, started = false, last = t0;
    const gaps = [];
    const gap = () => { const now = performance.now(); gaps.push([now - last, frames, p.dataset.progress ?? '']); last = now; };
    while (frames < 4000) {
      await new Promise((r) => requestAnimationFrame(r));
      gap();
      frames++;
      const progress = p.dataset.progress ?? '';
      if (progress !== '') started = true;
      if (started && progress === '' && kp() !== before) break;
    }
    const wall = performance.now() - t0;
    const updates = Number(st.dataset.updates);
    for (let k = 0; k < 60 && Number(st.dataset.updates) === updates; k++) { await new Promise((r) => requestAnimationFrame(r)); gap(); frames++; }
    for (let k = 0; k < 10; k++) { await new Promise((r) => requestAnimationFrame(r)); gap(); frames++; }
    // The longest interval between two animation frames (the page's work, the browser's style, layout
    // and paint, and whatever else the machine runs), and the frame it ended.
    const worst = gaps.reduce((a, b) => (b[0] > a[0] ? b : a), [0, 0, '']);
    return { wall_ms: Math.round(wall), frames, tick_max_ms: Number(p.dataset.tickMaxMs), follow_up_ms: (p.dataset.followUpMs ?? '').trim(), kp: kp(), worst_interval_ms: worst[0].toFixed(1), worst_interval_at: `frame ${worst[1]}${worst[2] === '' ? '' : ', tuning'}`, intervals_over_20: gaps.filter((g) => g[0] > 20).length, over: gaps.filter((g) => g[0] > 20).map((g) => `${g[0].toFixed(0)}@${g[1]}${g[2] === "" ? "" : "t"}`).join(" ") };
  }));
  const r = results[results.length - 1];
  console.log(`run ${i + 1}: ${r.wall_ms} ms to the tuned gains over ${r.frames} frames; longest frame of work ${r.tick_max_ms} ms; longest frame interval ${r.worst_interval_ms} ms (${r.worst_interval_at}; ${r.intervals_over_20} over 20 ms: ${r.over}); after the last slice: [${r.follow_up_ms}] ms; Kp ${r.kp}`);
}
console.log(`longest frame of work over ${runs} runs: ${Math.max(...results.map((r) => r.tick_max_ms))} ms; slowest run ${Math.max(...results.map((r) => r.wall_ms))} ms`);
if (errors.length) console.log('console errors:', errors);
await browser.close();
server.close();
