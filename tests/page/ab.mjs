// Builds against each other, by hand (not in CI): scripted slider moves (`serve.mjs`'s
// `scriptedMoves`) on each build in turn, a fresh page each time, rounds alternated so that a slow
// spell of the machine falls on both; per group the compute and draw medians and the worst compute +
// draw (ms).
//
//   node tests/page/ab.mjs DIST_A,DIST_B[,…] [ROUNDS] [MOVES] [SLIDERS]
//     (default 3 rounds of 100 moves on vehicle.sprung_mass,lqr.q.0,pid.body.kp,road.height,settling_band)
import path from 'node:path';
import { openPage, scriptedMoves, serve } from './serve.mjs';
const dists = process.argv[2].split(',');
const rounds = Number(process.argv[3] || 3), moves = Number(process.argv[4] || 100);
const groups = (process.argv[5] || 'vehicle.sprung_mass,lqr.q.0,pid.body.kp,road.height,settling_band').split(',');
const med = (xs) => { const a = [...xs].sort((a, b) => a - b); return a[a.length >> 1]; };
const res = {};
for (let r = 0; r < rounds; r++) for (const d of dists) {
  const { server, base } = await serve(path.resolve(d));
  const { browser, page } = await openPage();
  await page.goto(base, { waitUntil: 'load' });
  await page.waitForFunction(() => document.querySelector('#status')?.dataset.warm === '1', null, { timeout: 30000 });
  const line = [];
  for (const g of groups) {
    const s = await scriptedMoves(page, g, moves);
    const c = med(s.map((x) => x.c)), dr = med(s.map((x) => x.d)), w = Math.max(...s.map((x) => x.c + x.d));
    line.push(`${g.split('.')[0].slice(0, 7)} ${c.toFixed(1)}/${dr.toFixed(1)}/${w.toFixed(1)}`);
  }
  console.log(`${path.basename(d).padEnd(10)} r${r}: ${line.join(' | ')}`);
  await browser.close(); server.close();
}
