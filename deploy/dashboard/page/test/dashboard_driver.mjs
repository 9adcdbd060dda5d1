// Opens the run's dashboard in Debian's Chromium (playwright-core) as a person would, with the
// link `clrvis run` printed, and reads back what it shows: waits until it has drawn a feedback
// round and a map, then waits for it to update by itself (no reload), and writes what the
// page shows to RESULT.json for tests/dashboard_page_test.cc to compare with the run's files.
//
//   node dashboard_driver.mjs --url URL --screenshot PNG --out RESULT.json
//
// RESULT.json: {rounds: [..env steps of each round shown..], curve_points, oracle_points,
// oracle_final, map_round, map_points, roles: [..], degraded, polls_seen, charts, errors}.
// Any failed expectation exits 1 with the reason.
import { writeFileSync } from 'node:fs';

import { driverArgs, launchChromium } from '../../../../labeler/web/tools/browser_driver.mjs';

const args = driverArgs(
  'dashboard_driver',
  {
    url: { type: 'string' },
    screenshot: { type: 'string' },
    out: { type: 'string' },
  },
  ['url', 'screenshot', 'out'],
);

function expect(condition, what) {
  if (!condition) throw new Error(`expected ${what}`);
}

const browser = await launchChromium(args.chromium);
const errors = [];
let failure = null;
let result = {};
try {
  const page = await browser.newPage({ viewport: { width: 1280, height: 1400 } });
  page.on('pageerror', (e) => errors.push(e.message));
  page.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
  await page.goto(args.url);
  // the token left the address bar: the cookie carries it from now on
  expect(!page.url().includes('token='), `the address without the token, not ${page.url()}`);
  await page.waitForFunction(() => {
    const s = window.clrvis?.state;
    return window.clrvis?.ready && s.rounds.env_steps.length >= 1 && s.map !== null &&
      window.clrvis.mapPoints > 0 && s.nodes.length >= 4;
  }, null, { timeout: 240000, polling: 500 });
  // it updates by itself: more polls without a reload
  const polls = await page.evaluate(() => window.clrvis.polls);
  await page.waitForFunction((p) => window.clrvis.polls >= p + 2, polls, { timeout: 30000 });
  await page.screenshot({ path: args.screenshot, fullPage: true });
  result = await page.evaluate(() => {
    const { state, charts, mapPoints, polls } = window.clrvis;
    const rows = [...document.querySelectorAll('#nodes tbody tr')];
    return {
      rounds: state.rounds.env_steps,
      returns: state.rounds.oracle_return,
      curve_points: state.curve.env_steps.length,
      oracle_points: state.oracle ? state.oracle.env_steps.length : 0,
      oracle_final: state.oracle ? state.oracle.final_return : null,
      map_round: state.map.round,
      map_points: mapPoints,
      map_states: state.map.x.length,
      learned_shown: state.map.learned_reward.filter((v) => v !== null).length,
      roles: rows.map((r) => r.dataset.role),
      hosts: rows.map((r) => r.children[2].textContent),
      charts: Object.keys(charts).length,
      chart_series: Object.values(charts).map((c) => c.data.length),
      polls_seen: polls,
      run_text: document.getElementById('run').textContent,
    };
  });
  // the colour switch redraws the same points
  await page.check('input[value=oracle_reward]');
  const oraclePoints = await page.evaluate(() => window.clrvis.mapPoints);
  expect(oraclePoints === result.map_points, `the same ${result.map_points} points by oracle reward`);
  expect(result.charts === 3, `three charts, not ${result.charts}`);
} catch (e) {
  failure = e;
}
await browser.close();
result.errors = errors;
writeFileSync(args.out, JSON.stringify(result, null, 1));
if (failure) {
  console.error(`dashboard_driver: ${failure.message}`);
  process.exit(1);
}
if (errors.length > 0) {
  console.error(`dashboard_driver: page errors: ${errors.join('; ')}`);
  process.exit(1);
}
