// The Foxglove WebSocket protocol, tried with Foxglove's own client library
// (@foxglove/ws-protocol's FoxgloveClient) against a real `swarmpilot serve`: what it is offered,
// what it decodes, and who may steer through clientPublish.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { decodeFrame } from '../../../web/js/proto.js';
import { startServer, steeringScenario, TEST_TOKEN } from '../harness.mjs';
import { circularMeanDeg, connectFoxglove, decodeCloud, nsOf, publishAt15Hz, sleep, waitFor, WebSocket, wsUrl } from './peers.mjs';

// A native observer (the console's protocol over a plain WebSocket): frames by tick, the latest
// presence, the events.
async function nativeClient(server, { role = 'observer', name = 'native' } = {}) {
  const ws = new WebSocket(wsUrl(server));
  const seen = { frames: new Map(), presence: null, welcome: null, errors: [] };
  ws.on('message', (data, binary) => {
    if (binary) {
      const frame = decodeFrame(new Uint8Array(data));
      Object.assign(frame, frame.robots);  // x, y, heading, mu, flags by robot
      seen.frames.set(frame.tick, frame);
      return;
    }
    const m = JSON.parse(data.toString());
    if (m.type === 'welcome') seen.welcome = m;
    if (m.type === 'presence') seen.presence = m;
    if (m.type === 'error') seen.errors.push(m);
  });
  await new Promise((resolve, reject) => { ws.once('open', resolve); ws.once('error', reject); });
  ws.send(JSON.stringify({ type: 'hello', role, name, ...(role === 'operator' ? { token: TEST_TOKEN } : {}) }));
  await waitFor('the welcome', () => seen.welcome);
  return { ws, seen, send: (m) => ws.send(JSON.stringify(m)), close: () => ws.close() };
}

function angleGap(a, b) {
  return Math.abs(Math.atan2(Math.sin(a - b), Math.cos(a - b)));
}

async function metric(server, sample) {
  const text = await (await fetch(`${server.url}metrics`)).text();
  const line = text.split('\n').find((l) => l.startsWith(`${sample} `));
  return line ? Number(line.split(' ')[1]) : NaN;
}

test('FoxgloveClient watches the swarm: robots as a point cloud that matches the native frame of the same tick', async () => {
  const server = await startServer();
  const native = await nativeClient(server);
  const fox = await connectFoxglove(wsUrl(server));
  try {
    assert.equal(fox.ws.protocol, 'foxglove.websocket.v1');
    const info = fox.seen.serverInfo;
    assert.deepEqual(info.capabilities, ['time']);  // an observer is not offered clientPublish
    assert.deepEqual(info.supportedEncodings, ['json']);
    assert.equal(info.metadata.scenario, 'zigzag');
    assert.equal(info.metadata.mission_id, '1');
    const expected = {
      '/swarm/robots': 'foxglove.PointCloud',
      '/world': 'foxglove.SceneUpdate',
      '/swarm/metrics': 'swarmpilot.SwarmMetrics',
      '/swarm/events': 'swarmpilot.Event',
    };
    for (const [topic, schemaName] of Object.entries(expected)) {
      const channel = fox.seen.channels.get(topic);
      assert.equal(channel?.schemaName, schemaName, topic);
      assert.equal(channel.encoding, 'json');
      assert.equal(channel.schemaEncoding, 'jsonschema');
      assert.equal(typeof JSON.parse(channel.schema), 'object');
    }
    const cloudSchema = JSON.parse(fox.seen.channels.get('/swarm/robots').schema);
    assert.equal(cloudSchema.properties.data.contentEncoding, 'base64');

    for (const topic of Object.keys(expected)) fox.subscribe(topic);
    await waitFor('40 robot messages', () => fox.messages('/swarm/robots').length >= 40);

    // Every robots message: frame world, the five float32 fields, timestamp = tick x dt.
    const mission = await (await fetch(`${server.url}api/missions/1`)).json();
    let compared = 0;
    for (const { timestamp, json: cloud } of fox.messages('/swarm/robots')) {
      assert.equal(cloud.frame_id, 'world');
      assert.equal(cloud.point_stride, 20);
      assert.deepEqual(cloud.fields.map((f) => [f.name, f.offset, f.type]),
        [['x', 0, 7], ['y', 4, 7], ['heading', 8, 7], ['mu', 12, 7], ['link', 16, 7]]);
      assert.equal(nsOf(cloud.timestamp), timestamp);
      const tick = Math.round((Number(timestamp) / 1e9) * 30);
      assert.equal(timestamp, BigInt(Math.round((tick / 30) * 1e9)));
      const frame = native.seen.frames.get(tick);
      if (!frame) continue;
      const robots = decodeCloud(cloud);
      assert.equal(robots.length, frame.count);
      // The point cloud is the full-precision state; the native frame quantises it to 16 bits.
      const stepX = (frame.bounds[2] - frame.bounds[0]) / 65535;
      const stepY = (frame.bounds[3] - frame.bounds[1]) / 65535;
      robots.forEach((r, i) => {
        assert.ok(Math.abs(r.x - frame.x[i]) <= stepX, `tick ${tick} robot ${i} x ${r.x} vs ${frame.x[i]}`);
        assert.ok(Math.abs(r.y - frame.y[i]) <= stepY, `tick ${tick} robot ${i} y`);
        assert.ok(angleGap(r.heading, frame.heading[i]) <= (2 * Math.PI) / 65536 + 1e-6, `robot ${i} heading`);
        assert.ok(Math.abs(r.mu - frame.mu[i]) <= frame.muMax / 255 + 1e-6, `robot ${i} mu`);
        assert.equal(r.link, (frame.flags[i] & 1) ? 0 : 1);
      });
      compared += 1;
    }
    assert.ok(compared >= 20, `only ${compared} ticks in both streams`);

    // The time capability: binary time messages on the same clock, one per tick.
    assert.ok(fox.seen.times.length >= 40);
    const lastCloud = fox.messages('/swarm/robots').at(-1).timestamp;
    assert.ok(fox.seen.times.includes(lastCloud));

    // Metrics for Plot panels, on the same clock.
    const m = fox.messages('/swarm/metrics').at(-1);
    assert.equal(m.timestamp, BigInt(Math.round((m.json.tick / 30) * 1e9)));
    assert.ok(m.json.polarization >= 0 && m.json.polarization <= 1);
    assert.ok(m.json.largest_group_fraction > 0 && m.json.largest_group_fraction <= 1);
    for (const { json: sample } of fox.messages('/swarm/metrics')) {
      const age = sample.tick - sample.largest_group_tick;
      assert.ok(age >= 0 && age < 10, `largest group of tick ${sample.largest_group_tick} at ${sample.tick}`);
    }
    assert.ok(m.json.min_mu <= m.json.mean_mu);
    assert.equal(m.json.pilot, null);

    // The world, once, on subscribe: the scenario's goal box and obstacles as lines.
    const [world] = fox.messages('/world');
    const byId = Object.fromEntries(world.json.entities.map((e) => [e.id, e]));
    assert.deepEqual(Object.keys(byId).sort(), ['goal', 'obstacles', 'route', 'walls']);
    const scenario = mission.scenario_json;
    const corners = (points) => [points[0].x, points[0].y, points[2].x, points[2].y];
    assert.deepEqual(corners(byId.goal.lines[0].points), scenario.goal.box);
    assert.deepEqual(corners(byId.walls.lines[0].points), scenario.world.bounds);
    assert.equal(byId.walls.lines[1].points.length, 2 * scenario.world.walls.length);
    assert.equal(byId.obstacles.lines.length, (scenario.world.obstacles ?? []).length);
    assert.deepEqual(byId.route.lines[0].points.map((p) => [p.x, p.y]),
      scenario.route.map((w) => (Array.isArray(w) ? [w[0], w[1]] : w.at)));

    // The newer subprotocol name is answered in kind; no subprotocol keeps the native protocol.
    const sdk = await connectFoxglove(wsUrl(server), ['foxglove.sdk.v1']);
    assert.equal(sdk.ws.protocol, 'foxglove.sdk.v1');
    assert.equal(native.ws.protocol, '');
    assert.equal(await metric(server, 'swarmpilot_clients{protocol="foxglove",role="observer"}'), 2);
    assert.equal(await metric(server, 'swarmpilot_clients{protocol="native",role="observer"}'), 1);
    assert.ok(await metric(server, 'swarmpilot_frames_sent_total{protocol="foxglove"}') >= 40);
    sdk.close();
  } finally {
    fox.close();
    native.close();
    await server.stop();
  }
});

test('an operator steers through clientPublish; an observer that publishes changes nothing', async () => {
  const server = await startServer(['--scenario', steeringScenario()]);
  const native = await nativeClient(server);
  const observer = await connectFoxglove(wsUrl(server));
  const operator = await connectFoxglove(wsUrl(server, `?token=${TEST_TOKEN}`));
  const command = { topic: '/swarm/command', encoding: 'json', schemaName: 'swarmpilot.ManualCommand' };
  const left = new TextEncoder().encode(JSON.stringify({ d_angle_deg: 4.5 }));
  const meanHeading = () => {
    const frame = native.seen.frames.get(Math.max(...native.seen.frames.keys()));
    return circularMeanDeg(Array.from(frame.heading));
  };
  try {
    assert.deepEqual(observer.seen.serverInfo.capabilities, ['time']);
    assert.deepEqual(operator.seen.serverInfo.capabilities, ['time', 'clientPublish']);

    // The observer publishes anyway: told so, and the swarm does not turn.
    const sneaky = observer.client.advertise(command);
    await publishAt15Hz(observer.client, sneaky, left, 20);
    await waitFor('the observer\'s warnings', () => observer.seen.statuses.length >= 21);
    assert.ok(observer.seen.statuses.every((s) => s.level === 1 && /operator token/.test(s.message)));
    assert.ok(Math.abs(meanHeading()) < 2, `heading ${meanHeading()}`);
    assert.equal(native.seen.presence.pilot, null);

    // The operator: its first command takes the free seat; 2 s of left commands at 15 Hz.
    operator.subscribe('/swarm/events');
    operator.subscribe('/swarm/robots');
    operator.subscribe('/swarm/metrics');
    const channel = operator.client.advertise(command);
    await publishAt15Hz(operator.client, channel, left, 30);
    await sleep(500);
    assert.deepEqual(operator.seen.statuses, []);
    const turned = meanHeading();
    assert.ok(turned > 40, `the swarm turned ${turned} degrees`);
    const pilot = native.seen.presence.pilot;
    const entry = native.seen.presence.clients.find((c) => c.id === pilot);
    assert.match(entry.name, /^foxglove operator/);
    assert.equal(entry.role, 'operator');
    const events = operator.messages('/swarm/events').map((e) => e.json);
    assert.ok(events.some((e) => e.kind === 'take_control' && e.pilot === pilot));
    assert.equal(operator.messages('/swarm/metrics').at(-1).json.pilot, pilot);
    const cloud = decodeCloud(operator.messages('/swarm/robots').at(-1).json);
    assert.ok(circularMeanDeg(cloud.map((r) => r.heading)) > 40);
    assert.equal(await metric(server, 'swarmpilot_clients{protocol="foxglove",role="operator"}'), 1);

    // A native operator takes the seat: the Foxglove operator's commands are refused now.
    const other = await nativeClient(server, { role: 'operator', name: 'console pilot' });
    other.send({ type: 'take_control' });
    await waitFor('the hand-over', () => native.seen.presence.pilot === other.seen.welcome.client_id);
    const before = meanHeading();
    await publishAt15Hz(operator.client, channel, left, 10);
    await waitFor('the refusals', () => operator.seen.statuses.length >= 10);
    assert.ok(operator.seen.statuses.every((s) => s.level === 1 && /holds the pilot seat/.test(s.message)));
    await sleep(300);
    assert.ok(Math.abs(meanHeading() - before) < 3, `heading moved from ${before} to ${meanHeading()}`);
    other.close();
  } finally {
    observer.close();
    operator.close();
    native.close();
    await server.stop();
  }
});
