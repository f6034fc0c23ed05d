// A recorded session exported as MCAP, read back with MCAP's own library (@mcap/core's indexed
// reader, zstd by fzstd): channels, schemas, statistics, metadata, seeking by time, and robots
// equal to the CSV export's at the same ticks.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { execFile } from 'node:child_process';
import { open, readFile } from 'node:fs/promises';
import { join } from 'node:path';
import { promisify } from 'node:util';
import { scratchDir, startServer, steeringScenario, TEST_TOKEN } from '../harness.mjs';
import { decodeCloud, openMcap, sleep, WebSocket, wsUrl } from './peers.mjs';

const run = promisify(execFile);
const TICKS = 1800;  // one minute at 30 Hz

async function collect(iterable) {
  const out = [];
  for await (const item of iterable) out.push(item);
  return out;
}

// A pilot that steers for a while and cuts one robot's link, so that the session has commands
// and events to export.
async function pilotSession(server) {
  const ws = new WebSocket(wsUrl(server));
  await new Promise((resolve, reject) => { ws.once('open', resolve); ws.once('error', reject); });
  const send = (m) => ws.send(JSON.stringify(m));
  send({ type: 'hello', role: 'operator', token: TEST_TOKEN, name: 'mcap pilot' });
  send({ type: 'take_control' });
  await sleep(200);
  for (let seq = 1; seq <= 20; seq += 1) {
    send({ type: 'command', seq, d_angle_deg: 3, d_speed: 0.01 });
    await sleep(70);
  }
  send({ type: 'set_links', robots: [3], up: false });
  return ws;
}

test('an exported one-minute session opens in @mcap/core, seeks by time and holds the CSV export\'s robots', { timeout: 180000 }, async () => {
  const dir = scratchDir('mcap');
  const server = await startServer(['--scenario', steeringScenario()], { dir });
  let pilot;
  try {
    pilot = await pilotSession(server);
    const tickNow = async () => (await (await fetch(`${server.url}api/missions/1`)).json()).tick;
    while ((await tickNow()) < TICKS + 30) await sleep(500);

    // Over HTTP, while the session is still being recorded.
    const response = await fetch(`${server.url}api/sessions/1/export.mcap?every=10`);
    assert.equal(response.status, 200);
    assert.match(response.headers.get('content-disposition'), /session-1\.mcap/);
    const live = await openMcap(new Uint8Array(await response.arrayBuffer()));
    assert.ok(live.statistics.messageCount > 180n);
    // The pilot leaves, and the server has seen it go (a stop right after the close could come
    // first) before it stops: the recording ends with a free seat.
    pilot.close();
    const seated = async () => (await (await fetch(`${server.url}api/missions/1`)).json()).pilot;
    while ((await seated()) !== null) await sleep(100);
  } finally {
    await server.stop();
  }

  // From the command line, after the server stopped: every tick, and the CSV every 30.
  const bin = process.env.SWARMPILOT_BIN;
  const db = join(dir, 'test.db');
  const mcapPath = join(dir, 'session-1.mcap');
  const csvPath = join(dir, 'session-1.csv');
  const exported = await run(bin, ['sessions', '--db', db, 'export', '1', '--format', 'mcap', '--out', mcapPath]);
  assert.match(exported.stderr, /export: tick 1000 of \d+/);  // progress on stderr
  await run(bin, ['sessions', '--db', db, 'export', '1', '--every', '30', '--out', csvPath]);
  const session = JSON.parse((await run(bin, ['sessions', '--db', db, 'show', '1'])).stdout);

  const handle = await open(mcapPath);
  try {
    const reader = await openMcap(handle);
    const topics = [...reader.channelsById.values()].map((c) => c.topic).sort();
    assert.deepEqual(topics, ['/swarm/commands', '/swarm/events', '/swarm/metrics', '/swarm/robots', '/world']);
    const schemaOf = (topic) => {
      const channel = [...reader.channelsById.values()].find((c) => c.topic === topic);
      assert.equal(channel.messageEncoding, 'json');
      const schema = reader.schemasById.get(channel.schemaId);
      assert.equal(schema.encoding, 'jsonschema');
      JSON.parse(new TextDecoder().decode(schema.data));
      return schema.name;
    };
    assert.equal(schemaOf('/swarm/robots'), 'foxglove.PointCloud');
    assert.equal(schemaOf('/world'), 'foxglove.SceneUpdate');
    assert.equal(schemaOf('/swarm/metrics'), 'swarmpilot.SwarmMetrics');

    // Seekable: several chunks, each indexed, and statistics that add up.
    assert.ok(reader.chunkIndexes.length >= 2, `${reader.chunkIndexes.length} chunks`);
    const stats = reader.statistics;
    const perChannel = [...stats.channelMessageCounts.values()].reduce((a, b) => a + b, 0n);
    assert.equal(stats.messageCount, perChannel);
    const robotsChannel = [...reader.channelsById.values()].find((c) => c.topic === '/swarm/robots').id;
    const lastTick = session.last_tick;
    assert.ok(lastTick >= TICKS);
    assert.equal(stats.channelMessageCounts.get(robotsChannel), BigInt(lastTick + 1));

    // Log time is simulation time: one second from 30 s holds ticks 900 .. 930.
    const second = await collect(reader.readMessages({
      startTime: 30_000_000_000n, endTime: 31_000_000_000n, topics: ['/swarm/robots'],
    }));
    assert.equal(second.length, 31);
    second.forEach((m, k) => assert.equal(m.logTime, BigInt(Math.round(((900 + k) / 30) * 1e9))));
    const end = await collect(reader.readMessages({ startTime: BigInt(Math.round((lastTick / 30) * 1e9)) }));
    assert.ok(end.some((m) => reader.channelsById.get(m.channelId).topic === '/swarm/robots'));

    // The session's inputs, as JSON channels.
    const byTopic = async (topic) => (await collect(reader.readMessages({ topics: [topic] })))
      .map((m) => JSON.parse(new TextDecoder().decode(m.data)));
    const commands = await byTopic('/swarm/commands');
    assert.equal(commands.length, 20);
    assert.ok(commands.every((c) => c.d_angle_deg === 3 && c.client.endsWith('mcap pilot')));
    const events = (await byTopic('/swarm/events')).map((e) => e.kind);
    assert.ok(events.includes('take_control') && events.includes('links'), events.join(' '));
    // The seat as the recording had it: the pilot's id while it steered, free once it left.
    const metrics = await byTopic('/swarm/metrics');
    assert.equal(typeof metrics.find((m) => m.tick === 300).pilot, 'number');
    assert.equal(metrics.at(-1).pilot, null);
    assert.ok(metrics.every((m) => m.largest_group_tick === m.tick));  // exact in a file

    // Metadata: scenario, seed, the recording build.
    const [meta] = await collect(reader.readMetadata({ name: 'swarmpilot' }));
    assert.equal(JSON.parse(meta.metadata.get('scenario')).name, 'steering');
    assert.equal(meta.metadata.get('seed'), '1');
    assert.equal(meta.metadata.get('recorded_by'), session.build_id);

    // The robots equal the CSV export's at the same ticks, to float32.
    const csv = new Map();
    for (const line of (await readFile(csvPath, 'utf8')).trim().split('\n').slice(1)) {
      const [tick, robot, x, y, heading, , mu, link] = line.split(',').map(Number);
      if (!csv.has(tick)) csv.set(tick, []);
      csv.get(tick)[robot] = { x, y, heading, mu, link };
    }
    let ticksCompared = 0;
    for await (const m of reader.readMessages({ topics: ['/swarm/robots'] })) {
      const tick = Math.round((Number(m.logTime) / 1e9) * 30);
      const rows = csv.get(tick);
      if (!rows) continue;
      const robots = decodeCloud(JSON.parse(new TextDecoder().decode(m.data)));
      assert.equal(robots.length, rows.length);
      robots.forEach((r, i) => {
        const want = rows[i];
        assert.equal(r.x, Math.fround(want.x), `tick ${tick} robot ${i} x`);
        assert.equal(r.y, Math.fround(want.y), `tick ${tick} robot ${i} y`);
        assert.equal(r.heading, Math.fround(want.heading), `tick ${tick} robot ${i} heading`);
        assert.equal(r.mu, Math.fround(want.mu), `tick ${tick} robot ${i} mu`);
        assert.equal(r.link, want.link);
      });
      ticksCompared += 1;
    }
    assert.equal(ticksCompared, csv.size);
    assert.ok(ticksCompared >= 61);
  } finally {
    await handle.close();
  }
});
