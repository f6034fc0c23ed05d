// web/js/go_to.js, click-to-go's steering: a bounded turn toward the target, an end on arrival
// or on cancel, each told once.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { ARRIVE_M, GoTo, PASS_M } from '../../web/js/go_to.js';
import { STEP } from '../../web/js/pilot_input.js';

const swarmAt = (x, y, headingDeg) => ({ summary: { centroidX: x, centroidY: y, meanHeading: (headingDeg * Math.PI) / 180, meanMu: 0.6, meanSpeed: 1, polarization: 1 } });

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

test('through a delayed radio it steers by the heading the turns already sent will give', () => {
  let ms = 0;
  const frame = { now: { summary: { centroidX: 0, centroidY: 0, meanHeading: 0, meanMu: 1, meanSpeed: 0.625, polarization: 0.8 } } };
  const g = new GoTo({ frame: () => frame.now, latencyS: () => 1, now: () => ms, changed: () => {} });
  g.start([0, 20]); // 90 degrees left, far away
  for (let k = 0; k < 15; k += 1, ms += 1000 / 15) assert.equal(g.command().dAngleDeg, 3);
  // 15 x 3 degrees on their way, each worth mu / (1 + mu) = 1/2: the swarm will head 22.5 degrees left.
  const p = g.predicted(frame.now.summary);
  assert.ok(Math.abs(p.heading - (22.5 * Math.PI) / 180) < 1e-9, `${p.heading}`);
  assert.ok(Math.abs(Math.hypot(p.x, p.y) - 0.5) < 1e-9, 'the centroid leads by 1 s at 0.625 m/s x polarization 0.8');
  // A second later the frame shows those turns: they no longer count.
  ms += 1000;
  frame.now.summary.meanHeading = (22.5 * Math.PI) / 180;
  assert.ok(Math.abs(g.predicted(frame.now.summary).heading - frame.now.summary.meanHeading) < 1e-9);
  // The swarm will reach the point by the time what was sent acts: nothing more is sent.
  frame.now.summary = { centroidX: 0, centroidY: 18.2, meanHeading: Math.PI / 2, meanMu: 1, meanSpeed: 1, polarization: 1 };
  assert.equal(g.command(), null);
  assert.notEqual(g.target, null, 'not arrived yet: the frame shows it 1.8 m away');
});

test('without a link model the prediction is the frame itself', () => {
  const summary = { centroidX: 3, centroidY: 4, meanHeading: 1, meanMu: 0.8, meanSpeed: 1, polarization: 0.9 };
  const g = new GoTo({ frame: () => ({ summary }), changed: () => {} });
  g.start([30, 4]);
  g.command();
  assert.deepEqual(g.predicted(summary), { x: 3, y: 4, heading: 1 });
});

test('a swarm that passes the point within PASS_M has arrived; one that passes farther has not', () => {
  const frame = { now: swarmAt(0, 0, 90) };
  const { g, told } = goTo(frame);
  g.start([PASS_M - 0.1, 10]);
  for (const y of [8, 9, 10, 10.1]) {
    frame.now = swarmAt(0, y, 90);
    g.command();
  }
  assert.notEqual(g.target, null, 'just past its closest (1.90 m now, 1.90 m closest): not yet');
  frame.now = swarmAt(0, 11, 90); // 2.10 m: 0.2 m past its closest
  g.command();
  assert.deepEqual(told.at(-1), [null, 'arrived']);
  g.start([PASS_M + 0.3, 20]);
  for (const y of [18, 20, 21, 22]) {
    frame.now = swarmAt(0, y, 90);
    g.command();
  }
  assert.notEqual(g.target, null, 'passed 2.3 m away: it goes round');
});
