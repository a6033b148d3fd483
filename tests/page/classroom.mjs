// The page check's classroom part (issue 14): accessibility (axe-core: no serious or critical
// violation in any view or in the lessons panel; chart text alternatives; the tablist's arrow keys;
// visible focus; reduced motion), readable controls (whole labels, log sliders ≥ 160 px at 1280×800,
// Shift+arrow), the lessons (set-up, live answers), projector mode at 1920×1080 (text ≥ 18 px, nothing
// overlaps), and offline use from the sub-path (a service worker; reload with the network off).
import path from 'node:path';
import { auditViews, severe } from './axe.mjs';

export async function classroomChecks({ browser, base, fail, shots, report, openAt, layoutCheck }) {
  const ready = (page) => page.waitForFunction(() => Number(document.querySelector('#status')?.dataset.updates || 0) >= 1, null, { timeout: 30000 });
  const updates = (page) => page.evaluate(() => Number(document.querySelector('#status').dataset.updates));
  const settle = (page, n0) => page.waitForFunction((n0) => Number(document.querySelector('#status').dataset.updates) > n0, n0, { timeout: 15000 });
  const out = {};

  // ---- Accessibility, controls, keyboard and lessons at 1280×800.
  {
    const { context, page, errors } = await openAt(1280, 800, base);
    const audit = await auditViews(page);
    const bad = severe(audit);
    out.axe = { serious_or_critical: bad, by_view: Object.fromEntries(Object.entries(audit).map(([k, v]) => [k, v.map((x) => `${x.id} (${x.impact}, ${x.nodes})`)])) };
    console.log(`classroom: axe-core serious/critical violations: ${bad.rules} rules, ${bad.nodes} nodes`);
    for (const [view, list] of Object.entries(audit)) for (const v of list) {
      if (v.impact === 'serious' || v.impact === 'critical') fail(`axe (${view}): ${v.id} (${v.impact}) on ${v.nodes} nodes, e.g. ${v.targets.join(', ')}`);
    }
    // Every chart: an image with a name and a generated summary.
    const alt = await page.evaluate(() => [...document.querySelectorAll('.charts canvas:not(.cursor)')].map((c) => {
      const d = document.getElementById(c.getAttribute('aria-describedby') || '');
      return { id: c.id, role: c.getAttribute('role'), name: c.getAttribute('aria-label') || '', summary: d ? d.textContent : '' };
    }));
    for (const a of alt) if (a.role !== 'img' || a.name.length < 5 || a.summary.length < 20) fail(`chart ${a.id} has no text alternative: ${JSON.stringify(a)}`);
    out.travel_summary = alt.find((a) => a.id === 'chart-travel')?.summary;
    console.log(`classroom: #chart-travel summary: ${out.travel_summary}`);
    // Whole labels and wide log sliders.
    const ctl = await page.evaluate(() => {
      const cut = [...document.querySelectorAll('.controls .ctl:not([hidden]) label')].filter((l) => l.scrollWidth > l.clientWidth + 1).map((l) => l.textContent);
      const widths = [...document.querySelectorAll('.controls .ctl:not([hidden]) input[data-scale=log]')].map((s) => s.getBoundingClientRect().width);
      return { cut, min: Math.min(...widths), n: widths.length };
    });
    out.log_slider_min_px = ctl.min;
    if (ctl.cut.length) fail(`labels cut off at 1280×800: ${ctl.cut.join(', ')}`);
    if (!(ctl.min >= 160)) fail(`a log slider is ${ctl.min} px wide at 1280×800 (at least 160)`);
    console.log(`classroom: ${ctl.n} log sliders, narrowest ${ctl.min.toFixed(0)} px; ${ctl.cut.length} labels cut`);
    // The tablist's arrow keys, and a visible focus ring.
    await page.focus('#tab-time');
    await page.keyboard.press('ArrowRight');
    const tab = await page.evaluate(() => ({ sel: document.querySelector('#tab-freq').getAttribute('aria-selected'), focus: document.activeElement.id, view: document.querySelector('.charts').dataset.view, ring: getComputedStyle(document.activeElement).outlineStyle }));
    if (tab.sel !== 'true' || tab.focus !== 'tab-freq' || tab.view !== 'freq') fail(`ArrowRight on the tabs: ${JSON.stringify(tab)}`);
    if (tab.ring === 'none') fail('the focused tab has no visible focus ring');
    await page.keyboard.press('Home');
    // Shift+arrow: a coarse step (a twentieth of the range) on a log slider.
    const slider = 'input[name="lqr.q.0"][data-role=slider]';
    const before = Number(await page.$eval(slider, (e) => e.value));
    await page.focus(slider);
    let n0 = await updates(page);
    await page.keyboard.press('Shift+ArrowLeft');
    await settle(page, n0);
    const after = await page.$eval(slider, (e) => ({ v: Number(e.value), min: Number(e.min), max: Number(e.max) }));
    const want = Math.round((after.max - after.min) / 20 / 0.01) * 0.01;
    if (Math.abs(before - after.v - want) > 1e-6) fail(`Shift+ArrowLeft moved lqr.q.0 by ${before - after.v}, expected ${want}`);
    await page.keyboard.press('Shift+ArrowRight');
    // Lessons: set up the mass lesson, show its answer, compare with the figures table, change the scenario.
    await page.click('#lessons-toggle');
    await page.waitForFunction(() => document.querySelectorAll('.lesson').length >= 6, null, { timeout: 20000 });
    const idx = await page.evaluate(() => [...document.querySelectorAll('.lesson h3')].findIndex((h) => /mass/i.test(h.textContent)));
    n0 = await updates(page);
    await page.click(`[data-lesson-setup="${idx}"]`);
    await settle(page, n0);
    if (!(await page.evaluate(() => location.hash.includes('sprung_mass_error=0.5')))) fail('the mass lesson did not set its fragment');
    await page.click(`[data-lesson-answer="${idx}"]`);
    const cell = (page) => page.evaluate((idx) => {
      const li = document.querySelector(`#lesson-answer-${idx} [data-figure="metrics.lqr.body_disp.peak"]`);
      const td = document.querySelector('#metrics td[data-suspension=lqr][data-output=body_disp][data-metric=peak]');
      return { answer: li && Number(li.dataset.value), table: td && Number(td.dataset.value) };
    }, idx);
    const c1 = await cell(page);
    if (!(c1.answer && Math.abs(c1.answer - c1.table) <= 1e-12 * Math.abs(c1.table))) fail(`lesson answer ≠ figures table: ${JSON.stringify(c1)}`);
    if (shots) await page.screenshot({ path: path.join(shots, 'lessons-1280x800.png') });
    out.lesson_answer = c1;
    // The answer is live: a new scenario changes it.
    await page.evaluate(() => { location.hash = 'v=1&sprung_mass_error=-0.2'; });
    await page.waitForFunction((idx) => {
      const li = document.querySelector(`#lesson-answer-${idx} [data-figure="metrics.lqr.body_disp.peak"]`);
      const td = document.querySelector('#metrics td[data-suspension=lqr][data-output=body_disp][data-metric=peak]');
      return li && td && li.dataset.value === td.dataset.value && location.hash.includes('-0.2');
    }, idx, { timeout: 15000 }).catch(() => fail('the lesson answer did not follow the new scenario'));
    const c2 = await cell(page);
    if (c2.answer === c1.answer) fail('the lesson answer did not change with the scenario');
    errors.forEach((e) => fail(`classroom: console error: ${e}`));
    await context.close();
  }

  // ---- Reduced motion: Play steps the animation instead of running it.
  {
    const context = await browser.newContext({ viewport: { width: 1280, height: 800 }, reducedMotion: 'reduce' });
    const page = await context.newPage();
    await page.goto(base, { waitUntil: 'load' });
    await ready(page);
    await page.click('.view-tabs [data-view=anim]');
    await page.click('#play');
    await page.waitForTimeout(300);
    const r = await page.evaluate(() => ({ pressed: document.querySelector('#play').getAttribute('aria-pressed'), t: document.querySelector('#anim-time').textContent }));
    if (r.pressed !== 'false' || !/0\.500/.test(r.t)) fail(`reduced motion: Play should step to 0.5 s without playing: ${JSON.stringify(r)}`);
    await context.close();
  }

  // ---- Projector mode at 1920×1080 (from the fragment; the toggle is checked too).
  {
    const { context, page, errors } = await openAt(1920, 1080, base + '#v=1&present=1');
    const p = await page.evaluate(() => {
      const px = (s) => [...document.querySelectorAll(s)].filter((e) => e.offsetParent !== null).map((e) => parseFloat(getComputedStyle(e).fontSize));
      const sizes = { table: px('#metrics td, #metrics th'), labels: px('.controls .ctl label'), boxes: px('.controls input[type=number], .controls select') };
      return { on: document.documentElement.classList.contains('present'), pressed: document.querySelector('#present-toggle').getAttribute('aria-pressed'), min: Object.fromEntries(Object.entries(sizes).map(([k, v]) => [k, Math.min(...v)])) };
    });
    out.projector = p;
    if (!p.on || p.pressed !== 'true') fail(`present=1 did not switch projector mode on: ${JSON.stringify(p)}`);
    for (const [k, v] of Object.entries(p.min)) if (!(v >= 18)) fail(`projector mode: ${k} text is ${v} px (at least 18)`);
    (await layoutCheck(page, 1920, 1080)).forEach((m) => fail(`projector 1920×1080: ${m}`));
    console.log(`classroom: projector mode text min ${JSON.stringify(p.min)} px`);
    if (shots) await page.screenshot({ path: path.join(shots, 'projector-1920x1080.png') });
    // The toggle switches it off, and the link follows.
    await page.click('#present-toggle');
    await page.waitForFunction(() => !document.documentElement.classList.contains('present') && !location.hash.includes('present=1'), null, { timeout: 5000 }).catch(() => fail('the projector toggle did not switch it off'));
    errors.forEach((e) => fail(`projector: console error: ${e}`));
    await context.close();
  }

  // ---- Offline: the service worker serves the page, the wasm and the lessons with the network off.
  {
    const { context, page, errors } = await openAt(1280, 800, base);
    const sw = await page.evaluate(async () => {
      const reg = await navigator.serviceWorker.ready;
      return { scope: reg.scope, active: !!reg.active };
    });
    out.service_worker = sw;
    if (!sw.active || !sw.scope.endsWith('/sprung/')) fail(`service worker: ${JSON.stringify(sw)}`);
    await context.setOffline(true);
    await page.reload({ waitUntil: 'load' });
    await ready(page).catch(() => fail('offline reload: the page did not compute'));
    await page.click('#lessons-toggle');
    const lessons = await page.waitForFunction(() => document.querySelectorAll('.lesson').length >= 6, null, { timeout: 15000 }).then(() => true).catch(() => false);
    if (!lessons) fail('offline reload: the lessons did not load');
    const blank = (await layoutCheck(page, 1280, 800)).filter((m) => m.includes('blank'));
    blank.forEach((m) => fail(`offline reload: ${m}`));
    console.log(`classroom: offline reload ok (service worker scope ${sw.scope})`);
    errors.filter((e) => !/net::ERR_INTERNET_DISCONNECTED/.test(e)).forEach((e) => fail(`offline: console error: ${e}`));
    await context.close();
  }
  report.classroom = out;
}
