// The console through an edge of a cluster: nats-server, a node (`serve --nats`) and an edge
// (`swarmpilot edge`), Debian's Chromium on the edge's URL only. What the user sees must be what
// a node's own console shows: the mission list, the moving swarm, steering with the node's token.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { join } from 'node:path';
import { artifactsDir, launchBrowser, startEdge, startNats, startServer, steeringScenario } from './harness.mjs';
import { decodeFrame } from '../../web/js/proto.js';

// Closes the browser, then stops the processes in the order given (edges before nodes before
// NATS, so that none of them is left waiting for another).
async function stopAll(browser, ...processes) {
  await browser.close();
  for (const p of processes) await p.stop();
}

test('through an edge the console lists the node\'s mission, shows it moving and a pilot steers it', async () => {
  const nats = await startNats();
  const node = await startServer(['--nats', nats.url, '--node-name', 'node-a', '--scenario', steeringScenario()]);
  const edge = await startEdge(nats.url);
  const browser = await launchBrowser();
  try {
    const page = await browser.context.newPage();
    const errors = [];
    page.on('pageerror', (e) => errors.push(e.message));
    const frames = { last: null };
    page.on('websocket', (ws) => ws.on('framereceived', ({ payload }) => {
      if (typeof payload !== 'string') frames.last = decodeFrame(payload);
    }));
    // The edge learns of the node from its announcement, within a second or so.
    for (let i = 0; i < 50; i += 1) {
      const missions = await (await fetch(`${edge.url}api/missions`)).json();
      if (missions.length === 1) break;
      await new Promise((r) => setTimeout(r, 100));
    }
    await page.goto(edge.url);
    const mission = page.locator('#missions a[data-mission="1"]');
    await mission.waitFor();
    assert.match(await mission.innerText(), /steering/);
    await page.locator('#sessions a[data-session="1"]').waitFor(); // the node's store, relayed

    // The node's token, typed into the edge's operator URL: the node checks it.
    await page.goto(`${edge.url}?token=browser-test-operator-token#/live/1`);
    await page.locator('#take-control').click();
    await page.locator('#role-badge', { hasText: 'pilot' }).waitFor();
    const deadline = Date.now() + 10000;
    while (!frames.last && Date.now() < deadline) await page.waitForTimeout(100);
    assert.ok(frames.last, 'no frames through the edge');
    const before = frames.last.summary.meanHeading;
    await page.keyboard.down('ArrowLeft');
    await page.waitForTimeout(2500);
    await page.keyboard.up('ArrowLeft');
    await page.waitForTimeout(300);
    const turned = (Math.atan2(Math.sin(frames.last.summary.meanHeading - before),
      Math.cos(frames.last.summary.meanHeading - before)) * 180) / Math.PI;
    console.log(`through the edge, the mean heading turned by ${turned.toFixed(1)} degrees`);
    assert.ok(turned > 15, `the swarm turned by ${turned.toFixed(1)} degrees, not left`);
    const metrics = await (await fetch(`${node.url}metrics`)).text();
    const accepted = Number(metrics.match(/^swarmpilot_commands_accepted_total (\d+)$/m)[1]);
    assert.ok(accepted >= 20, `the node accepted ${accepted} commands`);
    await page.screenshot({ path: join(artifactsDir, 'console-through-edge.png') });
    assert.deepEqual(errors, []);
  } finally {
    await stopAll(browser, edge, node, nats);
  }
});

test('with two nodes the console tells their missions apart, and moves to another edge when its own dies', async () => {
  const nats = await startNats();
  const nodeA = await startServer(['--nats', nats.url, '--node-name', 'node-a', '--scenario', 'open_field']);
  const nodeB = await startServer(['--nats', nats.url, '--node-name', 'node-b', '--scenario', 'zigzag']);
  const edge1 = await startEdge(nats.url, ['--edge-name', 'edge-one']);
  const edge2 = await startEdge(nats.url, ['--edge-name', 'edge-two']);
  const browser = await launchBrowser();
  try {
    for (let i = 0; i < 50; i += 1) {
      const [missions, edges] = await Promise.all([
        fetch(`${edge1.url}api/missions`).then((r) => r.json()),
        fetch(`${edge1.url}api/edges`).then((r) => r.json()),
      ]);
      if (missions.length === 2 && edges.length === 2) break;
      await new Promise((r) => setTimeout(r, 100));
    }
    const page = await browser.context.newPage();
    const errors = [];
    page.on('pageerror', (e) => errors.push(e.message));
    const frames = { last: null, urls: new Set() };
    page.on('websocket', (ws) => {
      frames.urls.add(ws.url());
      ws.on('framereceived', ({ payload }) => {
        if (typeof payload !== 'string') frames.last = decodeFrame(payload);
      });
    });

    // Home: both nodes' missions, each a link naming its node; the sessions of the node chosen.
    await page.goto(edge1.url);
    await page.locator('#missions a[data-node="node-b"]').waitFor();
    assert.equal(await page.locator('#missions a[data-mission="1"]').count(), 2);
    assert.equal(await page.locator('#missions a[data-node="node-b"]').getAttribute('href'), '#/live/1@node-b');
    await page.locator('#sessions-node').selectOption('node-b');
    await page.locator('#sessions a[href="#/review/1@node-b"]').waitFor();

    // Node b's mission 1, through edge one, then through edge two once edge one is killed.
    await page.goto(`${edge1.url}#/live/1@node-b`);
    await page.locator('#crumbs', { hasText: 'zigzag' }).waitFor();
    await page.locator('#connection[data-state="live"]').waitFor();
    const deadline = Date.now() + 10000;
    while (!frames.last && Date.now() < deadline) await page.waitForTimeout(100);
    assert.ok(frames.last, 'no frames through edge one');
    await page.waitForTimeout(2000); // the page's ring has learnt of edge two
    const before = frames.last.tick;
    const killedAt = Date.now();
    await edge1.stop('SIGKILL');
    await page.locator('#connection', { hasText: 'via edge-two' }).waitFor({ timeout: 15000 });
    await page.locator('#connection[data-state="live"]').waitFor({ timeout: 15000 });
    const back = Date.now() - killedAt;
    const after = Date.now() + 5000;
    while (frames.last.tick <= before + 30 && Date.now() < after) await page.waitForTimeout(100);
    console.log(`edge one killed: the console was live again through edge two after ${back} ms`);
    assert.ok(frames.last.tick > before + 30, `frames stopped at tick ${frames.last.tick} (before: ${before})`);
    assert.ok([...frames.urls].some((u) => u.includes(`:${edge2.port}/ws`)), [...frames.urls].join(' '));
    assert.match(await page.locator('#crumbs').innerText(), /zigzag/);
    await page.screenshot({ path: join(artifactsDir, 'console-moved-to-edge-two.png') });
    assert.deepEqual(errors, []);
  } finally {
    await stopAll(browser, edge2, edge1, nodeB, nodeA, nats);
  }
});
