// ClusterBoard: the clusters a person draws on one round's map, in the order they rank them.
// No DOM, no WebGL: the page (main.js) renders it, the unit test (test/clusters.test.mjs)
// drives it directly.
//
// - Points are the map's indices 0..n-1. A point belongs to at most one cluster: lassoing it
//   into the active cluster takes it out of any other.
// - `clusters` is in rank order, HIGHEST reward first (what the person sees at the top of the
//   list); `payload()` sends them lowest first, as ClusterRanking stores them.
// - Every change is undoable; a cluster left empty by a change disappears unless it is the
//   active one (a fresh "new cluster" waits for its first lasso).

export const PALETTE = [
  '#e6194b', '#3cb44b', '#4363d8', '#f58231', '#911eb4', '#42d4f4',
  '#f032e6', '#bfef45', '#469990', '#9a6324', '#800000', '#000075',
];
export const UNASSIGNED = '#b8b8b8';

export class ClusterBoard {
  constructor(numPoints) {
    this.owner = new Int32Array(numPoints).fill(-1);  // cluster label of each point, -1 none
    this.clusters = [];  // [{label, members: Set<index>}], highest reward first
    this.active = -1;    // label of the cluster the lasso adds to, -1 none
    this.nextLabel = 1;
    this.history = [];
  }

  get numPoints() {
    return this.owner.length;
  }

  cluster(label) {
    return this.clusters.find((c) => c.label === label);
  }

  colorOf(label) {
    return PALETTE[(label - 1) % PALETTE.length];
  }

  // Starts a new, empty cluster at the bottom of the ranking and makes it active.
  newCluster() {
    this.#remember();
    const label = this.nextLabel++;
    this.clusters.push({ label, members: new Set() });
    this.active = label;
    return label;
  }

  activate(label) {
    if (this.cluster(label)) this.active = label;
  }

  // Adds points to the active cluster (a new one if none is active). Returns how many moved.
  add(indices) {
    const exists = Boolean(this.cluster(this.active));
    const fresh = indices.filter((i) => this.#valid(i) && (!exists || this.owner[i] !== this.active));
    if (fresh.length === 0) return 0;
    this.#remember();
    if (!exists) {
      this.active = this.nextLabel++;
      this.clusters.push({ label: this.active, members: new Set() });
    }
    const target = this.cluster(this.active);
    for (const i of fresh) {
      if (this.owner[i] >= 0) this.cluster(this.owner[i]).members.delete(i);
      this.owner[i] = this.active;
      target.members.add(i);
    }
    this.#dropEmpty();
    return fresh.length;
  }

  // Takes points out of the active cluster. Returns how many left it.
  remove(indices) {
    const target = this.cluster(this.active);
    if (!target) return 0;
    const members = indices.filter((i) => this.#valid(i) && this.owner[i] === this.active);
    if (members.length === 0) return 0;
    this.#remember();
    for (const i of members) {
      target.members.delete(i);
      this.owner[i] = -1;
    }
    return members.length;
  }

  deleteCluster(label) {
    const c = this.cluster(label);
    if (!c) return;
    this.#remember();
    for (const i of c.members) this.owner[i] = -1;
    this.clusters = this.clusters.filter((x) => x.label !== label);
    if (this.active === label) this.active = -1;
  }

  // Moves a cluster to `position` (0 = top = highest reward).
  moveTo(label, position) {
    const from = this.clusters.findIndex((c) => c.label === label);
    if (from < 0) return;
    const to = Math.max(0, Math.min(this.clusters.length - 1, position));
    if (to === from) return;
    this.#remember();
    const [c] = this.clusters.splice(from, 1);
    this.clusters.splice(to, 0, c);
  }

  // The order as the person types it: cluster labels, highest reward first ("3 1 2" or
  // "3, 1, 2"). Every cluster exactly once. Returns an error message, or '' when applied.
  applyTypedOrder(text) {
    const tokens = text.split(/[\s,;>]+/).filter((t) => t.length > 0);
    const labels = [];
    for (const t of tokens) {
      if (!/^\d+$/.test(t)) return `"${t}" is not a cluster number`;
      const label = Number(t);
      if (!this.cluster(label)) return `there is no cluster ${label}`;
      if (labels.includes(label)) return `cluster ${label} is named twice`;
      labels.push(label);
    }
    const missing = this.clusters.filter((c) => !labels.includes(c.label)).map((c) => c.label);
    if (missing.length > 0) return `the order leaves out cluster ${missing.join(', ')}`;
    if (labels.every((l, k) => this.clusters[k].label === l)) return '';
    this.#remember();
    this.clusters = labels.map((l) => this.cluster(l));
    return '';
  }

  typedOrder() {
    return this.clusters.map((c) => c.label).join(' ');
  }

  clear() {
    if (this.clusters.length === 0) return;
    this.#remember();
    this.clusters = [];
    this.owner.fill(-1);
    this.active = -1;
  }

  undo() {
    const s = this.history.pop();
    if (!s) return false;
    this.owner = s.owner;
    this.clusters = s.clusters;
    this.active = s.active;
    this.nextLabel = s.nextLabel;
    return true;
  }

  get canUndo() {
    return this.history.length > 0;
  }

  // Clusters with at least one state; what a submission would send.
  ranked() {
    return this.clusters.filter((c) => c.members.size > 0);
  }

  impliedComparisons() {
    const sizes = this.ranked().map((c) => c.members.size);
    let pairs = 0;
    for (let a = 0; a < sizes.length; ++a) {
      for (let b = a + 1; b < sizes.length; ++b) pairs += sizes[a] * sizes[b];
    }
    return pairs;
  }

  // The POST /api/ranking body: clusters lowest reward first, state ids as strings.
  payload(ids, round, seconds) {
    const clusters = this.ranked()
      .slice()
      .reverse()
      .map((c) => [...c.members].sort((a, b) => a - b).map((i) => ids[i]));
    return { round, clusters, seconds };
  }

  #valid(i) {
    return Number.isInteger(i) && i >= 0 && i < this.owner.length;
  }

  #dropEmpty() {
    this.clusters = this.clusters.filter((c) => c.members.size > 0 || c.label === this.active);
  }

  #remember() {
    this.history.push({
      owner: this.owner.slice(),
      clusters: this.clusters.map((c) => ({ label: c.label, members: new Set(c.members) })),
      active: this.active,
      nextLabel: this.nextLabel,
    });
    if (this.history.length > 200) this.history.shift();
  }
}
