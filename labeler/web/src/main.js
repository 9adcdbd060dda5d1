// The labeling page: asks the labeler what to show (GET /api/task): a map to rank or, for DRLHP
// with a person, pairs to compare (compare.js). To rank, it shows the round's t-SNE map
// (regl-scatterplot), the hovered state's image,
// the person's clusters (ClusterBoard) and their order, and submits the ranking with the time
// it took, measured from the map's first display. It only knows the labeler's API
// (labeler/human_server.h): GET /api/map, GET /api/image/ID, POST /api/ranking, authorised by
// the cookie the server set when the page was opened with its token (the token itself never
// reaches this script). The map has no rewards in it; neither has this page.
import createScatterplot from 'regl-scatterplot';

import { ClusterBoard, PALETTE, UNASSIGNED } from './clusters.js';
import { compare, startComparing } from './compare.js';

const $ = (id) => document.getElementById(id);
const THUMBNAILS = 5;

const page = {
  map: null,            // {round, ids, x, y}
  board: null,
  scatterplot: null,
  shownAt: 0,           // performance.now() when the map was first drawn
  mode: 'add',
  submitted: -1,        // the round last submitted
  hovered: -1,
  busy: false,
};
window.clrvis = page;  // for the browser test: read-only use

function setMessage(text, isError = false) {
  $('message').textContent = text;
  $('message').className = isError ? 'error' : '';
}

// --- the map ----------------------------------------------------------------------------------

// Scales the map into [-1, 1] on its longer axis, keeping its aspect ratio.
function normalise(xy) {
  const n = xy.length / 2;
  let [minX, maxX, minY, maxY] = [Infinity, -Infinity, Infinity, -Infinity];
  for (let i = 0; i < n; ++i) {
    minX = Math.min(minX, xy[2 * i]);
    maxX = Math.max(maxX, xy[2 * i]);
    minY = Math.min(minY, xy[2 * i + 1]);
    maxY = Math.max(maxY, xy[2 * i + 1]);
  }
  const half = Math.max(maxX - minX, maxY - minY, 1e-9) / 2 / 0.95;
  const cx = (minX + maxX) / 2;
  const cy = (minY + maxY) / 2;
  const x = new Float32Array(n);
  const y = new Float32Array(n);
  for (let i = 0; i < n; ++i) {
    x[i] = (xy[2 * i] - cx) / half;
    y[i] = (xy[2 * i + 1] - cy) / half;
  }
  return { x, y };
}

function createPlot() {
  const canvas = $('map');
  const { width, height } = canvas.getBoundingClientRect();
  const plot = createScatterplot({
    canvas,
    width,
    height,
    pointSize: 7,
    pointSizeSelected: 2,
    pointOutlineWidth: 2,
    colorBy: 'valueA',
    pointColor: [UNASSIGNED, ...PALETTE],
    pointColorHover: '#000000',
    lassoColor: '#333333',
    lassoMinDelay: 10,
    actionKeyMap: { lasso: 'shift' },
    deselectOnDblClick: false,
    deselectOnEscape: false,
  });
  plot.subscribe('select', ({ points }) => onLasso(points));
  plot.subscribe('pointOver', (index) => onHover(index));
  window.addEventListener('resize', () => {
    const r = canvas.getBoundingClientRect();
    plot.set({ width: r.width, height: r.height });
  });
  return plot;
}

// regl-scatterplot refuses a draw while one is running: keep at most one queued behind it
let drawing = null;
let drawAgain = false;
function redrawPoints() {
  if (drawing) {
    drawAgain = true;
    return drawing;
  }
  drawing = drawPoints().finally(() => {
    drawing = null;
    if (drawAgain) {
      drawAgain = false;
      redrawPoints();
    }
  });
  return drawing;
}

function drawPoints() {
  const { board, map } = page;
  const valueA = new Array(board.numPoints);
  for (let i = 0; i < board.numPoints; ++i) {
    const label = board.owner[i];
    valueA[i] = label < 0 ? 0 : ((label - 1) % PALETTE.length) + 1;
  }
  return page.scatterplot.draw(
    { x: map.x, y: map.y, valueA },
    { zDataType: 'categorical', preventFilterReset: true },
  );
}

// --- interaction ------------------------------------------------------------------------------

function onLasso(points) {
  if (!page.board || page.busy) return;
  page.scatterplot.deselect({ preventEvent: true });
  const changed = page.mode === 'add' ? page.board.add(points) : page.board.remove(points);
  if (changed > 0) refresh();
}

function onHover(index) {
  if (!page.map) return;
  page.hovered = index;
  const id = page.map.ids[index];
  $('preview-image').src = `/api/image/${id}`;
  $('preview-image').dataset.stateId = id;
  const label = page.board.owner[index];
  $('preview-caption').textContent = `state ${id}` + (label >= 0 ? ` · cluster ${label}` : '');
}

function setMode(mode) {
  page.mode = mode;
  $('mode-add').classList.toggle('on', mode === 'add');
  $('mode-remove').classList.toggle('on', mode === 'remove');
  $('mode-add').setAttribute('aria-checked', String(mode === 'add'));
  $('mode-remove').setAttribute('aria-checked', String(mode === 'remove'));
}

function thumbnailsOf(members) {
  const sorted = [...members].sort((a, b) => a - b);
  const step = Math.max(1, Math.floor(sorted.length / THUMBNAILS));
  const picks = [];
  for (let k = 0; k < sorted.length && picks.length < THUMBNAILS; k += step) picks.push(sorted[k]);
  return picks;
}

function clusterItem(c, position) {
  const { board, map } = page;
  const li = document.createElement('li');
  li.dataset.label = String(c.label);
  li.draggable = true;
  li.classList.toggle('active', c.label === board.active);
  li.style.borderLeft = `6px solid ${board.colorOf(c.label)}`;
  const row = document.createElement('div');
  row.className = 'row';
  const swatch = document.createElement('span');
  swatch.className = 'swatch';
  swatch.style.background = board.colorOf(c.label);
  const name = document.createElement('span');
  name.className = 'name';
  name.textContent = `Cluster ${c.label}`;
  const size = document.createElement('span');
  size.className = 'size';
  size.textContent = `${c.members.size} states`;
  const rank = document.createElement('span');
  rank.className = 'rank';
  rank.textContent = `rank ${position + 1}`;
  const remove = document.createElement('button');
  remove.className = 'delete';
  remove.title = `delete cluster ${c.label}`;
  remove.textContent = '×';
  remove.addEventListener('click', (e) => {
    e.stopPropagation();
    board.deleteCluster(c.label);
    refresh();
  });
  row.append(swatch, name, size, rank, remove);
  const thumbs = document.createElement('div');
  thumbs.className = 'thumbs';
  for (const i of thumbnailsOf(c.members)) {
    const img = document.createElement('img');
    img.src = `/api/image/${map.ids[i]}`;
    img.alt = `state ${map.ids[i]}`;
    img.draggable = false;
    thumbs.append(img);
  }
  li.append(row, thumbs);
  li.addEventListener('click', () => {
    board.activate(c.label);
    refresh();
  });
  li.addEventListener('dragstart', (e) => {
    e.dataTransfer.setData('text/plain', String(c.label));
    e.dataTransfer.effectAllowed = 'move';
  });
  li.addEventListener('dragover', (e) => {
    e.preventDefault();
    li.classList.add('drop-target');
  });
  li.addEventListener('dragleave', () => li.classList.remove('drop-target'));
  li.addEventListener('drop', (e) => {
    e.preventDefault();
    const dragged = Number(e.dataTransfer.getData('text/plain'));
    board.moveTo(dragged, position);
    refresh();
  });
  return li;
}

function refresh() {
  const { board } = page;
  const list = $('clusters');
  list.replaceChildren(...board.clusters.map((c, k) => clusterItem(c, k)));
  if (document.activeElement !== $('order')) $('order').value = board.typedOrder();
  $('order-error').textContent = '';
  const ranked = board.ranked().length;
  $('summary').textContent =
    ranked < 2
      ? `Select at least two clusters (${ranked} so far).`
      : `${ranked} clusters · ${board.impliedComparisons().toLocaleString('en')} implied comparisons`;
  $('undo').disabled = !board.canUndo;
  $('submit').disabled = ranked < 2 || page.busy;
  redrawPoints();
}

function elapsedSeconds() {
  return (performance.now() - page.shownAt) / 1000;
}

function showTimer() {
  if (!page.map || page.busy) return;
  const s = Math.floor(elapsedSeconds());
  $('timer').textContent = `${Math.floor(s / 60)}:${String(s % 60).padStart(2, '0')}`;
}

async function submit() {
  const { board, map } = page;
  if (board.ranked().length < 2 || page.busy) return;
  const body = board.payload(map.ids, map.round, elapsedSeconds());
  page.busy = true;
  $('submit').disabled = true;
  setMessage('Submitting…');
  let res;
  try {
    res = await fetch('/api/ranking', {
      method: 'POST',
      // the page's own header: a page of another site cannot send it here (CSRF)
      headers: { 'Content-Type': 'application/json', 'X-Requested-With': 'clrvis' },
      body: JSON.stringify(body),
    });
  } catch (e) {
    page.busy = false;
    refresh();
    return setMessage(`Could not reach the labeler (${e.message}); your clusters are kept.`, true);
  }
  const reply = await res.json().catch(() => ({}));
  if (!res.ok) {
    page.busy = false;
    refresh();
    return setMessage(`Not accepted: ${reply.error ?? res.status}`, true);
  }
  page.submitted = map.round;
  setMessage(
    `Round ${map.round} submitted in ${body.seconds.toFixed(1)} s: ${reply.clusters} clusters, ` +
      `${Number(reply.implied_comparisons).toLocaleString('en')} comparisons. ` +
      'The next map appears here when it is ready.',
  );
  $('round').textContent = `round ${map.round} submitted`;
  waitForMap();
}

// --- rounds -----------------------------------------------------------------------------------

async function fetchMap() {
  const res = await fetch('/api/map', { cache: 'no-store' });
  if (res.status === 403) throw new Error('this page needs the link with the token the labeler printed');
  if (res.status === 404) return null;
  if (!res.ok) throw new Error(`the labeler answered ${res.status}`);
  return res.json();
}

async function waitForMap() {
  for (;;) {
    try {
      const m = await fetchMap();
      if (m && m.round !== page.submitted) return show(m);
      if (!m && page.submitted < 0) $('round').textContent = 'waiting for the first map…';
    } catch (e) {
      setMessage(e.message, true);
      if (/token/.test(e.message)) return;
    }
    await new Promise((r) => setTimeout(r, 1000));
  }
}

async function show(m) {
  if (!Array.isArray(m.ids) || !Array.isArray(m.xy) || m.xy.length !== 2 * m.ids.length) {
    return setMessage('the labeler sent a malformed map', true);
  }
  page.map = { round: m.round, ids: m.ids, ...normalise(m.xy) };
  page.board = new ClusterBoard(m.ids.length);
  page.busy = false;
  if (!page.scatterplot) page.scatterplot = createPlot();
  $('round').textContent = `round ${m.round} · ${m.ids.length} states`;
  setMessage('');
  refresh();
  await redrawPoints();
  page.scatterplot.reset();
  page.shownAt = performance.now();
  page.ready = true;
  showTimer();
}

// --- wiring -----------------------------------------------------------------------------------

function wire() {
  $('mode-add').addEventListener('click', () => setMode('add'));
  $('mode-remove').addEventListener('click', () => setMode('remove'));
  $('new-cluster').addEventListener('click', () => {
    page.board?.newCluster();
    if (page.board) refresh();
  });
  $('undo').addEventListener('click', () => {
    if (page.board?.undo()) refresh();
  });
  $('clear').addEventListener('click', () => {
    page.board?.clear();
    if (page.board) refresh();
  });
  $('reset-view').addEventListener('click', () => page.scatterplot?.reset());
  $('submit').addEventListener('click', submit);
  $('order').addEventListener('change', () => {
    if (!page.board) return;
    const error = page.board.applyTypedOrder($('order').value);
    if (error) {
      $('order-error').textContent = error;
      return;
    }
    refresh();
  });
  $('order').addEventListener('keydown', (e) => {
    if (e.key === 'Enter') $('order').dispatchEvent(new Event('change'));
  });
  document.addEventListener('keydown', (e) => {
    if (e.target instanceof HTMLInputElement || !page.board) return;
    if ((e.ctrlKey || e.metaKey) && e.key === 'z') {
      if (page.board.undo()) refresh();
      e.preventDefault();
    } else if (e.key === 'n') {
      page.board.newCluster();
      refresh();
    } else if (e.key === 'a') {
      setMode('add');
    } else if (e.key === 'r') {
      setMode('remove');
    }
  });
  setInterval(showTimer, 250);
  setMode('add');
  waitForMap();
}

// the task the labeler serves: a map to rank (the labeling page's own) or pairs to compare
async function start() {
  let task = 'rank';
  try {
    const res = await fetch('/api/task', { cache: 'no-store' });
    if (res.ok) task = (await res.json()).task ?? 'rank';
  } catch (e) {
    setMessage(`Could not reach the labeler (${e.message})`, true);
  }
  if (task === 'compare') {
    window.clrvis = { compare };  // for the browser test: read-only use
    return startComparing();
  }
  wire();
}

start();
