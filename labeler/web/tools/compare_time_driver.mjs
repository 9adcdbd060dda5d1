// A scripted person on the comparison page (DRLHP with a person; Debian's Chromium via
// playwright-core): for each pair it looks at both frames and clicks the answer its plan gives
// (the noise-free teacher's: the state of higher oracle reward is better), and records what it
// did for the human-time model (labeler/human_time_model.h, ModelComparisonTime): a look per
// frame, and each click with the pointer's travel to the button.
//
//   node compare_time_driver.mjs --url URL --plan PLAN.json --out RESULT.json [--screenshot PNG]
//
// PLAN.json (written by `clrvis human-time --compare`): {"choices": ["left", ...]} per pair in
// order. RESULT.json: {"operations": [...], "answered": n}. A failure exits 1 with the reason.
import { readFileSync, writeFileSync } from 'node:fs';

import { driverArgs, launchChromium } from './browser_driver.mjs';

const args = driverArgs(
  'compare_time_driver',
  {
    url: { type: 'string' },
    plan: { type: 'string' },
    out: { type: 'string' },
    screenshot: { type: 'string' },
  },
  ['url', 'plan', 'out'],
);
const { choices } = JSON.parse(readFileSync(args.plan, 'utf8'));
if (!Array.isArray(choices) || choices.some((c) => !['left', 'right', 'equal', 'skip'].includes(c))) {
  console.error('compare_time_driver: the plan\'s choices must be left, right, equal or skip');
  process.exit(2);
}

const browser = await launchChromium(args.chromium);
const operations = [];
let failure = null;
let page = null;
try {
  page = await browser.newPage({ viewport: { width: 1100, height: 700 } });
  await page.goto(args.url);
  let pointer = [550, 350];  // where the pointer rests when the page opens
  for (let k = 0; k < choices.length; ++k) {
    await page.waitForFunction(
      (i) => {
        const c = window.clrvis?.compare;
        if (!c?.ready || c.busy || c.at < 0 || c.pairs[c.at].index !== i) return false;
        const imgs = [document.getElementById('left-image'), document.getElementById('right-image')];
        return imgs.every((img) => img.complete && img.naturalWidth > 0);
      },
      k,
      { timeout: 30000 },
    );
    operations.push({ op: 'look' }, { op: 'look' });  // both frames, judged
    const box = await page.locator(`#choose-${choices[k]}`).boundingBox();
    const to = [box.x + box.width / 2, box.y + box.height / 2];
    await page.mouse.move(...to, { steps: 4 });
    operations.push({ op: 'click', distance: Math.hypot(to[0] - pointer[0], to[1] - pointer[1]) });
    pointer = to;
    await page.mouse.click(...to);
    await page.waitForFunction((i) => window.clrvis.compare.pairs[i].answered === true, k,
      { timeout: 15000 });
    if (k === 0 && args.screenshot) await page.screenshot({ path: args.screenshot });
  }
  writeFileSync(args.out, JSON.stringify({ operations, answered: choices.length }, null, 1));
  console.log(`compare_time_driver: ${choices.length} pairs answered`);
} catch (e) {
  failure = e;
  if (page && args.screenshot) await page.screenshot({ path: args.screenshot }).catch(() => {});
} finally {
  await browser.close();
}
if (failure) {
  console.error(`compare_time_driver: ${failure.message}`);
  process.exit(1);
}
