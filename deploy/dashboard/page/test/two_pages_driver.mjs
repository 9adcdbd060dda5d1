// Opens a run's labeling page and its dashboard in two tabs of one Chromium context, as a
// person with both open would, and asks each one's API (from the tab, with the cookies the
// browser holds) after the other was opened: both servers are on 127.0.0.1, and browsers keep
// cookies apart by host, not by port. For tests/dashboard_page_test.cc.
//
//   node two_pages_driver.mjs --page URL --dashboard URL --out RESULT.json
//
// RESULT.json: {page, dashboard, page_again, dashboard_after, cookies: [names]}: the HTTP
// statuses of /api/map (the page's, waited for until the run has a map) and /api/state (the
// dashboard's). Exits 1 unless all four are 200.
import { writeFileSync } from 'node:fs';

import { driverArgs, launchChromium } from '../../../../labeler/web/tools/browser_driver.mjs';

const args = driverArgs(
  'two_pages_driver',
  {
    page: { type: 'string' },
    dashboard: { type: 'string' },
    out: { type: 'string' },
  },
  ['page', 'dashboard', 'out'],
);

const browser = await launchChromium(args.chromium);
const result = {};
let failure = null;
try {
  const context = await browser.newContext();
  const status = (tab, path) => tab.evaluate(async (p) => (await fetch(p)).status, path);
  const page = await context.newPage();
  await page.goto(args.page);       // its token becomes its cookie
  const dashboard = await context.newPage();
  await dashboard.goto(args.dashboard);  // and the dashboard's becomes another
  // the page's map comes with the run's first round: 404 until then, 403 if refused
  const deadline = Date.now() + 240000;
  for (;;) {
    result.page = await status(page, '/api/map');
    if (result.page !== 404 || Date.now() > deadline) break;
    await new Promise((r) => setTimeout(r, 500));
  }
  result.dashboard = await status(dashboard, '/api/state');
  // the other way round: the page opened again after the dashboard, then both asked again
  await page.goto(args.page);
  result.page_again = await status(page, '/api/map');
  result.dashboard_after = await status(dashboard, '/api/state');
  result.cookies = (await context.cookies()).map((c) => c.name).sort();
  for (const k of ['page', 'dashboard', 'page_again', 'dashboard_after']) {
    if (result[k] !== 200) throw new Error(`${k}: HTTP ${result[k]}, expected 200`);
  }
} catch (e) {
  failure = e;
  result.failure = String(e.message ?? e);
} finally {
  writeFileSync(args.out, JSON.stringify(result, null, 1));
  await browser.close();
}
if (failure) {
  console.error(`two_pages_driver: ${failure.message ?? failure}`);
  process.exit(1);
}
