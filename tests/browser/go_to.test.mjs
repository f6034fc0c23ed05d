// Click-to-go: the pilot clicks a point of the map and the console steers the swarm there with
// ordinary commands, no key pressed; any manual input cancels it. The target is recorded.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { join } from 'node:path';
import { readFileSync, writeFileSync } from 'node:fs';
import { artifactsDir, launchBrowser, scratchDir, startServer } from './harness.mjs';

// The centroid click-to-go steers by: the main group's (the whole swarm's when it is one group).
const centroid = (page) => page.evaluate(() => {
  const { frame, goTo } = window.swarmpilot;
  const s = goTo.steered(frame);
  return [s.centroidX, s.centroidY];
});

async function clickWorld(page, [x, y]) {
  const at = await page.evaluate(([wx, wy]) => {
    const [sx, sy] = window.swarmpilot.map.toScreen(wx, wy);
    return { x: sx, y: sy };
  }, [x, y]);
  await page.locator('#map').click({ position: at });
}

// Until the assist says it arrived (or 90 s): the swarm's distances to the target every 0.25 s,
// and what the page showed then with what the assist predicted from it.
async function trackUntilArrived(page, target, screenshot) {
  const track = [];
  const samples = [];
  const deadline = Date.now() + 90000;
  for (;;) {
    const sample = await page.evaluate(() => {
      const { frame, goTo } = window.swarmpilot;
      const s = goTo.steered(frame);
      return { tick: frame.tick, x: s.centroidX, y: s.centroidY, heading: s.meanHeading, predicted: goTo.predicted(s) };
    });
    samples.push(sample);
    track.push(Math.hypot(sample.x - target[0], sample.y - target[1]));
    if (screenshot && track.length === 12) await page.screenshot({ path: join(artifactsDir, screenshot) });
    const going = await page.evaluate(() => window.swarmpilot.map.goTarget !== null);
    if (!going || Date.now() > deadline) break;
    await page.waitForTimeout(250);
  }
  const arrived = (await page.evaluate(() => window.swarmpilot.map.goTarget)) === null;
  const trace = `distance every 0.25 s: ${track.map((d) => d.toFixed(1)).join(' ')}`;
  return { closest: Math.min(...track), arrived, track, trace, samples };
}

async function becomePilot(page, url) {
  await page.setViewportSize({ width: 1440, height: 900 });
  await page.goto(url);
  await page.locator('#take-control').click();
  await page.locator('#role-badge', { hasText: 'pilot' }).waitFor();
  await page.waitForFunction(() => window.swarmpilot?.frame?.tick > 30);
}

test('click-to-go brings the open field swarm within 2 m of the point with no key; an arrow key cancels it', async () => {
  const server = await startServer(['--scenario', 'open_field']);
  const browser = await launchBrowser();
  try {
    const page = await browser.context.newPage();
    const errors = [];
    page.on('pageerror', (e) => errors.push(e.message));
    page.on('dialog', (d) => d.accept()); // the reset asks first
    await becomePilot(page, server.operatorUrl('#/live/1'));
    // A point 12 m from the swarm, across the field from where it started.
    const [cx, cy] = await centroid(page);
    const target = [Math.min(50, cx + 10), Math.min(50, cy + 7)];
    await clickWorld(page, target);
    await page.waitForFunction(() => window.swarmpilot.map.goTarget !== null);
    const { closest, arrived, trace } = await trackUntilArrived(page, target, 'console-click-to-go.png');
    assert.ok(closest <= 2, `the centroid came no closer than ${closest.toFixed(2)} m; ${trace}`);
    assert.ok(arrived, `the assist never said it arrived; ${trace}`);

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

// Through a radio with 1 s each way the frames are old and the commands late: steering by the
// frame alone overshoots (it passed at 1.6 m and swung out to 4.9 m when tried, and commanded
// about twice the turning). The assist steers by its prediction of the swarm 2 s on, which the
// frames 2 s later must bear out far better than the old frame itself would.
test('click-to-go through a radio with 1 s each way predicts the swarm 2 s on and arrives without looping back', async (t) => {
  const scenario = JSON.parse(readFileSync(new URL('../../sim/scenarios/open_field.json', import.meta.url), 'utf8'));
  scenario.control = { link: { base: [30, 30], uplink: { latency_ms: 1000 }, downlink: { latency_ms: 1000 } } };
  const path = join(scratchDir('scenario'), 'open_field_slow_radio.json');
  writeFileSync(path, JSON.stringify(scenario));
  const server = await startServer(['--scenario', path]);
  const browser = await launchBrowser();
  try {
    const page = await browser.context.newPage();
    const errors = [];
    page.on('pageerror', (e) => errors.push(e.message));
    await becomePilot(page, server.operatorUrl('#/live/1'));
    const [cx, cy] = await centroid(page);
    const target = [Math.min(50, cx + 10), Math.min(50, cy + 7)];
    await clickWorld(page, target);
    await page.waitForFunction(() => window.swarmpilot.map.goTarget !== null);
    const { closest, arrived, track, trace, samples } = await trackUntilArrived(page, target);
    assert.ok(closest <= 2 && arrived, `closest ${closest.toFixed(2)} m, arrived ${arrived}; ${trace}`);
    const near = track.findIndex((d) => d <= 4);
    assert.ok(track.slice(near).every((d) => d <= 4), `it swung out again; ${trace}`);

    // Each prediction against the frame of 2 s (60 ticks) later, beside the old frame's own guess
    // (which a console without the prediction steers by): the centroid's place and the heading.
    const wrap = (a) => Math.atan2(Math.sin(a), Math.cos(a));
    const angle = (a, b) => Math.abs(wrap(a - b));
    const error = { predicted: { m: 0, rad: 0 }, stale: { m: 0, rad: 0 } };
    const turns = { xy: 0, xx: 0 };
    let pairs = 0;
    for (const now of samples) {
      const later = samples.find((s) => Math.abs(s.tick - (now.tick + 60)) <= 4);
      if (!later) continue;
      pairs += 1;
      error.predicted.m += Math.hypot(now.predicted.x - later.x, now.predicted.y - later.y);
      error.predicted.rad += angle(now.predicted.heading, later.heading);
      error.stale.m += Math.hypot(now.x - later.x, now.y - later.y);
      error.stale.rad += angle(now.heading, later.heading);
      // The turn the assist counts on against the turn the later frame shows.
      const turn = { predicted: wrap(now.predicted.heading - now.heading), seen: wrap(later.heading - now.heading) };
      turns.xy += turn.predicted * turn.seen;
      turns.xx += turn.predicted * turn.predicted;
    }
    const mean = (e) => `${(e.m / pairs).toFixed(2)} m, ${(e.rad / pairs).toFixed(2)} rad`;
    const slope = turns.xy / turns.xx; // of the turn seen on the turn predicted, through 0
    const said = `mean error predicted ${mean(error.predicted)}; from the old frame ${mean(error.stale)}; ` +
      `turn seen = ${slope.toFixed(2)} x turn predicted`;
    t.diagnostic(`${said}; closest ${closest.toFixed(2)} m over ${pairs} pairs`);
    assert.ok(pairs > 20, `only ${pairs} samples 2 s apart`);
    assert.ok(error.predicted.m < 0.5 * error.stale.m, said);
    assert.ok(slope > 0.5 && slope < 1.5, said); // the turns on their way are counted, about right
    assert.deepEqual(errors, []);
  } finally {
    await browser.close();
    await server.stop();
  }
});
