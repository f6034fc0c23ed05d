// web/js/go_to.js, click-to-go's steering: a bounded turn toward the target, an end on arrival
// or on cancel, each told once.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { ARRIVE_M, GoTo, PASS_M } from '../../web/js/go_to.js';
import { largestGroupFraction, mainGroup } from '../../web/js/group.js';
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

// A frame of robots: [x, y, headingDeg] each, in a 40 x 40 m world.
const robotsFrame = (robots) => ({
  count: robots.length,
  bounds: [0, 0, 40, 40],
  robots: {
    x: Float32Array.from(robots.map((r) => r[0])),
    y: Float32Array.from(robots.map((r) => r[1])),
    heading: Float32Array.from(robots.map((r) => (r[2] * Math.PI) / 180)),
  },
  summary: { meanMu: 0.6, meanSpeed: 1, polarization: 1 },
});

test('the main group is the largest linked group; a straggler far away is not in it', () => {
  const frame = robotsFrame([[10, 10, 0], [11, 10, 0], [12, 10, 90], [30, 30, 180]]);
  const g = mainGroup(frame, 4);
  assert.equal(g.size, 3);
  assert.ok(Math.abs(g.centroidX - 11) < 1e-6 && Math.abs(g.centroidY - 10) < 1e-6);
  assert.ok(Math.abs(g.meanHeading - Math.atan2(1, 2)) < 1e-6, `${g.meanHeading}`);
  assert.equal(largestGroupFraction(frame, 4), 0.75);
  assert.equal(mainGroup(frame, 40).size, 4, 'with a long enough link every robot is in it');
});

test('click-to-go steers and arrives by the main group, not by a split swarm\'s centroid', () => {
  // Three robots near (10, 10) heading east, one straggler 20 m away at (10, 30) heading west.
  const frame = { now: robotsFrame([[10, 10, 0], [10.5, 10, 0], [10, 10.5, 0], [10, 30, 180]]) };
  const told = [];
  const g = new GoTo({ frame: () => frame.now, group: (f) => mainGroup(f, 4), changed: (t, r) => told.push([t, r]) });
  g.start([10, 11.5]);
  // The whole swarm's centroid (10.1, 15.1) is 3.6 m from the target; the main group's
  // (10.17, 10.17) is 1.34 m, within ARRIVE_M: arrival is the main group's.
  assert.equal(g.command(), null);
  assert.deepEqual(told.at(-1), [null, 'arrived']);
  // Heading east with the target due north of the group: turn left by the full step (the
  // straggler heading west must not pull the heading into the error).
  g.start([10.17, 25]);
  assert.equal(g.command().dAngleDeg, STEP.angleDeg);
});
