// The built page served over HTTP from a sub-path, as on a static host (GitHub Pages, a department
// server): one server for every page script (check.mjs, axe.mjs, input-events.mjs, tune-frames.mjs,
// profile.mjs).
//
//   const { server, base } = await serve(dist);   // base: http://127.0.0.1:PORT/sprung/
//
// and, for the hand-run measurements (input-events.mjs, tune-frames.mjs, profile.mjs), one headless page at
// 1280×800 with its console errors collected:
//
//   const { browser, page, errors } = await openPage();
import http from 'node:http';
import { chromium } from 'playwright-core';
import fs from 'node:fs';
import path from 'node:path';

export const SUB = '/sprung';
const types = { '.html': 'text/html', '.js': 'text/javascript', '.wasm': 'application/wasm', '.css': 'text/css', '.png': 'image/png', '.svg': 'image/svg+xml', '.json': 'application/json' };

export async function serve(dist) {
  const root = path.resolve(dist);
  const server = http.createServer((req, res) => {
    const url = new URL(req.url, 'http://x');
    if (!url.pathname.startsWith(SUB + '/')) { res.writeHead(404); res.end('not found'); return; }
    let file = path.join(root, decodeURIComponent(url.pathname.slice(SUB.length)));
    if (!file.startsWith(root)) { res.writeHead(403); res.end(); return; }
    if (fs.existsSync(file) && fs.statSync(file).isDirectory()) file = path.join(file, 'index.html');
    fs.readFile(file, (err, data) => {
      if (err) { res.writeHead(404); res.end('not found'); return; }
      res.writeHead(200, { 'Content-Type': types[path.extname(file)] || 'application/octet-stream', 'Cache-Control': 'no-store' });
      res.end(data);
    });
  });
  await new Promise((r) => server.listen(0, '127.0.0.1', r));
  return { server, base: `http://127.0.0.1:${server.address().port}${SUB}/` };
}

export async function openPage() {
  const browser = await chromium.launch({ executablePath: '/usr/bin/chromium', args: ['--no-sandbox', '--disable-gpu', '--disable-dev-shm-usage', '--no-first-run'] });
  const context = await browser.newContext({ viewport: { width: 1280, height: 800 }, deviceScaleFactor: 1 });
  const page = await context.newPage();
  const errors = [];
  page.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
  return { browser, page, errors };
}

// `moves` scripted moves of one slider, as `check.mjs --measure` makes them: each sets the slider's
// value (25–75 % of its track, in a fixed scattered order) and dispatches an `input` event from the
// page's own script, then waits for the update it causes. Returns per move { c, d, detail }: compute
// and draw (ms) and `data-detail` of #status.
export function scriptedMoves(page, name, moves) {
  return page.evaluate(async ([name, moves]) => {
    const s = document.querySelector(`input[name="${name}"][data-role=slider]`);
    const st = document.querySelector('#status');
    const lo = Number(s.min), hi = Number(s.max);
    const out = [];
    for (let i = 0; i < moves; i++) {
      const before = Number(st.dataset.updates);
      s.value = String(lo + (hi - lo) * (0.25 + 0.5 * ((i * 37) % 100) / 100));
      s.dispatchEvent(new Event('input', { bubbles: true }));
      for (let k = 0; k < 20 && Number(st.dataset.updates) === before; k++) await new Promise((r) => requestAnimationFrame(r));
      out.push({ c: Number(st.dataset.computeMs), d: Number(st.dataset.drawMs), detail: st.dataset.detail });
    }
    return out;
  }, [name, moves]);
}
