// Click-to-go: the pilot clicks a point of the map and the console steers the swarm there with
// ordinary commands, no key pressed; any manual input cancels it. The target is recorded.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { join } from 'node:path';
import { artifactsDir, launchBrowser, startServer } from './harness.mjs';

const centroid = (page) => page.evaluate(() => {
  const s = window.swarmpilot.frame.summary;
  return [s.centroidX, s.centroidY];
});

async function clickWorld(page, [x, y]) {
  const at = await page.evaluate(([wx, wy]) => {
    const [sx, sy] = window.swarmpilot.map.toScreen(wx, wy);
    return { x: sx, y: sy };
  }, [x, y]);
  await page.locator('#map').click({ position: at });
}

test('click-to-go brings the open field swarm within 2 m of the point with no key; an arrow key cancels it', async () => {
  const server = await startServer(['--scenario', 'open_field']);
  const browser = await launchBrowser();
  try {
    const page = await browser.context.newPage();
    await page.setViewportSize({ width: 1440, height: 900 });
    const errors = [];
    page.on('pageerror', (e) => errors.push(e.message));
    page.on('dialog', (d) => d.accept()); // the reset asks first
    await page.goto(server.operatorUrl('#/live/1'));
    await page.locator('#take-control').click();
    await page.locator('#role-badge', { hasText: 'pilot' }).waitFor();
    await page.waitForFunction(() => window.swarmpilot?.frame?.tick > 30);
    // A point 12 m from the swarm, across the field from where it started.
    const [cx, cy] = await centroid(page);
    const target = [Math.min(50, cx + 10), Math.min(50, cy + 7)];
    await clickWorld(page, target);
    await page.waitForFunction(() => window.swarmpilot.map.goTarget !== null);
    // Until the assist says it arrived: the swarm's closest approach, and its track to show.
    let closest = Infinity;
    const track = [];
    const deadline = Date.now() + 90000;
    for (;;) {
      const [x, y] = await centroid(page);
      const d = Math.hypot(x - target[0], y - target[1]);
      closest = Math.min(closest, d);
      track.push(d.toFixed(1));
      if (track.length === 12) await page.screenshot({ path: join(artifactsDir, 'console-click-to-go.png') });
      const going = await page.evaluate(() => window.swarmpilot.map.goTarget !== null);
      if (!going || Date.now() > deadline) break;
      await page.waitForTimeout(250);
    }
    const trace = `distance every 0.25 s: ${track.slice(-40).join(' ')}`;
    assert.ok(closest <= 2, `the centroid came no closer than ${closest.toFixed(2)} m; ${trace}`);
    assert.equal(await page.evaluate(() => window.swarmpilot.map.goTarget), null, `the assist never said it arrived; ${trace}`);

    // Go again, steer a while, then press an arrow key: the assist stops at once. Each arrow.
    const arrows = ['ArrowLeft', 'ArrowUp', 'ArrowRight', 'ArrowDown'];
    for (const key of arrows) {
      const [x2, y2] = await centroid(page);
      await clickWorld(page, [Math.max(5, x2 - 15), Math.max(5, y2 - 10)]);
      await page.waitForFunction(() => window.swarmpilot.map.goTarget !== null);
      await page.waitForTimeout(700); // steering, far from there
      assert.notEqual(await page.evaluate(() => window.swarmpilot.map.goTarget), null);
      await page.keyboard.down(key);
      await page.waitForTimeout(150);
      await page.keyboard.up(key);
      await page.waitForFunction(() => window.swarmpilot.map.goTarget === null, null, { timeout: 2000 });
    }

    // The recorder writes in batches: wait for the last event to be stored.
    const expected = ['start', 'arrived', ...arrows.flatMap(() => ['start', 'cancelled'])];
    let session;
    let events = [];
    for (let k = 0; k < 50 && events.length < expected.length; k += 1) {
      session = await (await fetch(`${server.url}api/sessions/1`)).json();
      events = session.events.filter((e) => e.kind === 'go_to');
      if (events.length < expected.length) await page.waitForTimeout(100);
    }
    assert.deepEqual(events.map((e) => e.payload.reason ?? 'start'), expected);
    assert.ok(Math.abs(events[0].payload.target[0] - target[0]) < 0.5, 'the recorded target is where the pilot clicked');
    // On its way the server got ordinary heading commands, within a key's step.
    const steered = session.commands.filter((c) => c.tick > events[0].tick && c.tick <= events[1].tick);
    assert.ok(steered.length > 10, `only ${steered.length} commands steered the swarm there`);
    for (const c of steered) {
      assert.ok(Math.abs(c.d_angle_deg) <= 3 && c.d_speed === 0 && c.d_zones === 0, JSON.stringify(c));
    }

    // The review draws the target from the tick it was set until the tick it ended.
    await page.locator('#reset').click();
    const review = await browser.context.newPage();
    review.on('pageerror', (e) => errors.push(e.message));
    await review.goto(`${server.url}#/review/1`);
    await review.locator('#verify-badge[data-verified="true"]').waitFor({ timeout: 30000 });
    const targetAt = async (tick) => {
      await review.evaluate((t) => window.swarmpilot.replay('seek', { tick: t }), tick);
      await review.waitForFunction((t) => window.swarmpilot.frame?.tick === t, tick);
      return review.evaluate(() => window.swarmpilot.map.goTarget);
    };
    assert.equal(await targetAt(Math.max(0, events[0].tick - 1)), null);
    assert.deepEqual(await targetAt(Math.floor((events[0].tick + events[1].tick) / 2)), events[0].payload.target);
    assert.equal(await targetAt(events[1].tick), null);
    assert.deepEqual(await targetAt(events[2].tick), events[2].payload.target);
    assert.equal(await targetAt(events[3].tick + 1), null);
    assert.deepEqual(errors, []);
  } finally {
    await browser.close();
    await server.stop();
  }
});
