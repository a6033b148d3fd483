// Tune PID's frames on a built page, by hand (not in CI):
//
//   node tests/page/tune-frames.mjs [DIST] [RUNS]     (DIST default target/dist-release, RUNS 5)
//
// Each run reloads the paper's case, clicks Tune PID and waits until the tuned gains' update is done
// (`tuneOnce`, as `check.mjs --measure`). It prints the time to the tuned gains, the longest frame of
// the page's own work, the longest interval between two animation frames (which also holds the
// browser's own style, layout and paint) with the intervals over 20 ms (ms@frame, t: while tuning),
// and the frames after the tuner's last slice. The budgets (BENCHMARKS.md): 3 s and 16 ms.
import path from 'node:path';
import { openPage, serve } from './serve.mjs';
import { tuneOnce } from './tune-run.mjs';

const args = process.argv.slice(2);
const dist = path.resolve(args[0] || 'target/dist-release');
const runs = Number(args[1] || 5);
const { server, base } = await serve(dist);
const { browser, page, errors } = await openPage();
const results = [];
for (let i = 0; i < runs; i++) {
  await page.goto(base + '#v=1', { waitUntil: 'load' });
  await page.reload({ waitUntil: 'load' });
  await page.waitForFunction(() => document.querySelector('#status')?.dataset.warm === '1', null, { timeout: 30000 });
  const r = await tuneOnce(page);
  results.push(r);
  console.log(`run ${i + 1}: ${r.gains_ms.toFixed(0)} ms to the tuned gains over ${r.frames} frames; longest frame of work ${r.tick_max_ms} ms; longest frame interval ${r.worst_frame_ms.toFixed(1)} ms (${r.worst_frame_at}; ${r.over_20_ms.length} over 20 ms: ${r.over_20_ms.join(' ')}); after the last slice: [${r.follow_up_ms}] ms; Kp ${r.kp_after}`);
}
console.log(`longest frame of work over ${runs} runs: ${Math.max(...results.map((r) => r.tick_max_ms))} ms; slowest run ${Math.max(...results.map((r) => r.gains_ms)).toFixed(0)} ms`);
if (errors.length) console.log('console errors:', errors);
await browser.close();
server.close();
