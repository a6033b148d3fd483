// axe-core 4 (npm) audit of a loaded Sprung page: injects axe into the page and runs it in each view
// and in the lessons panel. Used by classroom.mjs (the page check) and, standalone, to audit any build:
//   node tests/page/axe.mjs --dist DIR     (serves DIR under /sprung/ and prints the violations)
import fs from 'node:fs';
import path from 'node:path';
import { createRequire } from 'node:module';

const require = createRequire(import.meta.url);
const axeSource = fs.readFileSync(require.resolve('axe-core/axe.min.js'), 'utf8');

// Violations of the current state of `page`: [{ id, impact, nodes, targets }].
export async function axeViolations(page) {
  const loaded = await page.evaluate(() => typeof window.axe !== 'undefined');
  if (!loaded) await page.evaluate(axeSource);
  return page.evaluate(async (all) => {
    const r = await window.axe.run(document, { resultTypes: ['violations'] });
    return r.violations.map((v) => ({ id: v.id, impact: v.impact, nodes: v.nodes.length, targets: v.nodes.slice(0, all ? 100 : 4).map((n) => n.target.join(' ')) }));
  }, Boolean(process.env.AXE_ALL));
}

// Every view (clicking each tab) and, if the page has one, the lessons panel with an answer open.
export async function auditViews(page) {
  const out = {};
  const views = await page.evaluate(() => [...document.querySelectorAll('.view-tabs [data-view]')].map((t) => t.dataset.view));
  for (const v of views) {
    await page.click(`.view-tabs [data-view=${v}]`);
    await page.waitForTimeout(400);
    out[v] = await axeViolations(page);
  }
  await page.click('.view-tabs [data-view=time]');
  if (await page.$('#lessons-toggle')) {
    await page.click('#lessons-toggle');
    await page.waitForFunction(() => document.querySelectorAll('.lesson').length >= 6, null, { timeout: 20000 });
    await page.click('[data-lesson-answer="0"]');
    await page.waitForTimeout(200);
    out.lessons = await axeViolations(page);
    await page.click('[data-lesson-answer="0"]');
    await page.click('#lessons-toggle');
  }
  return out;
}

// Counts of serious and critical violations (rules and nodes) over an audit.
export function severe(audit) {
  let rules = 0, nodes = 0;
  for (const list of Object.values(audit)) for (const v of list) if (v.impact === 'serious' || v.impact === 'critical') { rules++; nodes += v.nodes; }
  return { rules, nodes };
}

if (import.meta.url === `file://${process.argv[1]}`) {
  const { chromium } = await import('playwright-core');
  const { serve } = await import('./serve.mjs');
  const args = process.argv.slice(2);
  const dist = path.resolve(args[args.indexOf('--dist') + 1]);
  const { server, base } = await serve(dist);
  const browser = await chromium.launch({ executablePath: process.env.CHROMIUM || '/usr/bin/chromium', args: ['--no-sandbox', '--disable-gpu', '--disable-dev-shm-usage', '--disable-background-networking', '--disable-component-update', '--disable-sync', '--no-first-run', '--disable-quic'] });
  const page = await (await browser.newContext({ viewport: { width: 1280, height: 800 } })).newPage();
  await page.goto(base, { waitUntil: 'load' });
  await page.waitForFunction(() => Number(document.querySelector('#status')?.dataset.updates || 0) >= 1, null, { timeout: 30000 });
  const audit = await auditViews(page);
  console.log(JSON.stringify(audit, null, 1));
  console.log('serious+critical:', JSON.stringify(severe(audit)));
  await browser.close();
  server.close();
}
