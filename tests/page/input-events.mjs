// The page's update times measured two ways, by hand (not in CI), on a built page:
//
//   node tests/page/input-events.mjs [DIST] [JSON] [MOVES]     (DIST default target/dist-release)
//
// - scripted: as `check.mjs --measure`, MOVES (default 100) moves per slider group, each setting the
//   slider's value and dispatching an `input` event from the page's own script;
// - input events: the performance issue's method, 40 real mouse clicks per slider (lqr.q.0,
//   vehicle.sprung_mass, pid.body.kp) through the browser's input pipeline, each jumping to 30–70 % of
//   the track (the slider keeps the focus, so the pole locus is shown, as for a user).
// Both read compute and draw from #status after each update. INPUT_MOVES overrides the 40 clicks;
// SKIP_SCRIPTED=1 runs only the clicks. `data-detail` of #status, if a build writes it, is summarised too.
import fs from 'node:fs';
import path from 'node:path';
import { openPage, scriptedMoves, serve } from './serve.mjs';
const args = process.argv.slice(2);
const dist = path.resolve(args[0] || 'target/dist-release');
const out = args[1];
const moves = Number(args[2] || 100);
const { server, base } = await serve(dist);
const { browser, page, errors } = await openPage();
await page.goto(base, { waitUntil: 'load' });
await page.waitForFunction(() => document.querySelector('#status')?.dataset.warm === '1', null, { timeout: 30000 });
const q = (xs, p) => { const s = [...xs].sort((a, b) => a - b); return s[Math.min(s.length - 1, Math.floor(p * (s.length - 1) + 0.5))]; };
const summarise = (samples) => {
  const c = samples.map((x) => x.c), d = samples.map((x) => x.d), t = samples.map((x) => x.c + x.d);
  const det = {};
  for (const s of samples) for (const kv of (s.detail || '').split(',').filter(Boolean)) { const [k, v] = kv.split('='); (det[k] ||= []).push(Number(v)); }
  const detail = Object.fromEntries(Object.entries(det).map(([k, v]) => [k, { n: v.length, med: q(v, 0.5), max: Math.max(...v) }]));
  return { moves: samples.length, compute_median_ms: q(c, 0.5), compute_worst_ms: Math.max(...c), draw_median_ms: q(d, 0.5), draw_worst_ms: Math.max(...d), total_median_ms: q(t, 0.5), total_worst_ms: Math.max(...t), detail };
};
const report = { scripted: {}, input_events: {} };
const groups = { vehicle: 'vehicle.sprung_mass', lqr: 'lqr.q.0', pid: 'pid.body.kp', road: 'road.height', simulation: 'settling_band' };
for (const [g, name] of Object.entries(process.env.SKIP_SCRIPTED ? {} : groups)) {
  const samples = await scriptedMoves(page, name, moves);
  report.scripted[g] = summarise(samples);
}
// The issue's method: real input events (mouse clicks on the slider), 40 per slider, 30–70 % of the range.
for (const name of ['lqr.q.0', 'vehicle.sprung_mass', 'pid.body.kp']) {
  const sel = `input[name="${name}"][data-role=slider]`;
  await page.locator(sel).scrollIntoViewIfNeeded();
  const box = await page.locator(sel).boundingBox();
  const samples = [];
  for (let i = 0; i < Number(process.env.INPUT_MOVES || 40); i++) {
    const before = await page.evaluate(() => Number(document.querySelector('#status').dataset.updates));
    const f = 0.3 + 0.4 * ((i * 37) % 40) / 40;
    await page.mouse.click(box.x + box.width * f, box.y + box.height / 2);
    await page.waitForFunction((b) => Number(document.querySelector('#status').dataset.updates) > b, before, { timeout: 5000 }).catch(() => {});
    samples.push(await page.evaluate(() => { const st = document.querySelector('#status'); return { c: Number(st.dataset.computeMs), d: Number(st.dataset.drawMs), detail: st.dataset.detail }; }));
  }
  report.input_events[name] = summarise(samples);
}
report.errors = errors;
await browser.close(); server.close();
const line = (k, g) => `${k.padEnd(22)} compute med ${g.compute_median_ms.toFixed(2)} worst ${g.compute_worst_ms.toFixed(2)} | draw med ${g.draw_median_ms.toFixed(2)} worst ${g.draw_worst_ms.toFixed(2)} | total med ${g.total_median_ms.toFixed(2)} worst ${g.total_worst_ms.toFixed(2)}  ${Object.entries(g.detail).map(([k, v]) => `${k}:${v.med.toFixed(2)}/${v.max.toFixed(1)}(${v.n})`).join(' ')}`;
for (const [k, g] of Object.entries(report.scripted)) console.log('scripted ' + line(k, g));
for (const [k, g] of Object.entries(report.input_events)) console.log('input    ' + line(k, g));
if (errors.length) console.log('errors', errors);
if (out) fs.writeFileSync(out, JSON.stringify(report, null, 2));
