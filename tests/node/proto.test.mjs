// web/js/proto.js against the golden vectors the C++ codec wrote (proto/vectors).
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';
import * as proto from '../../web/js/proto.js';

const vectors = join(dirname(fileURLToPath(import.meta.url)), '..', '..', 'proto', 'vectors');

for (const n of [0, 1, 10]) {
  test(`frame with ${n} robots decodes to its meaning`, () => {
    const bytes = readFileSync(join(vectors, `frame_${n}.bin`));
    const expected = JSON.parse(readFileSync(join(vectors, `frame_${n}.json`), 'utf8'));
    const f = proto.decodeFrame(bytes);
    assert.equal(f.kind, expected.kind);
    assert.equal(f.flags, expected.flags);
    assert.equal(f.tick, expected.tick);
    assert.equal(f.time, expected.time);
    assert.equal(f.sentAt, expected.sent_at);
    assert.equal(f.count, expected.robots.length);
    assert.deepEqual(f.bounds, expected.bounds);
    assert.equal(f.summary.polarization, expected.summary.polarization);
    assert.equal(f.summary.centroidX, expected.summary.centroid_x);
    expected.robots.forEach((r, i) => {
      assert.ok(Math.abs(f.robots.x[i] - r.x) < 1e-5, `x of robot ${i}`);
      assert.ok(Math.abs(f.robots.y[i] - r.y) < 1e-5, `y of robot ${i}`);
      assert.ok(Math.abs(f.robots.heading[i] - r.heading) < 1e-6, `heading of robot ${i}`);
      assert.ok(Math.abs(f.robots.mu[i] - r.mu) < 1e-6, `mu of robot ${i}`);
      assert.equal(f.robots.flags[i], r.flags);
    });
  });
}

test('a view frame decodes to its meaning: the robots inside, their indices, the density grid', () => {
  const bytes = readFileSync(join(vectors, 'frame_view.bin'));
  const expected = JSON.parse(readFileSync(join(vectors, 'frame_view.json'), 'utf8'));
  const f = proto.decodeFrame(bytes);
  assert.equal(f.flags & proto.FRAME_FLAG_VIEW, proto.FRAME_FLAG_VIEW);
  assert.equal(f.tick, expected.tick);
  assert.equal(f.count, expected.robots.length);
  assert.deepEqual(f.view.rect, expected.view.rect);
  assert.equal(f.view.swarmCount, expected.view.swarm_count);
  assert.deepEqual(Array.from(f.view.index), expected.view.robot_index);
  assert.equal(f.view.cols, expected.view.cols);
  assert.equal(f.view.rows, expected.view.rows);
  assert.deepEqual(Array.from(f.view.density), expected.view.density);
  expected.robots.forEach((r, i) => {
    assert.ok(Math.abs(f.robots.x[i] - r.x) < 1e-5, `x of robot ${i}`);
    assert.ok(Math.abs(f.robots.heading[i] - r.heading) < 1e-6, `heading of robot ${i}`);
    assert.equal(f.robots.flags[i], r.flags);
  });
  const counted = expected.view.density.reduce((a, b) => a + b, 0);
  assert.equal(counted + f.count, f.view.swarmCount);
  assert.throws(() => proto.decodeFrame(bytes.subarray(0, bytes.length - 2)), /do not hold/);
});

test('an unaligned buffer decodes like an aligned one', () => {
  const bytes = readFileSync(join(vectors, 'frame_10.bin'));
  const shifted = new Uint8Array(bytes.length + 1);
  shifted.set(bytes, 1);
  const odd = proto.decodeFrame(shifted.subarray(1));
  const even = proto.decodeFrame(new Uint8Array(bytes).buffer);
  assert.deepEqual(Array.from(odd.robots.x), Array.from(even.robots.x));
  assert.deepEqual(Array.from(odd.robots.flags), Array.from(even.robots.flags));
});

test('truncated, padded and foreign frames are refused with the C++ messages', () => {
  const good = readFileSync(join(vectors, 'frame_10.bin'));
  assert.throws(() => proto.decodeFrame(good.subarray(0, 40)), /shorter than the 88-byte header/);
  assert.throws(() => proto.decodeFrame(good.subarray(0, good.length - 1)), /do not hold 10 robots/);
  const bad = Buffer.from(good);
  bad[0] = 0x58;
  assert.throws(() => proto.decodeFrame(bad), /wrong magic/);
  const newer = Buffer.from(good);
  newer[4] = 3;
  assert.throws(() => proto.decodeFrame(newer), /version 3 is not 2/);
});

test('client messages are built exactly as the C++ codec writes them', () => {
  const messages = JSON.parse(readFileSync(join(vectors, 'messages.json'), 'utf8'));
  const canonical = Object.fromEntries(messages.filter((m) => m.canonical).map((m) => [m.name, m.canonical]));
  assert.equal(proto.buildHello({ role: 'observer', name: 'Ana' }), canonical['hello observer']);
  assert.equal(proto.buildHello({ role: 'operator', token: 's3cret', mission: 1 }), canonical['hello operator']);
  assert.equal(proto.buildHello({ replay: 7 }), canonical['hello replay']);
  assert.equal(proto.buildCommand(12, { dSpeed: 0.02, dZones: -0.05, dAngleDeg: -3 }), canonical.command);
  assert.equal(proto.buildCommand(13, { dAngleDeg: 10.5 }), canonical['command angle only']);
  assert.equal(proto.buildTakeControl(), canonical.take_control);
  assert.equal(proto.buildReleaseControl(), canonical.release_control);
  assert.equal(proto.buildSetLinks([3, 7], false), canonical.set_links);
  assert.equal(proto.buildSetLinkConditions({
    loss: { model: 'gilbert_elliott', loss_good: 0, loss_bad: 1, good_to_bad: 0.25, bad_to_good: 0.1 },
    uplink: { latency_ms: 200, jitter_ms: 0 },
    downlink: { latency_ms: 300.5, jitter_ms: 20 },
  }), canonical.set_link_conditions);
  assert.equal(proto.buildSetLinkConditions({ loss: { model: 'bernoulli', p: 0.4 } }), canonical['set_link_conditions loss only']);
  assert.equal(proto.buildGoTo([31.5, -2]), canonical.go_to);
  assert.equal(proto.buildGoTo(null, 'arrived'), canonical['go_to arrived']);
  assert.equal(proto.buildMission('pause'), canonical['mission pause']);
  assert.equal(proto.buildMission('reset'), canonical['mission reset']);
  assert.equal(proto.buildReplay('seek', { tick: 900 }), canonical['replay seek']);
  assert.equal(proto.buildReplay('speed', { speed: 0.25 }), canonical['replay speed']);
  assert.equal(proto.buildReplay('step', { ticks: -1 }), canonical['replay step back']);
  assert.equal(proto.buildPing(1234.5), canonical.ping);
  assert.equal(proto.buildFocus(4), canonical.focus);
  assert.equal(proto.buildFocus(null), canonical['focus off']);
  assert.equal(proto.buildView([10, 20.5, 30, 40], [1440, 900]), canonical.view);
  assert.equal(proto.buildView(null), canonical['view off']);
  assert.ok(messages.filter((m) => m.error).length >= 8, 'the vectors hold errors too');
});

test('a 10,000-robot frame decodes (its decode time is printed, not asserted)', () => {
  const count = 10000;
  const buffer = new ArrayBuffer(proto.FRAME_HEADER_BYTES + 8 * count);
  const view = new DataView(buffer);
  view.setUint32(0, proto.FRAME_MAGIC, true);
  view.setUint8(4, proto.FRAME_VERSION);
  view.setUint8(5, 1);
  view.setUint32(24, count, true);
  view.setFloat32(36, 100, true);
  view.setFloat32(40, 100, true);
  view.setFloat32(44, 1, true);
  const rounds = 200;
  const start = process.hrtime.bigint();
  for (let k = 0; k < rounds; k += 1) proto.decodeFrame(buffer);
  const us = Number(process.hrtime.bigint() - start) / 1000 / rounds;
  console.log(`proto.js: decode of a 10,000-robot frame (${buffer.byteLength} bytes): ${us.toFixed(1)} us`);
  assert.equal(proto.decodeFrame(buffer).count, count);
});
