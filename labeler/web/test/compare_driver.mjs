// Drives the comparison page (DRLHP with a person: labeler/compare_server.h) in Debian's
// Chromium the way a person would: waits for both frames of a pair, answers it (the buttons,
// and the keyboard for left), and goes on to the next; with a second tab open on the same
// page, answers a pair there that the first tab answered already, and expects it refused and
// that tab moved on. Run by tests/compare_page_test.cc, which serves the page from a real
// server and checks what its answer sink received.
//
//   node compare_driver.mjs --url URL --choices left,right,equal,skip,... --screenshot PNG \
//     --out RESULT.json
//
// The first tab answers pair k with choices[k] (the pairs in order). RESULT.json: the answers
// given ({index, choice, first, second}), the second tab's refusal message. Any failed
// expectation exits 1 with the reason.
import { writeFileSync } from 'node:fs';

import { driverArgs, launchChromium } from '../tools/browser_driver.mjs';

const args = driverArgs(
  'compare_driver',
  {
    url: { type: 'string' },
    choices: { type: 'string' },
    screenshot: { type: 'string' },
    out: { type: 'string' },
  },
  ['url', 'choices', 'screenshot', 'out'],
);
const choices = args.choices.split(',');

function expect(condition, what) {
  if (!condition) throw new Error(`expected ${what}`);
}

const browser = await launchChromium(args.chromium);
let failure = null;
const errors = [];
let page = null;
try {
  const context = await browser.newContext({ viewport: { width: 1100, height: 700 } });
  page = await context.newPage();
  page.on('pageerror', (e) => errors.push(e.message));
  await page.goto(args.url);
  // the second tab: the same person's browser (its cookie), the same pairs
  const other = await context.newPage();
  other.on('pageerror', (e) => errors.push(e.message));
  await other.goto(args.url.replace(/\?.*$/, ''));
  const ready = (p) =>
    p.waitForFunction(
      () => {
        const c = window.clrvis?.compare;
        if (!c?.ready || c.busy) return false;
        const imgs = [document.getElementById('left-image'), document.getElementById('right-image')];
        return imgs.every((img) => img.complete && img.naturalWidth > 0);
      },
      null,
      { timeout: 30000 },
    );
  await ready(other);
  const answers = [];
  let refusal = '';
  for (let k = 0; k < choices.length; ++k) {
    await ready(page);
    const shown = await page.evaluate(() => {
      const { compare } = window.clrvis;
      const p = compare.pairs[compare.at];
      return {
        index: p.index,
        first: p.first,
        second: p.second,
        left: document.getElementById('left-image').dataset.stateId,
        right: document.getElementById('right-image').dataset.stateId,
        round: document.getElementById('round').textContent,
      };
    });
    expect(shown.index === k, `pair ${k} shown, not ${shown.index}`);
    expect(shown.left === shown.first && shown.right === shown.second, 'the pair\'s frames, in order');
    expect(shown.round.includes(`pair ${k + 1} of`), `"pair ${k + 1} of" in "${shown.round}"`);
    if (k === choices.length - 1) {
      // what the person sees: two frames, the four answers; the ranking page's tools hidden
      const layout = await page.evaluate(() => ({
        map: getComputedStyle(document.getElementById('main')).display,
        tools: getComputedStyle(document.querySelector('.tools')).display,
        pair: document.getElementById('pair').getBoundingClientRect().width,
      }));
      expect(layout.map === 'none' && layout.tools === 'none', `the map hidden, got ${JSON.stringify(layout)}`);
      expect(layout.pair > 400, `both frames side by side, got ${JSON.stringify(layout)}`);
      await page.screenshot({ path: args.screenshot });
    }
    if (choices[k] === 'left') {
      await page.keyboard.press('ArrowLeft');
    } else {
      await page.click(`#choose-${choices[k]}`);
    }
    await page.waitForFunction(
      (i) => window.clrvis.compare.pairs[i].answered === true, k, { timeout: 15000 });
    answers.push({ index: k, choice: choices[k], first: shown.first, second: shown.second });
    if (k === 0) {
      // the second tab still shows pair 0: its answer is refused and it moves on
      await other.click('#choose-right');
      await other.waitForFunction(
        () => /Not taken/.test(document.getElementById('compare-message').textContent),
        null, { timeout: 15000 });
      refusal = await other.textContent('#compare-message');
      await ready(other);
      const at = await other.evaluate(() => window.clrvis.compare.pairs[window.clrvis.compare.at].index);
      expect(at === 1, `the second tab on pair 1 after the refusal, not ${at}`);
    }
  }
  const html = await page.content();
  expect(!/reward\s*[:=]\s*-?\d/i.test(html), 'no reward value on the page');
  expect(errors.length === 0, `no page errors, got ${errors.join('; ')}`);
  writeFileSync(args.out, JSON.stringify({ answers, refusal }, null, 1));
  console.log(`compare_driver: answered ${answers.length} pairs; the second tab: "${refusal}"`);
} catch (e) {
  failure = e;
  if (page) {
    const seen = await page.evaluate(() => ({
      round: document.getElementById('round')?.textContent,
      message: document.getElementById('compare-message')?.textContent,
    })).catch(() => ({}));
    console.error(`compare_driver: the page shows ${JSON.stringify(seen)}`);
    await page.screenshot({ path: args.screenshot }).catch(() => {});
  }
  for (const e of errors) console.error(`compare_driver: page error: ${e}`);
} finally {
  await browser.close();
}
if (failure) {
  console.error(`compare_driver: ${failure.message}`);
  process.exit(1);
}
