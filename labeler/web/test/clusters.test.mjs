// The page's cluster model without a browser: lasso add/remove, one cluster per point, typed
// and dragged order, undo, clear, and the ranking body it submits (lowest reward first).
import assert from 'node:assert/strict';
import { test } from 'node:test';

import { ClusterBoard } from '../src/clusters.js';

const ids = Array.from({ length: 10 }, (_, i) => String(1000 + i));

test('a lasso adds to the active cluster and takes points from other clusters', () => {
  const b = new ClusterBoard(10);
  assert.equal(b.add([0, 1, 2]), 3);  // no cluster yet: a new one
  assert.equal(b.clusters.length, 1);
  const first = b.active;
  b.newCluster();
  assert.equal(b.add([2, 3]), 2);
  assert.deepEqual([...b.cluster(first).members], [0, 1]);
  assert.equal(b.owner[2], b.active);
  assert.equal(b.add([2, 3]), 0);  // nothing new: no change, no undo step
  assert.equal(b.history.length, 3);
});

test('a cluster emptied by a lasso disappears, the active one stays', () => {
  const b = new ClusterBoard(10);
  b.add([0, 1]);
  const second = b.newCluster();
  b.add([0, 1]);
  assert.deepEqual(b.clusters.map((c) => c.label), [second]);
  b.remove([0, 1]);
  assert.equal(b.clusters.length, 1);
  assert.equal(b.ranked().length, 0);
});

test('remove only takes the active cluster\'s own points', () => {
  const b = new ClusterBoard(10);
  b.add([0, 1, 2]);
  b.newCluster();
  b.add([5, 6]);
  assert.equal(b.remove([0, 1, 5, 42, -1, 1.5]), 1);
  assert.equal(b.owner[0], 1);
  assert.equal(b.owner[5], -1);
});

test('typed order: every cluster exactly once, errors change nothing', () => {
  const b = new ClusterBoard(10);
  b.add([0]);
  b.newCluster();
  b.add([1]);
  b.newCluster();
  b.add([2]);
  assert.equal(b.typedOrder(), '1 2 3');
  assert.match(b.applyTypedOrder('3 1'), /leaves out cluster 2/);
  assert.match(b.applyTypedOrder('3 1 1'), /named twice/);
  assert.match(b.applyTypedOrder('3 x 2'), /not a cluster number/);
  assert.match(b.applyTypedOrder('3 1 9'), /no cluster 9/);
  assert.equal(b.typedOrder(), '1 2 3');
  assert.equal(b.applyTypedOrder('3, 1 2'), '');
  assert.equal(b.typedOrder(), '3 1 2');
  b.moveTo(2, 0);  // drag cluster 2 to the top
  assert.equal(b.typedOrder(), '2 3 1');
  b.undo();
  assert.equal(b.typedOrder(), '3 1 2');
});

test('undo and clear', () => {
  const b = new ClusterBoard(10);
  b.add([0, 1]);
  b.newCluster();
  b.add([4]);
  b.clear();
  assert.equal(b.clusters.length, 0);
  assert.equal(b.owner[4], -1);
  assert.ok(b.undo());
  assert.equal(b.clusters.length, 2);
  assert.equal(b.owner[4], 2);
  assert.ok(b.undo());
  assert.ok(b.undo());
  assert.ok(b.undo());
  assert.equal(b.clusters.length, 0);
  assert.equal(b.undo(), false);
});

test('the payload is lowest reward first, ids as strings, empty clusters left out', () => {
  const b = new ClusterBoard(10);
  b.add([3, 0]);   // cluster 1
  b.newCluster();
  b.add([7, 8]);   // cluster 2
  b.newCluster();  // cluster 3, empty
  b.applyTypedOrder('2 1 3');
  assert.equal(b.impliedComparisons(), 4);
  assert.deepEqual(b.payload(ids, 4, 12.5), {
    round: 4,
    clusters: [['1000', '1003'], ['1007', '1008']],
    seconds: 12.5,
  });
});
