// web/js/go_to.js, click-to-go's steering: a bounded turn toward the target, an end on arrival
// or on cancel, each told once.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { ARRIVE_M, GoTo } from '../../web/js/go_to.js';
import { STEP } from '../../web/js/pilot_input.js';

const swarmAt = (x, y, headingDeg) => ({ summary: { centroidX: x, centroidY: y, meanHeading: (headingDeg * Math.PI) / 180 } });

function goTo(frame) {
  const told = [];
  const g = new GoTo({ frame: () => frame.now, changed: (target, reason) => told.push([target, reason]) });
  return { g, told };
}

test('the turn is 0.3 of the heading error, at most the keys\' step, toward the target', () => {
  const frame = { now: swarmAt(0, 0, 0) };
  const { g, told } = goTo(frame);
  assert.equal(g.command(), null, 'no target, no command');
  g.start([10, 0]);
  assert.deepEqual(told, [[[10, 0], null]]);
  assert.equal(g.command(), null, 'already heading there');
  frame.now = swarmAt(0, 0, -5); // 5 degrees right of the bearing: turn left by 1.5
  assert.deepEqual(g.command(), { dAngleDeg: 1.5, dSpeed: 0, dZones: 0 });
  frame.now = swarmAt(0, 0, 90); // target to the right
  assert.equal(g.command().dAngleDeg, -STEP.angleDeg);
  frame.now = swarmAt(0, 0, 179); // behind: the short way round is right...
  assert.equal(g.command().dAngleDeg, -STEP.angleDeg);
  frame.now = swarmAt(0, 0, 181); // ...or left, never the long way
  assert.equal(g.command().dAngleDeg, STEP.angleDeg);
  assert.equal(told.length, 1);
});

test('it ends once on arrival and once on cancel, and then sends nothing', () => {
  const frame = { now: swarmAt(0, 0, 45) };
  const { g, told } = goTo(frame);
  g.start([3, 3]);
  frame.now = swarmAt(3 - ARRIVE_M * 0.7, 3 - ARRIVE_M * 0.7, 45);
  assert.equal(g.command(), null);
  assert.deepEqual(told.at(-1), [null, 'arrived']);
  assert.equal(g.target, null);
  g.cancel();
  assert.equal(told.length, 2, 'a cancel after the end says nothing');
  g.start([30, 3]);
  g.cancel();
  assert.deepEqual(told.at(-1), [null, 'cancelled']);
  assert.equal(g.command(), null);
});
