// Page-level check of a built Sprung page (trunk build --release output) in headless Chromium.
//
//   node tests/page/check.mjs --dist dist [--screenshots DIR] [--measure] [--json FILE]
//
// Always: serves DIST on 127.0.0.1, loads it, waits for the first update, checks that the four charts
// are drawn (non-blank canvases), that the controls, charts and figures table are inside the viewport
// and do not overlap at 1280×800 and 1024×768, and that no console error or page error was logged.
// Sharing (always): sliders set on one page, the URL it writes opened in a fresh browser context (empty
//   storage) shows the same figures table and controls; reload, back/forward and the localStorage restore
//   (no fragment) bring back the right settings; Export config, run through the native CLI
//   (`--cli PATH`, default target/release/sprung: `sprung metrics --config FILE`), reproduces every
//   figure cell's data-value to 1e-9 relative; Import config (#import-file) shows the file in the
//   controls, and a malformed file or one with an unknown key shows a message naming the key and
//   changes nothing.
// Classroom (always, tests/page/classroom.mjs): axe-core finds no serious or critical violation in any
//   view or the lessons panel; charts have text alternatives; tabs take arrow keys; labels are whole and
//   log sliders at least 160 px at 1280×800; Shift+arrow steps coarsely; a lesson sets its scenario and
//   its answer follows the live figures; projector mode (present=1) at 1920×1080 has text of at least
//   18 px and no overlap; reduced motion stops the animation; with the network off a reload still
//   works (service worker), all from the sub-path /sprung/ the page is served under.
// Trade-off (always): the Trade-off tab's map completes (all 576 designs), is drawn, and stays inside the
//   viewport without overlapping the controls or the figures, at both sizes.
// --measure: 100 scripted slider moves per slider group, median and worst compute/draw from #status,
//   checked against the budgets (median compute ≤ 2 ms, worst compute+draw ≤ 16 ms); exits 1 if missed.
//   Also the trade-off map's time to complete after a change (budget 1 s) and its longest frame, and the
//   pole locus's compute time per frame while a slider has focus (budget 16 ms).
import { chromium } from 'playwright-core';
import fs from 'node:fs';
import path from 'node:path';
import os from 'node:os';
import { execFileSync } from 'node:child_process';
import { classroomChecks } from './classroom.mjs';
import { serve } from './serve.mjs';
import { tuneOnce } from './tune-run.mjs';

const args = process.argv.slice(2);
const opt = (name, dflt) => {
  const i = args.indexOf(name);
  return i >= 0 ? args[i + 1] : dflt;
};
const flag = (name) => args.includes(name);
const dist = path.resolve(opt('--dist', 'dist'));
const shots = opt('--screenshots', null);
const jsonOut = opt('--json', null);
const measure = flag('--measure');
const cli = path.resolve(opt('--cli', 'target/release/sprung'));

const { server, base } = await serve(dist);

const browser = await chromium.launch({
  executablePath: process.env.CHROMIUM || '/usr/bin/chromium',
  args: ['--no-sandbox', '--disable-gpu', '--disable-dev-shm-usage', '--disable-background-networking',
    '--disable-component-update', '--disable-sync', '--no-first-run', '--disable-quic'],
});
const failures = [];
const fail = (m) => { failures.push(m); console.error('FAIL: ' + m); };
const report = { base, viewports: {}, groups: {} };

async function openPage(width, height, url = base) {
  const context = await browser.newContext({ viewport: { width, height }, deviceScaleFactor: 1 });
  const page = await context.newPage();
  const errors = [];
  page.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
  page.on('pageerror', (e) => errors.push(String(e)));
  const t0 = Date.now();
  await page.goto(url, { waitUntil: 'load' });
  await page.waitForFunction(() => Number(document.querySelector('#status')?.dataset.updates || 0) >= 1, null, { timeout: 30000 });
  const firstDraw = await page.evaluate(() => Number(document.querySelector('#status').dataset.firstDrawMs || NaN));
  return { context, page, errors, firstDraw, wall: Date.now() - t0 };
}

async function layoutCheck(page, width, height) {
  return page.evaluate(([w, h]) => {
    const ids = ['.controls', '#chart-travel', '#chart-accel', '#chart-disp', '#chart-poles', '#metrics', '#random-road'];
    const boxes = ids.map((s) => { const r = document.querySelector(s).getBoundingClientRect(); return { s, x: r.left, y: r.top, r: r.right, b: r.bottom }; });
    const problems = [];
    for (const b of boxes) {
      // The random-road row is one or two lines of text; everything else is a chart, a table or a panel.
      const minH = b.s === '#random-road' ? 14 : 50;
      if (b.r - b.x < 50 || b.b - b.y < minH) problems.push(`${b.s} is too small (${Math.round(b.r - b.x)}×${Math.round(b.b - b.y)})`);
      if (b.x < -0.5 || b.y < -0.5 || b.r > w + 0.5 || b.b > h + 0.5) problems.push(`${b.s} is outside the ${w}×${h} viewport: ${JSON.stringify(b)}`);
    }
    for (let i = 0; i < boxes.length; i++) for (let j = i + 1; j < boxes.length; j++) {
      const a = boxes[i], c = boxes[j];
      const ox = Math.min(a.r, c.r) - Math.max(a.x, c.x), oy = Math.min(a.b, c.b) - Math.max(a.y, c.y);
      if (ox > 0.5 && oy > 0.5) problems.push(`${a.s} overlaps ${c.s}`);
    }
    const blank = [];
    for (const id of ['chart-travel', 'chart-accel', 'chart-disp', 'chart-poles']) {
      const c = document.getElementById(id);
      const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
      let inked = 0;
      for (let k = 3; k < d.length; k += 4 * 7) if (d[k] !== 0 && !(d[k - 3] > 250 && d[k - 2] > 250 && d[k - 1] > 250)) inked++;
      if (inked < 50) blank.push(id);
      if (c.width !== Math.round(c.clientWidth * devicePixelRatio)) problems.push(`${id} backing store ${c.width} ≠ CSS ${c.clientWidth} × dpr`);
    }
    if (blank.length) problems.push('blank charts: ' + blank.join(', '));
    const tableRows = document.querySelectorAll('#metrics tbody tr').length;
    if (tableRows !== 9) problems.push(`figures table has ${tableRows} rows, expected 9`);
    return problems;
  }, [width, height]);
}

for (const [w, h] of [[1280, 800], [1024, 768]]) {
  const { context, page, errors, firstDraw, wall } = await openPage(w, h);
  const problems = await layoutCheck(page, w, h);
  problems.forEach((p) => fail(`${w}×${h}: ${p}`));
  errors.forEach((e) => fail(`${w}×${h}: console error: ${e}`));
  // The trade-off tab: the map completes and fits.
  await page.click('.view-tabs [data-view=tradeoff]');
  const done = await page.waitForFunction(() => { const c = document.querySelector('#chart-tradeoff'); return c.dataset.total && c.dataset.done === c.dataset.total; }, null, { timeout: 20000 }).then(() => true).catch(() => false);
  if (!done) problems.push('the trade-off map did not complete');
  const tradeoff = await page.evaluate(([w, h]) => {
    const out = [];
    const c = document.getElementById('chart-tradeoff');
    const r = c.getBoundingClientRect();
    if (r.width < 300 || r.height < 200) out.push(`#chart-tradeoff is too small (${Math.round(r.width)}×${Math.round(r.height)})`);
    if (r.left < -0.5 || r.top < -0.5 || r.right > w + 0.5 || r.bottom > h + 0.5) out.push('#chart-tradeoff is outside the viewport');
    for (const s of ['.controls', '#metrics', '#random-road']) {
      const o = document.querySelector(s).getBoundingClientRect();
      if (Math.min(r.right, o.right) - Math.max(r.left, o.left) > 0.5 && Math.min(r.bottom, o.bottom) - Math.max(r.top, o.top) > 0.5) out.push(`#chart-tradeoff overlaps ${s}`);
    }
    const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
    let inked = 0;
    for (let k = 3; k < d.length; k += 4 * 7) if (d[k] !== 0 && !(d[k - 3] > 250 && d[k - 2] > 250 && d[k - 1] > 250)) inked++;
    if (inked < 500) out.push('#chart-tradeoff is blank');
    return { problems: out, wall_ms: Number(c.dataset.wallMs), failed: Number(c.dataset.failed) };
  }, [w, h]);
  problems.push(...tradeoff.problems);
  tradeoff.problems.forEach((p) => fail(`${w}×${h}: ${p}`));
  if (shots) await page.screenshot({ path: path.join(shots, `page-tradeoff-${w}x${h}.png`) });
  await page.click('.view-tabs [data-view=time]');
  console.log(`${w}×${h}: trade-off map complete in ${tradeoff.wall_ms} ms (${tradeoff.failed} failed designs)`);
  report.viewports[`${w}x${h}`] = { first_draw_ms: firstDraw, load_wall_ms: wall, problems, tradeoff_wall_ms: tradeoff.wall_ms };
  console.log(`${w}×${h}: first draw at ${firstDraw.toFixed(0)} ms after navigation start; layout ${problems.length ? 'PROBLEMS' : 'ok'}`);
  if (shots) {
    fs.mkdirSync(shots, { recursive: true });
    await page.screenshot({ path: path.join(shots, `page-${w}x${h}.png`) });
  }
  await context.close();
}


// ---- Sharing: permalink, reload, back/forward, localStorage, export → CLI, import ----
{
  const ready = (page) => page.waitForFunction(() => Number(document.querySelector('#status')?.dataset.updates || 0) >= 1, null, { timeout: 30000 });
  const newPage = async () => {
    const context = await browser.newContext({ viewport: { width: 1280, height: 800 }, deviceScaleFactor: 1, acceptDownloads: true });
    const page = await context.newPage();
    const errors = [];
    page.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
    page.on('pageerror', (e) => errors.push(String(e)));
    return { context, page, errors };
  };
  // Every control's value, by name (a slider and its box share the name: both are listed).
  const controls = (page) => page.evaluate(() => [...document.querySelectorAll('.controls [name]')].map((e) => `${e.name}=${e.type === 'checkbox' ? e.checked : e.value}`));
  // The figures: the table and every panel filled with it. An update changes only the elements of
  // these that changed, so comparing them after slider moves with a fresh page checks that patching.
  const figuresMarkup = () => ['metrics', 'badges', 'comfort', 'random-road', 'hardware', 'cost-panel', 'benchmark']
    .map((id) => document.getElementById(id)?.innerHTML ?? '').join('\n');
  const table = (page) => page.evaluate(figuresMarkup);
  const updates = (page) => page.evaluate(() => Number(document.querySelector('#status').dataset.updates));
  // Moves a slider (input while dragging, change on release), or sets a box/select/checkbox.
  const set = (page, name, value, role = 'slider') => page.evaluate(([name, value, role]) => {
    const el = role === 'select' ? document.querySelector(`select[name="${name}"]`) : document.querySelector(`input[name="${name}"][data-role=${role}]`);
    if (role === 'check') el.checked = value; else el.value = String(value);
    el.dispatchEvent(new Event('input', { bubbles: true }));
    el.dispatchEvent(new Event('change', { bubbles: true }));
  }, [name, value, role]);
  const boxValue = (page, name) => page.evaluate((name) => document.querySelector(`input[name="${name}"][data-role=number]`).value, name);
  const settle = async (page, n0) => { await page.waitForFunction((n0) => Number(document.querySelector('#status').dataset.updates) > n0, n0, { timeout: 10000 }); };
  const same = (what, a, b) => {
    if (JSON.stringify(a) !== JSON.stringify(b)) fail(`share: ${what} differ:\n  ${JSON.stringify(a).slice(0, 400)}\n  ${JSON.stringify(b).slice(0, 400)}`);
  };
  const share = {};

  const A = await newPage();
  await A.page.goto(base, { waitUntil: 'load' });
  await ready(A.page);
  let n0 = await updates(A.page);
  await set(A.page, 'vehicle.sprung_mass', 312);
  await set(A.page, 'lqr.q.0', 7.5);
  await set(A.page, 'pid.body.kp', 5.25);
  await set(A.page, 'road.kind', 'step', 'select');
  await set(A.page, 'pid.travel.enabled', false, 'check');
  await settle(A.page, n0);
  // All five in the link: the page may take them in more than one update (the sets are separate
  // round trips), each a history entry.
  await A.page.waitForFunction(() => ['vehicle.sprung_mass=312', 'lqr.q.0=', 'pid.body.kp=', 'road.kind=step', 'pid.travel.enabled=false'].every((k) => location.hash.includes(k)), null, { timeout: 10000 });
  const href1 = await A.page.evaluate(() => location.href);
  const table1 = await table(A.page);
  const controls1 = await controls(A.page);
  share.permalink = href1.slice(href1.indexOf('#'));
  console.log(`share: permalink ${share.permalink}`);

  // A fresh browser context (no storage), opened on the link.
  const B = await newPage();
  await B.page.goto(href1, { waitUntil: 'load' });
  await ready(B.page);
  same('figures table in a fresh context', await table(B.page), table1);
  same('controls in a fresh context', await controls(B.page), controls1);
  same('URL in a fresh context', await B.page.evaluate(() => location.href), href1);
  // Reload.
  await B.page.reload({ waitUntil: 'load' });
  await ready(B.page);
  same('figures table after reload', await table(B.page), table1);
  same('controls after reload', await controls(B.page), controls1);
  B.errors.forEach((e) => fail(`share (fresh context): console error: ${e}`));
  await B.context.close();

  // Back/forward: a second committed change is a new history entry.
  n0 = await updates(A.page);
  await set(A.page, 'vehicle.sprung_mass', 400);
  await settle(A.page, n0);
  await A.page.waitForFunction(() => location.hash.includes('vehicle.sprung_mass=400'), null, { timeout: 10000 });
  const table2 = await table(A.page);
  const controls2 = await controls(A.page);
  if (table2 === table1) fail('share: the second change did not change the figures table');
  await A.page.goBack();
  await A.page.waitForFunction(() => document.querySelector('input[name="vehicle.sprung_mass"][data-role=number]').value === '312', null, { timeout: 10000 });
  await A.page.waitForFunction(`(${figuresMarkup})() === ${JSON.stringify(table1)}`, null, { timeout: 10000 }).catch(() => {});
  same('URL after back', await A.page.evaluate(() => location.href), href1);
  same('figures table after back', await table(A.page), table1);
  same('controls after back', await controls(A.page), controls1);
  await A.page.goForward();
  await A.page.waitForFunction(() => document.querySelector('input[name="vehicle.sprung_mass"][data-role=number]').value === '400', null, { timeout: 10000 });
  await A.page.waitForFunction(`(${figuresMarkup})() === ${JSON.stringify(table2)}`, null, { timeout: 10000 }).catch(() => {});
  same('figures table after forward', await table(A.page), table2);
  same('controls after forward', await controls(A.page), controls2);

  // No fragment: the last settings kept in this browser (localStorage).
  const stored = await A.page.evaluate(() => localStorage.getItem('sprung.last'));
  if (!stored || !stored.includes('vehicle.sprung_mass=400')) fail(`share: localStorage holds ${JSON.stringify(stored)}`);
  await A.page.goto(base, { waitUntil: 'load' });
  await ready(A.page);
  same('figures table restored from localStorage', await table(A.page), table2);
  same('controls restored from localStorage', await controls(A.page), controls2);

  // A small move of the LQR's weight changes the LQR's figures only, so the figures are patched in
  // place (markup_patch): the passive cell and the LQR's cell stay the same nodes, the LQR's has new
  // text and `data-value`, and every panel then reads as a freshly parsed page does.
  const cell = (sus) => `#metrics td[data-suspension=${sus}][data-output=travel][data-metric=peak]`;
  await A.page.evaluate(([p, l]) => { window.__cells = [document.querySelector(p), document.querySelector(l)]; window.__lqrCell = window.__cells[1].outerHTML; }, [cell('passive'), cell('lqr')]);
  const q0 = Number(await A.page.evaluate(() => document.querySelector('input[name="lqr.q.0"][data-role=slider]').value));
  const hash0 = await A.page.evaluate(() => location.hash);
  n0 = await updates(A.page);
  await set(A.page, 'lqr.q.0', q0 + 0.01);
  await settle(A.page, n0);
  const kept = await A.page.evaluate(([p, l]) => [document.querySelector(p) === window.__cells[0], document.querySelector(l) === window.__cells[1], window.__cells[1].outerHTML !== window.__lqrCell], [cell('passive'), cell('lqr')]);
  if (!kept[0] || !kept[1] || !kept[2]) fail(`share: a small move of lqr.q.0 did not patch the table in place (passive cell kept: ${kept[0]}, LQR cell kept: ${kept[1]}, LQR cell changed: ${kept[2]})`);
  const patched = await table(A.page);
  if (patched === table2) fail('share: the small move of lqr.q.0 did not change the figures');
  await A.page.waitForFunction((h) => location.hash !== h, hash0, { timeout: 10000 });
  await A.page.reload({ waitUntil: 'load' });
  await ready(A.page);
  same('patched figures against a freshly parsed page', await table(A.page), patched);
  // Moves of the sprung mass change every suspension's figures, most of them in place: each panel
  // then reads as a freshly parsed page does too.
  for (const mass of [355, 310]) {
    const hash = await A.page.evaluate(() => location.hash);
    n0 = await updates(A.page);
    await set(A.page, 'vehicle.sprung_mass', mass);
    await settle(A.page, n0);
    const moved = await table(A.page);
    await A.page.waitForFunction((h) => location.hash !== h, hash, { timeout: 10000 });
    await A.page.reload({ waitUntil: 'load' });
    await ready(A.page);
    same(`figures patched by a move of vehicle.sprung_mass to ${mass} against a freshly parsed page`, await table(A.page), moved);
  }

  // Frames kept (src/web/frames.rs): moves of lqr.q.0 to and fro leave the time charts' axes as they
  // were, so their frames, and the lines under the LQR's, are put back instead of drawn again. The
  // charts then hold the pixels that they hold when drawn whole (at the same canvas sizes).
  const pixels = (page) => page.evaluate(() => ['chart-travel', 'chart-accel', 'chart-disp'].map((id) => {
    const c = document.getElementById(id);
    const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
    let h = 0;
    for (let i = 0; i < d.length; i++) h = (Math.imul(h, 31) + d[i]) | 0;
    return `${id} ${c.width}x${c.height} ${h}`;
  }));
  const framesKept = (page) => page.evaluate(() => Number(document.querySelector('#status').dataset.framesKept));
  const move = async (v) => { n0 = await updates(A.page); await set(A.page, 'lqr.q.0', v); await settle(A.page, n0); };
  const keptBefore = await framesKept(A.page);
  for (const v of [q0 + 0.3, q0 + 0.01, q0 + 0.3, q0 + 0.01, q0 + 0.3]) await move(v);
  share.frames_kept = (await framesKept(A.page)) - keptBefore;
  if (!(share.frames_kept >= 3)) fail(`share: moves of lqr.q.0 to and fro put back ${share.frames_kept} pictures, expected at least 3`);
  const withKept = await pixels(A.page);
  const keptThen = await framesKept(A.page);
  // Away and back so that nothing kept fits: another mass, where a move of lqr.q.0 keeps other
  // pictures in place of these; the mass back; lqr.q.0 back.
  const mass = await A.page.evaluate(() => document.querySelector('input[name="vehicle.sprung_mass"][data-role=slider]').value);
  const setMass = async (m) => { n0 = await updates(A.page); await set(A.page, 'vehicle.sprung_mass', m); await settle(A.page, n0); };
  await setMass(Number(mass) * 1.5);
  await move(q0 + 0.01);
  await setMass(mass);
  await move(q0 + 0.3);
  if (await framesKept(A.page) !== keptThen) fail(`share: the moves away and back put back ${(await framesKept(A.page)) - keptThen} pictures: no whole draw to compare with`);
  same('time charts drawn with kept frames and drawn whole', withKept, await pixels(A.page));
  console.log(`share: ${share.frames_kept} pictures put back over 5 moves of lqr.q.0; the time charts hold the pixels of a whole draw`);

  // Export config → the native CLI reproduces every figure cell to 1e-9.
  const tmp = fs.mkdtempSync(path.join(os.tmpdir(), 'sprung-check-'));
  const [download] = await Promise.all([A.page.waitForEvent('download', { timeout: 10000 }), A.page.click('button[data-action=export]')]);
  const exported = path.join(tmp, 'exported.json');
  await download.saveAs(exported);
  share.exported_name = download.suggestedFilename();
  const cells = await A.page.evaluate(() => [...document.querySelectorAll('#metrics td[data-metric]')].map((td) => ({
    s: td.dataset.suspension, o: td.dataset.output, m: td.dataset.metric, v: td.hasAttribute('data-value') ? Number(td.dataset.value) : null, text: td.firstChild?.textContent,
  })));
  if (cells.length !== 27) fail(`share: ${cells.length} figure cells with data-metric, expected 27`);
  let worst = 0;
  if (!fs.existsSync(cli)) {
    fail(`share: no CLI at ${cli} (build it with cargo build --release --bin sprung, or pass --cli PATH)`);
  } else {
    const figures = JSON.parse(execFileSync(cli, ['metrics', '--config', exported], { encoding: 'utf8' }));
    for (const c of cells) {
      const want = figures[c.s]?.[c.o]?.[c.m];
      if (want === undefined) { fail(`share: the CLI has no ${c.s}.${c.o}.${c.m}`); continue; }
      if (want === null || c.v === null) {
        if (want !== c.v) fail(`share: ${c.s} ${c.o} ${c.m}: page ${c.v}, CLI ${want}`);
        continue;
      }
      const rel = Math.abs(c.v - want) / Math.max(Math.abs(want), 1e-300);
      worst = Math.max(worst, want === c.v ? 0 : rel);
      if (!(rel <= 1e-9) && c.v !== want) fail(`share: ${c.s} ${c.o} ${c.m}: page ${c.v} (shown ${c.text}), CLI ${want}, relative difference ${rel}`);
    }
    share.cli_cells = cells.length;
    share.cli_worst_relative_difference = worst;
    console.log(`share: ${cells.length} figure cells match \`sprung metrics\` on the exported config (worst relative difference ${worst})`);
  }

  // Import: a good config shows in the controls; a malformed one and one with an unknown key change nothing.
  const importFile = async (name, text) => A.page.setInputFiles('#import-file', { name, mimeType: 'application/json', buffer: Buffer.from(text) });
  n0 = await updates(A.page);
  await importFile('good.json', JSON.stringify({ vehicle: { sprung_mass: 280 }, lqr: { r: 2 }, road: { kind: 'step', height: 0.05 } }));
  await A.page.waitForFunction(() => document.querySelector('input[name="vehicle.sprung_mass"][data-role=number]').value === '280', null, { timeout: 10000 });
  await settle(A.page, n0);
  for (const [name, want] of [['vehicle.sprung_mass', '280'], ['lqr.r', '2'], ['road.height', '0.05']]) {
    const got = await boxValue(A.page, name);
    if (got !== want) fail(`share: after import ${name} shows ${got}, expected ${want}`);
  }
  if (await A.page.evaluate(() => document.querySelector('select[name="road.kind"]').value) !== 'step') fail('share: after import road.kind is not step');
  await A.page.waitForFunction(() => location.hash.includes('vehicle.sprung_mass=280'), null, { timeout: 10000 }).catch(() => fail('share: the import did not update the URL'));
  const tableImported = await table(A.page);
  const controlsImported = await controls(A.page);
  for (const [name, text, key] of [
    ['malformed.json', '{"vehicle": {"sprung_mass": 300,', null],
    ['unknown-key.json', '{"vehicle": {"sprung_mas": 300}}', 'sprung_mas'],
    ['bad-value.json', '{"lqr": {"r": -1}}', 'lqr.r'],
  ]) {
    await A.page.evaluate(() => { document.querySelector('#error').textContent = ''; });
    await importFile(name, text);
    await A.page.waitForFunction(() => document.querySelector('#error').textContent !== '', null, { timeout: 10000 }).catch(() => {});
    const msg = await A.page.evaluate(() => document.querySelector('#error').textContent);
    if (!msg) fail(`share: importing ${name} showed no message`);
    if (key && !msg.includes(key)) fail(`share: importing ${name}: the message ${JSON.stringify(msg)} does not name ${key}`);
    await new Promise((r) => setTimeout(r, 100));
    same(`figures table after importing ${name}`, await table(A.page), tableImported);
    same(`controls after importing ${name}`, await controls(A.page), controlsImported);
    share[`import_${name}`] = msg;
  }
  A.errors.forEach((e) => fail(`share: console error: ${e}`));
  await A.context.close();
  fs.rmSync(tmp, { recursive: true, force: true });
  report.share = share;
  console.log('share: permalink, fresh context, reload, back/forward, localStorage, patched figures, export → CLI, import checked');
}

const quantile = (xs, q) => { const s = [...xs].sort((a, b) => a - b); return s[Math.min(s.length - 1, Math.floor(q * (s.length - 1) + 0.5))]; };

if (measure) {
  const { context, page, errors } = await openPage(1280, 800);
  // The page warms its pipeline after the first draw (see schedule_warm_up); a user needs longer than
  // that to reach a slider, so measure from then on.
  await page.waitForFunction(() => document.querySelector('#status').dataset.warm === '1', null, { timeout: 10000 });
  // One slider per group; each move sets a new position and waits for the update it causes.
  const groups = {
    vehicle: 'vehicle.sprung_mass', lqr: 'lqr.q.0', pid: 'pid.body.kp', road: 'road.height', simulation: 'settling_band',
  };
  for (const [group, name] of Object.entries(groups)) {
    const samples = await page.evaluate(async (name) => {
      const s = document.querySelector(`input[name="${name}"][data-role=slider]`);
      const st = document.querySelector('#status');
      const lo = Number(s.min), hi = Number(s.max);
      const out = [];
      for (let i = 0; i < 100; i++) {
        const before = Number(st.dataset.updates);
        s.value = String(lo + (hi - lo) * (0.25 + 0.5 * ((i * 37) % 100) / 100));
        s.dispatchEvent(new Event('input', { bubbles: true }));
        for (let k = 0; k < 20 && Number(st.dataset.updates) === before; k++) await new Promise((r) => requestAnimationFrame(r));
        out.push([Number(st.dataset.computeMs), Number(st.dataset.drawMs), Number(st.dataset.engineMs), Number(st.dataset.rememberMs)]);
      }
      return out;
    }, name);
    const compute = samples.map((x) => x[0]), draw = samples.map((x) => x[1]), total = samples.map((x) => x[0] + x[1]);
    const g = {
      slider: name, moves: samples.length,
      compute_median_ms: quantile(compute, 0.5), compute_worst_ms: Math.max(...compute),
      draw_median_ms: quantile(draw, 0.5), draw_worst_ms: Math.max(...draw),
      total_median_ms: quantile(total, 0.5), total_worst_ms: Math.max(...total),
      engine_median_ms: quantile(samples.map((x) => x[2]), 0.5), remember_median_ms: quantile(samples.map((x) => x[3]), 0.5),
    };
    g.slowest = total.map((v, i) => [i, v]).sort((a, b) => b[1] - a[1]).slice(0, 5);
    report.groups[group] = g;
    console.log(`${group.padEnd(10)} (${name}): compute median ${g.compute_median_ms.toFixed(2)} ms, worst ${g.compute_worst_ms.toFixed(2)} ms; draw median ${g.draw_median_ms.toFixed(2)} ms, worst ${g.draw_worst_ms.toFixed(2)} ms; total worst ${g.total_worst_ms.toFixed(2)} ms (engine median ${g.engine_median_ms.toFixed(2)}, url+storage median ${g.remember_median_ms.toFixed(2)})`);
    if (g.compute_median_ms > 2) fail(`${group}: median compute ${g.compute_median_ms} ms > 2 ms budget`);
    if (g.total_worst_ms > 16) fail(`${group}: worst compute+draw ${g.total_worst_ms} ms > 16 ms budget`);
  }
  // The pole locus: focus a slider, count the frames and time until its 64 values are drawn.
  report.locus = {};
  for (const name of ['lqr.q.0', 'pid.body.kp', 'vehicle.sprung_mass']) {
    const r = await page.evaluate(async (name) => {
      const s = document.querySelector(`input[name="${name}"][data-role=slider]`);
      const c = document.querySelector('#chart-poles');
      // End the scripted drags above (input events without their change) and take the focus away.
      for (const o of document.querySelectorAll('input[data-role=slider]')) o.dispatchEvent(new Event('change', { bubbles: true }));
      s.blur();
      for (let k = 0; k < 3; k++) await new Promise((r) => requestAnimationFrame(r));
      const t0 = performance.now();
      s.focus();
      let last = t0, worst = 0, frames = 0;
      while (c.dataset.locusValues !== '64' && frames < 300) {
        await new Promise((r) => requestAnimationFrame(r));
        const now = performance.now();
        worst = Math.max(worst, now - last);
        last = now;
        frames++;
      }
      const out = { key: c.dataset.locus, values: Number(c.dataset.locusValues), compute_ms: Number(c.dataset.locusMs), draw_ms: Number(c.dataset.drawMs), frames, wall_ms: performance.now() - t0, worst_frame_ms: worst };
      s.blur();
      return out;
    }, name);
    r.compute_per_frame_ms = r.compute_ms / Math.max(1, r.frames - 1);
    report.locus[name] = r;
    console.log(`locus of ${name}: ${r.values} values in ${r.frames} frames (${r.wall_ms.toFixed(0)} ms), compute ${r.compute_ms.toFixed(1)} ms, map with the locus drawn in ${r.draw_ms.toFixed(1)} ms, longest frame ${r.worst_frame_ms.toFixed(1)} ms`);
    if (r.key !== name || r.values !== 64) fail(`locus of ${name}: not drawn (${JSON.stringify(r)})`);
    if (r.compute_ms / Math.max(1, r.frames - 1) > 16) fail(`locus of ${name}: ${r.compute_per_frame_ms} ms of compute per frame > 16 ms`);
  }
  // Slider moves while the locus is shown (the slider has focus): the update's budget still holds.
  {
    const samples = await page.evaluate(async () => {
      const s = document.querySelector('input[name="lqr.q.1"][data-role=slider]');
      const st = document.querySelector('#status');
      s.focus();
      for (let k = 0; k < 30 && document.querySelector('#chart-poles').dataset.locusValues !== '64'; k++) await new Promise((r) => requestAnimationFrame(r));
      const out = [];
      let last = performance.now(), worst = 0;
      for (let i = 0; i < 60; i++) {
        const before = Number(st.dataset.updates);
        s.value = String(4 + 6 * ((i * 37) % 60) / 60);
        s.dispatchEvent(new Event('input', { bubbles: true }));
        for (let k = 0; k < 20 && Number(st.dataset.updates) === before; k++) await new Promise((r) => requestAnimationFrame(r));
        const now = performance.now();
        worst = Math.max(worst, now - last);
        last = now;
        out.push(Number(st.dataset.computeMs) + Number(st.dataset.drawMs));
      }
      s.blur();
      return { totals: out, worst_gap_ms: worst };
    });
    const g = { moves: samples.totals.length, total_median_ms: quantile(samples.totals, 0.5), total_worst_ms: Math.max(...samples.totals), worst_gap_ms: samples.worst_gap_ms };
    report.groups.lqr_with_locus = g;
    console.log(`lqr.q.1 with its locus: compute+draw median ${g.total_median_ms.toFixed(2)} ms, worst ${g.total_worst_ms.toFixed(2)} ms`);
    if (g.total_worst_ms > 16) fail(`lqr with locus: worst compute+draw ${g.total_worst_ms} ms > 16 ms budget`);
  }
  // The trade-off map: time to complete after a change, and its longest frame meanwhile.
  {
    await page.click('.view-tabs [data-view=tradeoff]');
    await page.waitForFunction(() => { const c = document.querySelector('#chart-tradeoff'); return c.dataset.total && c.dataset.done === c.dataset.total; }, null, { timeout: 20000 });
    const runs = [];
    for (let i = 0; i < 5; i++) {
      runs.push(await page.evaluate(async (i) => {
        const s = document.querySelector('input[name="road.speed_kmh"][data-role=slider]');
        const c = document.querySelector('#chart-tradeoff');
        s.value = String(60 + 5 * i);
        s.dispatchEvent(new Event('input', { bubbles: true }));
        s.dispatchEvent(new Event('change', { bubbles: true }));
        const t0 = performance.now();
        let last = t0, worst = 0, frames = 0;
        await new Promise((r) => requestAnimationFrame(r));
        while (!(c.dataset.done === c.dataset.total && c.dataset.wallMs) && frames < 600) {
          await new Promise((r) => requestAnimationFrame(r));
          const now = performance.now();
          worst = Math.max(worst, now - last);
          last = now;
          frames++;
        }
        return { wall_ms: performance.now() - t0, map_wall_ms: Number(c.dataset.wallMs), compute_ms: Number(c.dataset.computeMs), draw_ms: Number(c.dataset.drawMs), frames, worst_frame_ms: worst, failed: Number(c.dataset.failed) };
      }, i));
    }
    report.tradeoff = { runs, median_wall_ms: quantile(runs.map((r) => r.wall_ms), 0.5), worst_wall_ms: Math.max(...runs.map((r) => r.wall_ms)), median_compute_ms: quantile(runs.map((r) => r.compute_ms), 0.5), worst_frame_ms: Math.max(...runs.map((r) => r.worst_frame_ms)) };
    report.tradeoff.median_draw_ms = quantile(runs.map((r) => r.draw_ms), 0.5);
    console.log(`trade-off map after a change: median ${report.tradeoff.median_wall_ms.toFixed(0)} ms to complete (worst ${report.tradeoff.worst_wall_ms.toFixed(0)} ms), compute ${report.tradeoff.median_compute_ms.toFixed(0)} ms over ${runs[0].frames} frames, full map drawn in ${report.tradeoff.median_draw_ms.toFixed(1)} ms, longest frame ${report.tradeoff.worst_frame_ms.toFixed(1)} ms`);
    if (report.tradeoff.worst_wall_ms > 1000) fail(`trade-off map: ${report.tradeoff.worst_wall_ms} ms to complete > 1 s`);
    await page.click('.view-tabs [data-view=time]');
  }
  // Tune PID on the paper's case: the time until the tuned gains are loaded, and the longest frame
  // meanwhile (the tuner runs a few evaluations per frame, time-boxed; the update that loads the gains
  // is then staged, and `data-tick-max-ms` covers its frames too).
  {
    const runs = [];
    for (let i = 0; i < 3; i++) {
      await page.goto(base + '#v=1', { waitUntil: 'load' });
      await page.reload({ waitUntil: 'load' });
      await page.waitForFunction(() => document.querySelector('#status')?.dataset.warm === '1', null, { timeout: 20000 });
      runs.push(await tuneOnce(page));
    }
    report.tune_pid = { runs, median_wall_ms: quantile(runs.map((r) => r.wall_ms), 0.5), worst_wall_ms: Math.max(...runs.map((r) => r.wall_ms)), worst_frame_ms: Math.max(...runs.map((r) => r.worst_frame_ms)), worst_tick_ms: Math.max(...runs.map((r) => r.tick_max_ms)), worst_after_ms: Math.max(...runs.map((r) => r.update_compute_ms + r.update_draw_ms)) };
    console.log(`Tune PID (paper's case): median ${report.tune_pid.median_wall_ms.toFixed(0)} ms to the tuned gains (worst ${report.tune_pid.worst_wall_ms.toFixed(0)} ms) over ${runs[0].frames} frames; the longest frame of work (the tuner's, then the tuned gains' update, staged a stage, a chart or the figures per frame) ${report.tune_pid.worst_tick_ms.toFixed(1)} ms (the page's longest frame interval ${report.tune_pid.worst_frame_ms.toFixed(1)} ms), the tuned gains' update ${report.tune_pid.worst_after_ms.toFixed(1)} ms; Kp ${runs[0].kp_before} -> ${runs[0].kp_after}; the frames from the last tuning slice to the update's end: ${runs.map((r) => '[' + r.follow_up_ms + ']').join(' ')} ms`);
    if (!runs.every((r) => r.finished)) fail(`Tune PID: did not finish (${JSON.stringify(runs)})`);
    if (report.tune_pid.worst_wall_ms > 3000) fail(`Tune PID: ${report.tune_pid.worst_wall_ms} ms > 3 s budget`);
    if (report.tune_pid.worst_tick_ms > 16) fail(`Tune PID: a frame of ${report.tune_pid.worst_tick_ms} ms of work (tuning or the tuned update) > 16 ms budget`);
  }
  // A long run (60 s at 0.1 ms: 600 001 samples per signal) must not freeze the page: it is computed a
  // stage per frame and drawn a chart per frame, and shows its progress.
  await page.goto(base + '#v=1&duration=60&dt=0.0001', { waitUntil: 'load' });
  await page.reload({ waitUntil: 'load' });
  await page.waitForFunction(() => document.querySelector('#status')?.dataset.warm === '1', null, { timeout: 60000 });
  const long = [];
  for (let i = 0; i < 5; i++) {
    long.push(await page.evaluate(async (i) => {
      const s = document.querySelector('input[name="road.height"][data-role=slider]');
      const st = document.querySelector('#status');
      const before = Number(st.dataset.updates);
      s.value = String(0.05 + 0.005 * i);
      s.dispatchEvent(new Event('input', { bubbles: true }));
      const t0 = performance.now();
      let last = t0, worst = 0, progress = false, frames = 0;
      while (Number(st.dataset.updates) === before && frames < 600) {
        await new Promise((r) => requestAnimationFrame(r));
        const now = performance.now();
        worst = Math.max(worst, now - last);
        last = now;
        frames++;
        if (st.dataset.progress !== undefined || st.textContent.startsWith('computing') || st.textContent.startsWith('drawing')) progress = true;
      }
      return { wall_ms: performance.now() - t0, worst_frame_ms: worst, frames, progress };
    }, i));
  }
  const worstFrame = Math.max(...long.map((r) => r.worst_frame_ms));
  report.long_run = { runs: long, worst_frame_ms: worstFrame, median_wall_ms: quantile(long.map((r) => r.wall_ms), 0.5) };
  console.log(`long run (60 s at 0.1 ms): median wall ${report.long_run.median_wall_ms.toFixed(0)} ms over ${long[0].frames}+ frames, worst frame ${worstFrame.toFixed(0)} ms, progress shown: ${long.every((r) => r.progress)}`);
  if (!long.every((r) => r.progress) && worstFrame > 100) fail(`long run: a frame of ${worstFrame} ms without progress shown`);
  errors.forEach((e) => fail(`measure: console error: ${e}`));
  await context.close();
}

// ---- Classroom: accessibility, controls, lessons, projector mode, offline (tests/page/classroom.mjs).
await classroomChecks({ browser, base, fail, shots, report, openAt: openPage, layoutCheck });

await browser.close();
server.close();

if (jsonOut) fs.writeFileSync(jsonOut, JSON.stringify(report, null, 2));
if (failures.length) { console.error(`page check: ${failures.length} failed`); process.exit(1); }
console.log('page check: ok');
