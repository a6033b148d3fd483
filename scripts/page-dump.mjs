// Dumps what a built page shows, so that two builds can be compared byte for byte (a refactor must
// change nothing a user sees):
//
//   node scripts/page-dump.mjs DIST OUT.json [FRAGMENT ...]
//
// For the default page and each permalink FRAGMENT (without '#'), and in every view (tab), it writes
// the page's markup (the timings in #status, its data-*-ms attributes and its "… ms" text, replaced,
// since they are measurements) and every
// canvas's pixels (as a data URL), at 1280×800 with devicePixelRatio 1. Then: diff the two OUT files.
import { createRequire } from 'node:module';
import fs from 'node:fs';
import path from 'node:path';
import { serve } from '../tests/page/serve.mjs';

const require = createRequire(path.resolve('tests/page/package.json'));
const { chromium } = require('playwright-core');

const [distArg, outArg, ...fragments] = process.argv.slice(2);
if (!distArg || !outArg) {
  console.error('usage: node scripts/page-dump.mjs DIST OUT.json [FRAGMENT ...]');
  process.exit(2);
}
const dist = path.resolve(distArg);
const { server, base } = await serve(dist);
const browser = await chromium.launch({
  executablePath: process.env.CHROMIUM || '/usr/bin/chromium',
  args: ['--no-sandbox', '--disable-gpu', '--disable-dev-shm-usage', '--no-first-run'],
});
const out = {};
try {
  for (const frag of ['', ...fragments]) {
    const ctx = await browser.newContext({ viewport: { width: 1280, height: 800 }, deviceScaleFactor: 1 });
    const page = await ctx.newPage();
    await page.goto(base + (frag ? '#' + frag : ''));
    await page.waitForFunction(() => Number(document.querySelector('#status')?.dataset.updates || 0) >= 1, null, { timeout: 30000 });
    const views = await page.$$eval('.view-tabs [data-view]', (ts) => ts.map((t) => t.dataset.view));
    for (const v of views) {
      const n0 = await page.$eval('#status', (s) => Number(s.dataset.draws || s.dataset.updates));
      await page.click(`.view-tabs [data-view="${v}"]`);
      // Let long views (the robustness sweep) finish: wait until nothing changes for a while.
      let last = '';
      for (let i = 0; i < 40; i++) {
        await page.waitForTimeout(250);
        const now = await page.evaluate(() => document.body.innerHTML.replace(/ data-[a-z-]*ms="[^"]*"/g, '').replace(/[0-9.]+ ms/g, 'N ms'));
        if (now === last) break;
        last = now;
      }
      void n0;
      out[`${frag || 'default'} / ${v}`] = await page.evaluate(() => {
        const html = document.body.innerHTML.replace(/ data-[a-z-]*ms="[^"]*"/g, '').replace(/[0-9.]+ ms/g, 'N ms');
        const canvases = {};
        for (const c of document.querySelectorAll('canvas')) {
          if (c.width && c.height && c.offsetParent !== null) canvases[c.id] = c.toDataURL();
        }
        return { html, canvases };
      });
    }
    await ctx.close();
  }
} finally {
  await browser.close();
  server.close();
}
fs.writeFileSync(outArg, JSON.stringify(out, null, 1));
console.error(`page-dump: ${Object.keys(out).length} page states written to ${outArg}`);
