// The console through an edge of a cluster: nats-server, a node (`serve --nats`) and an edge
// (`swarmpilot edge`), Debian's Chromium on the edge's URL only. What the user sees must be what
// a node's own console shows: the mission list, the moving swarm, steering with the node's token.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { join } from 'node:path';
import { artifactsDir, launchBrowser, startEdge, startNats, startServer, steeringScenario } from './harness.mjs';
import { decodeFrame } from '../../web/js/proto.js';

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
    await browser.close();
    await edge.stop();
    await node.stop();
    await nats.stop();
  }
});
