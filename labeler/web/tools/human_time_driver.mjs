// A scripted person in the real labeling page (Debian's Chromium via playwright-core): given a
// ranking to give (the simulated human's clusters of a real map), it surveys the map by
// hovering one state of every cluster, then for each cluster to rank hovers a few of its
// states, lassoes it (lasso_plan.mjs: the strokes a careful person would draw, with remove
// strokes for strangers they enclose), types the order and submits. It records every operation
// it performed, with the geometry the human-time model needs (labeler/human_time_model.h):
// pointer travel, lasso path lengths and steering indices, clicks, typed keys.
//
//   node human_time_driver.mjs --url URL --plan PLAN.json --out RESULT.json [--screenshot PNG]
//
// PLAN.json (written by `clrvis human-time`): {"clusters": [[id, ...], ...] lowest reward first,
// "survey": [id, ...], "inspect": [[id, ...], ...] per cluster}. RESULT.json: {"operations":
// [...], "clusters": what the page submitted (lowest first), "selection": per cluster the
// planned states missing from the page's cluster and the extra ones, "message"}. A failure
// exits 1 with the reason.
import { readFileSync, writeFileSync } from 'node:fs';

import { driverArgs, launchChromium } from './browser_driver.mjs';
import { nearestGrid, planClusters, steering } from './lasso_plan.mjs';

const args = driverArgs(
  'human_time_driver',
  {
    url: { type: 'string' },
    plan: { type: 'string' },
    out: { type: 'string' },
    screenshot: { type: 'string' },
  },
  ['url', 'plan', 'out'],
);
const plan = JSON.parse(readFileSync(args.plan, 'utf8'));
// the lasso extends at most every 10 ms (regl-scatterplot's lassoMinDelay): pace the strokes
const STROKE_PACE_MS = Number(process.env.PACE ?? 12);

const browser = await launchChromium(args.chromium, { webgl: true });
const operations = [];
const began = performance.now();
let failure = null;
const errors = [];
let page = null;
try {
  page = await browser.newPage({ viewport: { width: 1280, height: 800 } });
  page.on('pageerror', (e) => errors.push(e.message));
  await page.goto(args.url);
  await page.waitForFunction(() => window.clrvis?.ready === true, null, { timeout: 30000 });
  const { ids, xs, ys, rect } = await page.evaluate(() => {
    const { map, scatterplot } = window.clrvis;
    const r = document.getElementById('map').getBoundingClientRect();
    const out = { ids: map.ids, xs: [], ys: [], rect: { left: r.left, top: r.top, width: r.width, height: r.height } };
    map.ids.forEach((id, i) => {
      const [x, y] = scatterplot.getScreenPosition(i);
      out.xs.push(r.left + x);
      out.ys.push(r.top + y);
    });
    return out;
  });
  const indexOf = new Map(ids.map((id, i) => [id, i]));
  const pointOf = (id) => {
    const i = indexOf.get(id);
    if (i === undefined) throw new Error(`the plan names state ${id}, which is not on the map`);
    return [xs[i], ys[i]];
  };
  let cursor = [rect.left + rect.width / 2, rect.top + rect.height / 2];
  await page.mouse.move(...cursor);
  const travel = (to) => {
    const d = Math.hypot(to[0] - cursor[0], to[1] - cursor[1]);
    cursor = to;
    return d;
  };

  async function hover(id) {
    const t0 = performance.now();
    const to = pointOf(id);
    const distance = travel(to);
    await page.mouse.move(...to, { steps: 4 });
    // the page shows the nearest point's image (a point hidden under another shows that one's)
    const loaded = (want) => {
      const img = document.getElementById('preview-image');
      const ok = img.complete && img.naturalWidth > 0 && (want === null || img.dataset.stateId === want);
      return ok ? img.dataset.stateId : false;
    };
    const shown = await page.waitForFunction(loaded, id, { timeout: 2000 })
      .catch(() => page.waitForFunction(loaded, null, { timeout: 10000 }))
      .then((h) => h.jsonValue());
    operations.push({ op: 'hover', id, shown, distance, ms: performance.now() - t0 });
  }
  async function click(selector) {
    const box = await page.locator(selector).boundingBox();
    const to = [box.x + box.width / 2, box.y + box.height / 2];
    const distance = travel(to);
    await page.click(selector);
    operations.push({ op: 'click', target: selector, distance, width: Math.min(box.width, box.height) });
  }
  async function stroke(mode, path) {
    const t0 = performance.now();
    const distance = travel(path[0]);
    const { length, id } = steering(grid, path);
    await page.keyboard.down('Shift');
    await page.mouse.move(...path[0], { steps: 2 });
    await page.mouse.down();
    for (const p of [...path.slice(1), path[0]]) {
      await page.mouse.move(p[0], p[1]);
      if (STROKE_PACE_MS > 0) await page.waitForTimeout(STROKE_PACE_MS);
    }
    const changes = await page.evaluate(() => window.clrvis.board.history.length);
    await page.mouse.up();
    await page.keyboard.up('Shift');
    // the page applies the lasso on release: wait for it (a stroke that changes nothing: 1 s)
    await page.waitForFunction((n) => window.clrvis.board.history.length > n, changes, { timeout: 1000 })
      .catch(() => {});
    operations.push({ op: 'stroke', mode, distance, length, steering_id: id, vertices: path.length,
      ms: performance.now() - t0 });
  }

  // survey: one state of every cluster of the map
  for (const id of plan.survey) await hover(id);

  const grid = nearestGrid(xs, ys, rect);
  const clusters = plan.clusters.map((members) => members.map((id) => indexOf.get(id)));
  if (clusters.some((c) => c.some((i) => i === undefined))) throw new Error('the plan names states not on the map');
  const { order, strokes } = planClusters(grid, clusters);
  let mode = 'add';
  for (const [position, c] of order.entries()) {
    if (position > 0) await click('#new-cluster');
    for (const id of plan.inspect[c] ?? []) await hover(id);
    for (const s of strokes[c]) {
      if (s.mode !== mode) {
        await click(s.mode === 'add' ? '#mode-add' : '#mode-remove');
        mode = s.mode;
      }
      await stroke(s.mode, s.path);
    }
    if (mode !== 'add') {
      await click('#mode-add');
      mode = 'add';
    }
  }

  // what the page holds against the plan: labels 1.. in lasso order
  const pageClusters = await page.evaluate(() =>
    window.clrvis.board.clusters.map((c) => ({ label: c.label, members: [...c.members] })));
  const selection = order.map((c, position) => {
    const got = new Set(pageClusters.find((p) => p.label === position + 1)?.members ?? []);
    const want = new Set(clusters[c]);
    return {
      cluster: c,
      missing: [...want].filter((i) => !got.has(i)).length,
      extra: [...got].filter((i) => !want.has(i)).length,
      size: want.size,
    };
  });

  // the order, highest reward first (the plan's clusters are lowest first)
  const labelOf = new Map(order.map((c, position) => [c, position + 1]));
  const typed = [...clusters.keys()].reverse().map((c) => labelOf.get(c)).join(' ');
  // the box already lists the clusters in creation order: select it all and type over it
  await click('#order');
  await page.keyboard.press('Control+A');
  await page.keyboard.type(typed);
  await page.keyboard.press('Enter');
  operations.push({ op: 'type', text: typed, keys: 2 + typed.length + 1 });
  await page.waitForFunction((t) => window.clrvis.board.typedOrder() === t, typed, { timeout: 5000 });
  if (args.screenshot) await page.screenshot({ path: args.screenshot });

  const submitted = await page.evaluate(() => {
    const { board, map } = window.clrvis;
    return board.payload(map.ids, map.round, 0).clusters;
  });
  await click('#submit');
  await page.waitForFunction(() => /submitted/.test(document.getElementById('message').textContent),
    null, { timeout: 15000 });
  if (errors.length) throw new Error(`page errors: ${errors.join('; ')}`);
  const message = await page.textContent('#message');
  writeFileSync(args.out, JSON.stringify({ operations, clusters: submitted, selection, message }));
  const wrong = selection.reduce((s, x) => s + x.missing + x.extra, 0);
  console.log(`human_time_driver: ${((performance.now() - began) / 1000).toFixed(1)} s, ${operations.length} operations, ${clusters.length} clusters, ` +
    `${wrong} states off the plan; "${message}"`);
} catch (e) {
  failure = e;
  for (const m of errors) console.error(`human_time_driver: page error: ${m}`);
  if (page && args.screenshot) await page.screenshot({ path: args.screenshot }).catch(() => {});
} finally {
  await browser.close();
}
if (failure) {
  console.error(`human_time_driver: ${failure.message}`);
  process.exit(1);
}
