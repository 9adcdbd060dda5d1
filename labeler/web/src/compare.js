// The comparison page: DRLHP with a person (labeler/compare_server.h). Two states' frames side by
// side; the person says which is better (left / right), that they are equal, or skips the pair;
// each answer goes to the labeler with the seconds from the pair's display to the answer, and
// the next pair unanswered comes up. Keys: ← left, → right, E equal, S skip. It only knows
// GET /api/pairs, GET /api/image/ID and POST /api/comparison; never a reward.

const $ = (id) => document.getElementById(id);

export const compare = {
  round: -1,
  pairs: [],    // [{index, first, second, answered}]
  at: -1,       // the pair on display (its place in pairs), -1: none
  shownAt: 0,   // performance.now() when it was shown
  busy: false,
  ready: false,
  done: -1,     // the round whose pairs are all answered
};

function setMessage(text, isError = false) {
  $('compare-message').textContent = text;
  $('compare-message').className = isError ? 'error' : '';
}

function nextUnanswered() {
  return compare.pairs.findIndex((p) => !p.answered);
}

function progress() {
  const answered = compare.pairs.filter((p) => p.answered).length;
  $('round').textContent = `round ${compare.round} · pair ${Math.min(answered + 1, compare.pairs.length)} of ${compare.pairs.length}`;
}

function showPair() {
  compare.at = nextUnanswered();
  progress();
  if (compare.at < 0) {
    compare.done = compare.round;
    compare.ready = false;
    $('pair').hidden = true;
    setMessage(`Round ${compare.round}: every pair answered. The next pairs appear here when they are ready.`);
    return waitForPairs();
  }
  const p = compare.pairs[compare.at];
  $('pair').hidden = false;
  const left = $('left-image');
  const right = $('right-image');
  left.dataset.stateId = p.first;
  right.dataset.stateId = p.second;
  left.src = `/api/image/${p.first}`;
  right.src = `/api/image/${p.second}`;
  compare.shownAt = performance.now();
  compare.busy = false;
  compare.ready = true;
  for (const b of document.querySelectorAll('#choices button')) b.disabled = false;
}

async function answer(choice) {
  if (compare.busy || compare.at < 0) return;
  const p = compare.pairs[compare.at];
  const seconds = Math.max(0.001, (performance.now() - compare.shownAt) / 1000);
  compare.busy = true;
  for (const b of document.querySelectorAll('#choices button')) b.disabled = true;
  let res;
  try {
    res = await fetch('/api/comparison', {
      method: 'POST',
      // the page's own header: a page of another site cannot send it here (CSRF)
      headers: { 'Content-Type': 'application/json', 'X-Requested-With': 'clrvis' },
      body: JSON.stringify({ round: compare.round, index: p.index, choice, seconds }),
    });
  } catch (e) {
    compare.busy = false;
    for (const b of document.querySelectorAll('#choices button')) b.disabled = false;
    return setMessage(`Could not reach the labeler (${e.message}); answer again.`, true);
  }
  const reply = await res.json().catch(() => ({}));
  if (res.status === 409) {
    // answered elsewhere (another tab) or a new round: take the labeler's word for what is left
    setMessage(`Not taken: ${reply.error ?? res.status}`, true);
    return loadPairs();
  }
  if (!res.ok) {
    compare.busy = false;
    for (const b of document.querySelectorAll('#choices button')) b.disabled = false;
    return setMessage(`Not accepted: ${reply.error ?? res.status}`, true);
  }
  p.answered = true;
  setMessage(`Pair ${p.index + 1}: ${choice} (${seconds.toFixed(1)} s).`);
  showPair();
}

async function fetchPairs() {
  const res = await fetch('/api/pairs', { cache: 'no-store' });
  if (res.status === 403) throw new Error('this page needs the link with the token the labeler printed');
  if (res.status === 404) return null;
  if (!res.ok) throw new Error(`the labeler answered ${res.status}`);
  return res.json();
}

async function loadPairs() {
  const m = await fetchPairs();
  if (!m || !Array.isArray(m.pairs)) return waitForPairs();
  compare.round = m.round;
  compare.pairs = m.pairs;
  return showPair();
}

async function waitForPairs() {
  for (;;) {
    try {
      const m = await fetchPairs();
      if (m && Array.isArray(m.pairs) && (m.round !== compare.done || m.pairs.some((p) => !p.answered))) {
        compare.round = m.round;
        compare.pairs = m.pairs;
        return showPair();
      }
      if (!m && compare.done < 0) $('round').textContent = 'waiting for the first pairs…';
    } catch (e) {
      setMessage(e.message, true);
      if (/token/.test(e.message)) return;
    }
    await new Promise((r) => setTimeout(r, 1000));
  }
}

// Replaces the ranking page's layout with the comparison's and starts.
export function startComparing() {
  document.title = 'CLRVis — compare two states';
  $('main').hidden = true;
  document.querySelector('.tools').hidden = true;
  $('compare').hidden = false;
  for (const [id, choice] of [['choose-left', 'left'], ['choose-right', 'right'],
                              ['choose-equal', 'equal'], ['choose-skip', 'skip']]) {
    $(id).addEventListener('click', () => answer(choice));
  }
  document.addEventListener('keydown', (e) => {
    const choice = { ArrowLeft: 'left', ArrowRight: 'right', e: 'equal', s: 'skip' }[e.key];
    if (choice) {
      answer(choice);
      e.preventDefault();
    }
  });
  setInterval(() => {
    if (compare.at < 0 || compare.busy) return;
    const s = Math.floor((performance.now() - compare.shownAt) / 1000);
    $('timer').textContent = `${Math.floor(s / 60)}:${String(s % 60).padStart(2, '0')}`;
  }, 250);
  waitForPairs();
}
