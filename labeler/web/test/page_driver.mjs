// Drives the labeling page in Debian's Chromium (playwright-core) the way a person would:
// hovers a point and waits for its image, lasso-selects groups of points into clusters, takes
// part of one out again in remove mode, undoes that, types an order, drags a cluster to the
// top, and submits. Run by tests/labeler_page_test.cc, which serves the page from a real
// labeler node and checks the ClusterRanking that arrives over DDS.
//
//   node page_driver.mjs --url URL --groups GROUPS.json --screenshot PNG --out RESULT.json
//
// GROUPS.json: {"groups": [[id, ...], ...]} - state ids (strings) that lie together on the map;
// the driver lassos groups[0], groups[1], groups[2] as clusters 1, 2, 3. RESULT.json: the
// clusters the page submitted, lowest reward first, and the page's answer. Any failed
// expectation exits 1 with the reason.
import { readFileSync, writeFileSync } from 'node:fs';

import { driverArgs, launchChromium } from '../tools/browser_driver.mjs';

const args = driverArgs(
  'page_driver',
  {
    url: { type: 'string' },
    groups: { type: 'string' },
    screenshot: { type: 'string' },
    out: { type: 'string' },
  },
  ['url', 'groups', 'screenshot', 'out'],
);
const groups = JSON.parse(readFileSync(args.groups, 'utf8')).groups;

function expect(condition, what) {
  if (!condition) throw new Error(`expected ${what}`);
}

const browser = await launchChromium(args.chromium, { webgl: true });
let failure = null;
const errors = [];
const consoleLines = [];
let page = null;
try {
  page = await browser.newPage({ viewport: { width: 1280, height: 800 } });
  page.on('pageerror', (e) => errors.push(e.message));
  page.on('console', (m) => consoleLines.push(`${m.type()}: ${m.text()}`));
  await page.goto(args.url);
  await page.waitForFunction(() => window.clrvis?.ready === true, null, { timeout: 30000 });

  // screen position (page pixels) of each state id, from the scatterplot's own camera
  const positions = await page.evaluate(() => {
    const { map, scatterplot } = window.clrvis;
    const rect = document.getElementById('map').getBoundingClientRect();
    const out = {};
    map.ids.forEach((id, i) => {
      const [x, y] = scatterplot.getScreenPosition(i);
      out[id] = [rect.left + x, rect.top + y];
    });
    return out;
  });
  const clusterSizes = () =>
    page.evaluate(() => window.clrvis.board.clusters.map((c) => c.members.size));

  // hover: the state's rendered image appears beside the map
  const hoverId = groups[0][0];
  await page.mouse.move(...positions[hoverId]);
  await page.waitForFunction(
    (id) => {
      const img = document.getElementById('preview-image');
      return img.dataset.stateId === id && img.complete && img.naturalWidth > 0;
    },
    hoverId,
    { timeout: 10000 },
  );
  expect((await page.textContent('#preview-caption')).includes(hoverId), 'the caption names the hovered state');

  // a lasso: Shift + drag along a polygon around the given points
  async function lasso(ids, { half = false } = {}) {
    const pts = ids.map((id) => positions[id]);
    const cx = pts.reduce((s, p) => s + p[0], 0) / pts.length;
    const cy = pts.reduce((s, p) => s + p[1], 0) / pts.length;
    const r = Math.max(...pts.map((p) => Math.hypot(p[0] - cx, p[1] - cy))) + 10;
    // a full circle, or the half-disc left of the centre
    const from = half ? Math.PI / 2 : 0;
    const span = half ? Math.PI : 2 * Math.PI;
    const path = [];
    for (let k = 0; k <= 32; ++k) {
      const a = from + (span * k) / 32;
      path.push([cx + r * Math.cos(a), cy + r * Math.sin(a)]);
    }
    if (half) path.push([cx - 1, cy + r], [cx - 1, cy - r]);
    await page.keyboard.down('Shift');
    await page.mouse.move(...path[0]);
    await page.mouse.down();
    for (const p of path.slice(1)) await page.mouse.move(p[0], p[1], { steps: 2 });
    await page.mouse.move(...path[0], { steps: 2 });
    await page.mouse.up();
    await page.keyboard.up('Shift');
  }
  const waitSizes = async (sizes, what) => {
    try {
      await page.waitForFunction(
        (want) => JSON.stringify(window.clrvis.board.clusters.map((c) => c.members.size)) === want,
        JSON.stringify(sizes),
        { timeout: 10000 },
      );
    } catch {
      throw new Error(`expected ${what}: cluster sizes ${JSON.stringify(sizes)}, the page has ` +
        JSON.stringify(await clusterSizes()));
    }
  };

  for (let g = 0; g < 3; ++g) {
    if (g > 0) await page.click('#new-cluster');
    await lasso(groups[g]);
    await waitSizes(groups.slice(0, g + 1).map((x) => x.length), `cluster ${g + 1} lassoed`);
  }
  // remove mode takes part of the active cluster out; undo puts it back
  await page.click('#mode-remove');
  await lasso(groups[2], { half: true });
  await page.waitForFunction(
    (n) => window.clrvis.board.cluster(3).members.size < n, groups[2].length, { timeout: 10000 });
  await page.click('#undo');
  await waitSizes(groups.slice(0, 3).map((x) => x.length), 'undo to restore cluster 3');
  await page.click('#mode-add');

  // every cluster lists its thumbnails, loaded
  await page.waitForFunction(
    () => [...document.querySelectorAll('#clusters li')].every((li) => {
      const imgs = [...li.querySelectorAll('.thumbs img')];
      return imgs.length > 0 && imgs.every((i) => i.complete && i.naturalWidth > 0);
    }),
    null,
    { timeout: 10000 },
  );

  // type the order (highest reward first) ...
  await page.fill('#order', '3 1 2');
  await page.press('#order', 'Enter');
  await page.waitForFunction(() => window.clrvis.board.typedOrder() === '3 1 2', null, { timeout: 5000 });
  // ... a bad one is refused with a reason and changes nothing ...
  await page.fill('#order', '3 3 1');
  await page.press('#order', 'Enter');
  expect((await page.textContent('#order-error')).includes('twice'), 'a reason for "3 3 1"');
  expect(await page.evaluate(() => window.clrvis.board.typedOrder()) === '3 1 2', 'the order unchanged');
  // ... and drag cluster 2 to the top
  await page.dragAndDrop('#clusters li[data-label="2"]', '#clusters li[data-label="3"]');
  await page.waitForFunction(() => window.clrvis.board.typedOrder() === '2 3 1', null, { timeout: 5000 });
  expect((await page.inputValue('#order')) === '2 3 1', 'the order box to follow the drag');

  // zoom with the wheel, then "Reset view" shows the whole map again
  const view = () => page.evaluate(() => Array.from(window.clrvis.scatterplot.get('cameraView')));
  const home = await view();
  const box = await page.locator('#map').boundingBox();
  await page.mouse.move(box.x + box.width / 2, box.y + box.height / 2);
  await page.mouse.wheel(0, -500);
  await page.waitForFunction(
    (h) => window.clrvis.scatterplot.get('cameraView').some((v, k) => Math.abs(v - h[k]) > 1e-3),
    home, { timeout: 5000 });
  await page.click('#reset-view');
  await page.waitForFunction(
    (h) => window.clrvis.scatterplot.get('cameraView').every((v, k) => Math.abs(v - h[k]) < 1e-6),
    home, { timeout: 5000 });

  const timer = await page.textContent('#timer');
  expect(/^\d+:\d\d$/.test(timer), `a running timer, not "${timer}"`);
  const html = await page.content();
  expect(!/reward\s*[:=]\s*-?\d/i.test(html), 'no reward value on the page');
  await page.screenshot({ path: args.screenshot });

  const expected = await page.evaluate(() => {
    const { board, map } = window.clrvis;
    return board.payload(map.ids, map.round, 0).clusters;
  });
  await page.click('#submit');
  await page.waitForFunction(() => /submitted/.test(document.getElementById('message').textContent),
    null, { timeout: 15000 });
  const message = await page.textContent('#message');
  expect(errors.length === 0, `no page errors, got ${errors.join('; ')}`);
  writeFileSync(args.out, JSON.stringify({ clusters: expected, message }, null, 1));
  console.log(`page_driver: submitted ${expected.length} clusters; "${message}"`);
} catch (e) {
  failure = e;
  if (page) {
    // what the person would have seen, for the failure report
    const seen = await page.evaluate(() => ({
      round: document.getElementById('round')?.textContent,
      message: document.getElementById('message')?.textContent,
    })).catch(() => ({}));
    console.error(`page_driver: the page shows ${JSON.stringify(seen)}`);
    await page.screenshot({ path: args.screenshot }).catch(() => {});
  }
  for (const e of errors) console.error(`page_driver: page error: ${e}`);
  for (const l of consoleLines.slice(-20)) console.error(`page_driver: console ${l}`);
} finally {
  await browser.close();
}
if (failure) {
  console.error(`page_driver: ${failure.message}`);
  process.exit(1);
}
