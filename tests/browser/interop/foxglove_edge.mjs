// The Foxglove WebSocket protocol through an edge of a cluster, tried with Foxglove's own client
// library (@foxglove/ws-protocol's FoxgloveClient): a client of the edge gets what a client of
// the node gets, tick for tick; an operator steers through the edge with the node's token, which
// the node checks; the node's going away is said and the socket closed.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { startEdge, startNats, startServer, steeringScenario, TEST_TOKEN } from '../harness.mjs';
import { circularMeanDeg, connectFoxglove, decodeCloud, publishAt15Hz, sleep, waitFor, WebSocket, wsUrl } from './peers.mjs';

// The HTTP status an upgrade offering the Foxglove subprotocol gets, and the body's first line.
function upgradeRefusal(url) {
  return new Promise((resolve, reject) => {
    const ws = new WebSocket(url, ['foxglove.websocket.v1']);
    ws.on('open', () => { ws.close(); reject(new Error(`${url} was upgraded`)); });
    ws.on('unexpected-response', (_request, response) => {
      let body = '';
      response.on('data', (chunk) => { body += chunk; });
      response.on('end', () => resolve({ status: response.statusCode, body: body.trim() }));
    });
    ws.on('error', () => {});
  });
}

const byTimestamp = (messages) => new Map(messages.map((m) => [m.timestamp, m.json]));

test('FoxgloveClient through an edge: the node\'s ticks and world, steering with the node\'s token', async () => {
  const nats = await startNats();
  const node = await startServer(['--nats', nats.url, '--node-name', 'node-a', '--scenario', steeringScenario()]);
  const edge = await startEdge(nats.url);
  for (let i = 0; i < 50; i += 1) {
    if ((await (await fetch(`${edge.url}api/missions`)).json()).length === 1) break;
    await sleep(100);
  }
  const clients = [];
  try {
    // Refused before the upgrade, by the node's rules and in its words.
    assert.deepEqual(await upgradeRefusal(wsUrl(edge, '?token=wrong')), { status: 403, body: 'token: not the operator token' });
    assert.deepEqual(await upgradeRefusal(wsUrl(edge, '?mission=7')), { status: 404, body: 'mission: no mission 7' });

    const direct = await connectFoxglove(wsUrl(node));
    const viaEdge = await connectFoxglove(wsUrl(edge));
    clients.push(direct, viaEdge);
    assert.equal(viaEdge.ws.protocol, 'foxglove.websocket.v1');
    assert.deepEqual(viaEdge.seen.serverInfo.capabilities, ['time']);
    assert.deepEqual(viaEdge.seen.serverInfo.metadata, direct.seen.serverInfo.metadata);
    const channels = (c) => [...c.seen.channels.values()].map(({ topic, schemaName, schema }) => ({ topic, schemaName, schema }));
    assert.deepEqual(channels(viaEdge), channels(direct));

    for (const c of [direct, viaEdge]) for (const topic of ['/swarm/robots', '/swarm/metrics', '/world']) c.subscribe(topic);
    await waitFor('40 robot messages through the edge', () => viaEdge.messages('/swarm/robots').length >= 40);
    // Tick for tick the same point clouds and metrics as the node's own client.
    const directClouds = byTimestamp(direct.messages('/swarm/robots'));
    const directMetrics = byTimestamp(direct.messages('/swarm/metrics'));
    let same = 0;
    for (const { timestamp, json } of viaEdge.messages('/swarm/robots')) {
      if (!directClouds.has(timestamp)) continue;
      assert.deepEqual(json, directClouds.get(timestamp), `robots at ${timestamp}`);
      same += 1;
    }
    assert.ok(same >= 20, `only ${same} ticks in both streams`);
    for (const { timestamp, json } of viaEdge.messages('/swarm/metrics')) {
      if (directMetrics.has(timestamp)) assert.deepEqual(json, directMetrics.get(timestamp), `metrics at ${timestamp}`);
    }
    assert.ok(viaEdge.seen.times.length >= 40);
    // The world, from the scenario the node sent: the same entities.
    const entities = (c) => c.messages('/world')[0].json.entities.map(({ id, lines }) => ({ id, lines }));
    assert.deepEqual(entities(viaEdge), entities(direct));
    // Stamped with a tick's simulation time through the edge as on the node, never with 0.
    for (const c of [direct, viaEdge]) {
      const stamp = c.messages('/world')[0].timestamp;
      assert.ok(stamp > 0n, `/world stamped ${stamp}`);
      assert.ok(c.messages('/swarm/robots').some((m) => m.timestamp === stamp), `/world at ${stamp}, no tick then`);
    }

    // An observer of the edge that publishes is told no; an operator of the edge steers.
    const command = { topic: '/swarm/command', encoding: 'json', schemaName: 'swarmpilot.ManualCommand' };
    const left = new TextEncoder().encode(JSON.stringify({ d_angle_deg: 4.5 }));
    const sneaky = viaEdge.client.advertise(command);
    viaEdge.client.sendMessage(sneaky, left);
    await waitFor('the observer\'s warning', () => viaEdge.seen.statuses.length >= 1);
    assert.match(viaEdge.seen.statuses[0].message, /operator token/);
    const operator = await connectFoxglove(wsUrl(edge, `?token=${TEST_TOKEN}`));
    clients.push(operator);
    assert.deepEqual(operator.seen.serverInfo.capabilities, ['time', 'clientPublish']);
    operator.subscribe('/swarm/events');
    const channel = operator.client.advertise(command);
    await publishAt15Hz(operator.client, channel, left, 30);
    await sleep(500);
    assert.deepEqual(operator.seen.statuses, []);
    const cloud = decodeCloud(direct.messages('/swarm/robots').at(-1).json);
    const turned = circularMeanDeg(cloud.map((r) => r.heading));
    console.log(`through the edge, a Foxglove operator turned the swarm by ${turned.toFixed(1)} degrees`);
    assert.ok(turned > 40, `the swarm turned ${turned} degrees`);
    const taken = operator.messages('/swarm/events').map((e) => e.json).find((e) => e.kind === 'take_control');
    assert.ok(taken, 'no take_control event through the edge');
    assert.match(taken.name, /^foxglove operator/);
    assert.equal(direct.messages('/swarm/metrics').at(-1).json.pilot, taken.pilot);

    // A paused mission sends no ticks: a client that joins through the edge then still sees
    // it at once, at the paused tick, world and robots, as a client of the node does.
    const pilot = new WebSocket(wsUrl(node));
    await new Promise((resolve) => pilot.on('open', resolve));
    const events = [];
    pilot.on('message', (data, binary) => { if (!binary) events.push(JSON.parse(data.toString())); });
    pilot.send(JSON.stringify({ type: 'hello', role: 'operator', name: 'pauser', token: TEST_TOKEN }));
    await waitFor('the welcome', () => events.some((m) => m.type === 'welcome'));
    pilot.send(JSON.stringify({ type: 'take_control' }));
    await waitFor('the seat', () => events.some((m) => m.type === 'event' && m.kind === 'take_control' && m.name === 'pauser'));
    pilot.send(JSON.stringify({ type: 'mission', action: 'pause' }));
    await waitFor('the pause', () => events.some((m) => m.type === 'event' && m.kind === 'pause'));
    await sleep(500);
    const pausedAt = direct.messages('/swarm/robots').at(-1).timestamp;
    const late = await connectFoxglove(wsUrl(edge));
    clients.push(late);
    late.subscribe('/world');
    late.subscribe('/swarm/robots');
    await waitFor('the world of a paused mission through the edge', () => late.messages('/world').length > 0);
    await waitFor('its robots', () => late.messages('/swarm/robots').length > 0);
    assert.equal(late.messages('/world')[0].timestamp, pausedAt);
    assert.deepEqual(late.messages('/swarm/robots')[0].json, direct.messages('/swarm/robots').at(-1).json);
    pilot.close();

    // The node stops: the edge's Foxglove clients are told and let go (1001).
    const closed = new Promise((resolve) => viaEdge.ws.on('close', (code) => resolve(code)));
    await node.stop();
    assert.equal(await closed, 1001);
    assert.match(viaEdge.seen.statuses.at(-1).message, /node node-a stopped/);
  } finally {
    for (const c of clients) c.close();
    await edge.stop();
    await node.stop();
    await nats.stop();
  }
});
