// The run's dashboard: asks the launcher's GET /api/state (deploy/dashboard/dashboard_data.h) every two
// seconds and redraws, without reloading: the oracle return against env steps (the learner's
// PPO updates, and an oracle PPO run's when the run was given one) and against human seconds
// (per feedback round, with the oracle run's final return as a line), the reward model's
// agreement per round, the latest t-SNE map coloured by learned or oracle reward, and every
// node's status. Authorised by the cookie the server set when the page was opened with its
// token; the token never reaches this script.
import uPlot from 'uplot';

const $ = (id) => document.getElementById(id);
const EVERY_MS = 2000;

const page = { state: null, charts: {}, colour: 'learned_reward', polls: 0, ready: false };
window.clrvis = page;  // for the browser test: read-only use

function nums(a) {
  return (a || []).map((v) => (v === null || v === undefined ? null : Number(v)));
}

// A uPlot chart in element `id` of the given series, made once and then fed new data.
function chart(id, xLabel, series, data) {
  const el = $(id);
  if (!page.charts[id]) {
    const opts = {
      width: Math.max(320, el.clientWidth || 480),
      height: 300,
      scales: { x: { time: false } },
      axes: [{ label: xLabel }, { label: series[0].axis || '' }],
      series: [{ label: xLabel }, ...series.map((s) => ({
        label: s.label, stroke: s.colour, width: 2, spanGaps: true,
        points: { show: s.points ?? false, size: 6 }, dash: s.dash,
      }))],
    };
    page.charts[id] = new uPlot(opts, data, el);
  } else {
    page.charts[id].setData(data);
  }
}

function drawCurves(s) {
  // against env steps: the learner's updates, the oracle run's on the same axis
  const steps = nums(s.curve.env_steps);
  const ret = nums(s.curve.oracle_return);
  const series = [{ label: 'CLRVis (oracle return)', colour: '#4363d8', axis: 'return' }];
  let data = [steps, ret];
  if (s.oracle && s.oracle.env_steps.length > 0) {
    // one x axis: the union of both runs' steps, each series null where it has no point
    const xs = [...new Set([...steps, ...nums(s.oracle.env_steps)])].sort((a, b) => a - b);
    const at = (x, y) => {
      const m = new Map();
      x.forEach((v, i) => m.set(v, y[i]));
      return xs.map((v) => (m.has(v) ? m.get(v) : null));
    };
    data = [xs, at(steps, ret), at(nums(s.oracle.env_steps), nums(s.oracle.oracle_return))];
    series.push({ label: 'oracle PPO', colour: '#888', dash: [6, 4] });
  }
  chart('by-steps', 'env steps', series, data);

  // against human seconds: one point per round
  const seconds = nums(s.rounds.human_seconds);
  const perRound = nums(s.rounds.oracle_return);
  const bySeconds = [{ label: 'CLRVis', colour: '#4363d8', axis: 'return', points: true }];
  const secondsData = [seconds, perRound];
  if (s.oracle && s.oracle.final_return !== null) {
    bySeconds.push({ label: 'oracle PPO (final)', colour: '#888', dash: [6, 4] });
    secondsData.push(seconds.map(() => s.oracle.final_return));
  }
  chart('by-seconds', 'human seconds', bySeconds, secondsData);

  chart('agreement', 'round', [
    { label: "on the round's states", colour: '#3cb44b', axis: 'agreement', points: true },
    { label: 'held out', colour: '#f58231', points: true },
  ], [nums(s.rounds.round), nums(s.rounds.agreement), nums(s.rounds.heldout_agreement)]);
}

// blue (low) to red (high) through grey
function colourOf(t) {
  const r = Math.round(60 + 190 * t);
  const b = Math.round(220 - 180 * t);
  return `rgb(${r},90,${b})`;
}

function drawMap(s) {
  const canvas = $('map');
  const ctx = canvas.getContext('2d');
  ctx.clearRect(0, 0, canvas.width, canvas.height);
  const m = s.map;
  if (!m) {
    $('map-round').textContent = '(none yet)';
    $('map-count').textContent = '';
    page.mapPoints = 0;
    return;
  }
  $('map-round').textContent = `(round ${m.round})`;
  const x = nums(m.x), y = nums(m.y);
  // the oracle's reward is not sent when a person labels: its switch is off then
  const oracle = nums(m.oracle_reward);
  const oracleInput = document.querySelector('input[value=oracle_reward]');
  oracleInput.disabled = oracle.every((v) => v === null);
  let values = nums(m[page.colour]);
  if (values.every((v) => v === null)) values = oracle;  // no reward model yet
  const finite = values.filter((v) => v !== null);
  const lo = Math.min(...finite), hi = Math.max(...finite);
  const [x0, x1] = [Math.min(...x), Math.max(...x)];
  const [y0, y1] = [Math.min(...y), Math.max(...y)];
  const pad = 10;
  const sx = (canvas.width - 2 * pad) / (x1 - x0 || 1);
  const sy = (canvas.height - 2 * pad) / (y1 - y0 || 1);
  let drawn = 0;
  for (let i = 0; i < x.length; ++i) {
    if (x[i] === null || y[i] === null) continue;
    const t = values[i] === null || hi === lo ? 0.5 : (values[i] - lo) / (hi - lo);
    ctx.fillStyle = colourOf(t);
    ctx.beginPath();
    ctx.arc(pad + (x[i] - x0) * sx, canvas.height - pad - (y[i] - y0) * sy, 2.5, 0, 2 * Math.PI);
    ctx.fill();
    ++drawn;
  }
  page.mapPoints = drawn;
  $('map-count').textContent = `${drawn} states`;
}

function drawNodes(s) {
  const body = $('nodes').querySelector('tbody');
  body.replaceChildren(...s.nodes.map((n) => {
    const tr = document.createElement('tr');
    const counters = Object.entries(n.counters).slice(0, 4).map(([k, v]) => `${k}=${v}`).join(' ');
    const cells = [n.node_id, n.role, n.host || '?', n.health, n.round, `${n.age_s} s`,
      [counters, n.detail].filter((t) => t).join(' · ')];
    cells.forEach((text, k) => {
      const td = document.createElement('td');
      td.textContent = String(text);  // text only: a status is never markup
      if (k === 3) td.className = `health-${n.health}`;
      tr.appendChild(td);
    });
    tr.dataset.role = n.role;
    return tr;
  }));
}

async function poll() {
  try {
    const res = await fetch('/api/state', { cache: 'no-store' });
    if (!res.ok) throw new Error((await res.json()).error || `HTTP ${res.status}`);
    const s = await res.json();
    page.state = s;
    page.polls += 1;
    $('run').textContent = `${s.run.env} · ${s.run.labeler} labeler · ${s.run.rounds} rounds`;
    $('updated').textContent = `updated ${new Date().toLocaleTimeString()}`;
    $('error').textContent = '';
    drawCurves(s);
    drawMap(s);
    drawNodes(s);
    page.ready = true;
  } catch (e) {
    $('error').textContent = `cannot reach the run: ${e.message}`;
  }
  setTimeout(poll, EVERY_MS);
}

for (const input of document.querySelectorAll('input[name=colour]')) {
  input.addEventListener('change', () => {
    page.colour = input.value;
    if (page.state) drawMap(page.state);
  });
}
poll();
