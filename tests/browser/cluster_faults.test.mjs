// The console in a cluster under faults, as its users see it: a node that crashes and comes back,
// an edge that dies during a replay. nats-server, a node and edges as real processes; Debian's
// Chromium on an edge's URL only.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { mkdtempSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { launchBrowser, startEdge, startNats, startServer } from './harness.mjs';
import { decodeFrame } from '../../web/js/proto.js';

// Resolves once `ready()` is truthy, polled every 100 ms; rejects with `what` after `ms`.
async function until(ready, what, ms = 10000) {
  const deadline = Date.now() + ms;
  while (!(await ready())) {
    if (Date.now() > deadline) throw new Error(`not within ${ms} ms: ${what}`);
    await new Promise((r) => setTimeout(r, 100));
  }
}

const missionsOn = async (server) => (await fetch(`${server.url}api/missions`)).json();

// Every state frame the page receives: its tick and the socket's URL.
function recordFrames(page) {
  const frames = [];
  page.on('websocket', (ws) => ws.on('framereceived', ({ payload }) => {
    if (typeof payload !== 'string') frames.push({ tick: decodeFrame(payload).tick, url: ws.url(), at: Date.now() });
  }));
  return frames;
}

test('a console on an edge is live again, without a reload, once its crashed node is back', async () => {
  const dir = mkdtempSync(join(tmpdir(), 'swarmpilot-browser-crash-'));
  const nats = await startNats();
  const nodeArgs = ['--nats', nats.url, '--node-name', 'node-a', '--scenario', 'open_field'];
  let node = await startServer(nodeArgs, { dir });
  const edge = await startEdge(nats.url, ['--edge-name', 'edge-one']);
  const browser = await launchBrowser();
  try {
    await until(async () => (await missionsOn(edge)).length === 1, 'the edge lists the mission');
    const page = await browser.context.newPage();
    const frames = recordFrames(page);
    await page.goto(`${edge.url}#/live/1`);
    await page.locator('#connection[data-state="live"]').waitFor();
    await until(() => frames.length > 30, 'a second of frames');

    await node.stop('SIGKILL');
    const killedAt = Date.now();
    await page.locator('#connection[data-state="reconnecting"]').waitFor({ timeout: 10000 });
    node = await startServer(nodeArgs, { dir });
    const restartedAt = Date.now();
    await page.locator('#connection[data-state="live"]').waitFor({ timeout: 20000 });
    const liveAfterMs = Date.now() - restartedAt;
    await until(() => frames.filter((f) => f.at > restartedAt).length > 30, 'a second of frames from the restarted node');
    const fresh = frames.filter((f) => f.at > restartedAt);
    console.log(`node killed: down ${restartedAt - killedAt} ms; the console was live ${liveAfterMs} ms after the restart`);
    assert.ok(fresh.length > 10, `${fresh.length} frames after the restart`);
    assert.ok(fresh.at(-1).tick > fresh[0].tick, 'the restarted mission moves');
    assert.equal(await page.evaluate(() => performance.getEntriesByType('navigation').length), 1, 'the page was reloaded');
  } finally {
    await browser.close();
    await edge.stop();
    await node.stop();
    await nats.stop();
    rmSync(dir, { recursive: true, force: true });
  }
});

test('a replay whose edge dies moves to the next edge and resumes at the tick it showed', async () => {
  const nats = await startNats();
  const node = await startServer(['--nats', nats.url, '--node-name', 'node-a', '--scenario', 'open_field']);
  const edge1 = await startEdge(nats.url, ['--edge-name', 'edge-one']);
  const edge2 = await startEdge(nats.url, ['--edge-name', 'edge-two']);
  const browser = await launchBrowser();
  try {
    await until(async () => (await missionsOn(edge1)).length === 1 &&
      (await (await fetch(`${edge1.url}api/edges`)).json()).length === 2, 'both edges known');
    await new Promise((r) => setTimeout(r, 3000)); // three seconds of session 1 recorded
    const page = await browser.context.newPage();
    const frames = recordFrames(page);
    await page.goto(`${edge1.url}#/review/1`);
    await page.locator('#connection[data-state="replay"]').waitFor();
    await page.waitForTimeout(2000); // the page's ring has learnt of edge two
    await page.evaluate(() => window.swarmpilot.replay('seek', { tick: 61 }));
    await until(() => page.evaluate(() => window.swarmpilot.shownTick === 61), 'the replay shows tick 61');

    const killedAt = Date.now();
    await edge1.stop('SIGKILL');
    await page.locator('#connection', { hasText: 'via edge-two' }).waitFor({ timeout: 15000 });
    await page.locator('#connection[data-state="replay"]').waitFor({ timeout: 15000 });
    await until(() => frames.some((f) => f.at > killedAt && f.url.includes(`:${edge2.port}/`) && f.tick === 61),
      'tick 61 again through edge two');
    await page.waitForTimeout(500);
    const shown = await page.evaluate(() => window.swarmpilot.shownTick);
    console.log(`edge one killed during the replay: tick ${shown} shown again through edge two after ${Date.now() - killedAt} ms`);
    assert.equal(shown, 61, 'the replay did not stay at the tick it showed');
  } finally {
    await browser.close();
    await edge2.stop();
    await edge1.stop();
    await node.stop();
    await nats.stop();
  }
});
