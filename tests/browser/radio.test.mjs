// The radio in the console, for a scenario with a link model (control.link): the base station and
// its range on the map, the HUD's radio and reach, frames delayed by the downlink, and the
// predictive ghost that leads each robot by the loop's latency times the swarm's speed.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';
import { artifactsDir, launchBrowser, scratchDir, startServer, steeringScenario } from './harness.mjs';

// The steering scenario (10 robots heading east at 0.5 m/s) with a base in the middle, 500 ms each
// way and robots relaying beyond 2 m of the base.
function radioScenario() {
  const scenario = JSON.parse(readFileSync(steeringScenario(), 'utf8'));
  scenario.name = 'radio';
  scenario.control = {
    link: {
      base: [50, 50], range_m: 2,
      uplink: { latency_ms: 500 }, downlink: { latency_ms: 500 },
      relay: { range_m: 3, hop_latency_ms: 20 },
    },
  };
  const path = join(scratchDir('scenario'), 'radio.json');
  writeFileSync(path, JSON.stringify(scenario));
  return path;
}

test('the base, its range and the HUD radio show; frames come 500 ms late; the ghost leads by latency × speed', async () => {
  const server = await startServer(['--scenario', radioScenario()]);
  const browser = await launchBrowser();
  try {
    const page = await browser.context.newPage();
    const errors = [];
    page.on('pageerror', (e) => errors.push(e.message));
    await page.goto(`${server.url}#/live/1`);
    await page.locator('#hud-link', { hasText: 'up 500 ms · down 500 ms' }).waitFor();
    assert.match(await page.locator('#hud-link').innerText(), /^loss 0 %/);
    await page.locator('#hud-reach', { hasText: 'of 10' }).waitFor();
    assert.ok(await page.locator('#ghost-option').isVisible(), 'the ghost can be toggled');
    await page.waitForFunction(() => window.swarmpilot?.frame?.tick > 40);

    // The page's picture lags the mission by the downlink: 500 ms is 15 ticks at 30 Hz.
    const missionTick = async () => (await (await fetch(`${server.url}api/missions`)).json())[0].tick;
    const before = await missionTick();
    const shown = await page.evaluate(() => window.swarmpilot.frame.tick);
    const after = await missionTick();
    assert.ok(shown <= before - 12 && shown >= after - 30,
      `the page shows tick ${shown} while the mission is at ${before}..${after}`);

    // Each ghost lies along its robot's heading, (500 + 500) ms × the mean speed ahead of it.
    await page.locator('#fit-swarm').click();
    await page.waitForTimeout(300);
    const ghost = await page.evaluate(() => {
      const { frame, map } = window.swarmpilot;
      const g = map.radio.ghost;
      if (!g || g.tick !== frame.tick) return null;
      const robots = [];
      for (let i = 0; i < frame.count; i += 1) {
        robots.push({ x: frame.robots.x[i], y: frame.robots.y[i], h: frame.robots.heading[i], gx: g.x[i], gy: g.y[i] });
      }
      return { leadM: g.leadM, speed: frame.summary.meanSpeed, robots };
    });
    assert.ok(ghost, 'a ghost is drawn for the frame on the map');
    assert.ok(Math.abs(ghost.leadM - 1.0 * ghost.speed) < 1e-9, `lead ${ghost.leadM} m at ${ghost.speed} m/s`);
    assert.ok(ghost.leadM > 0.4, 'the swarm moves at about 0.5 m/s');
    for (const r of ghost.robots) {
      const dx = r.gx - r.x;
      const dy = r.gy - r.y;
      assert.ok(Math.abs(Math.hypot(dx, dy) - ghost.leadM) < 1e-6);
      assert.ok(Math.abs(Math.atan2(dy, dx) - r.h) < 1e-6 || Math.abs(Math.abs(Math.atan2(dy, dx) - r.h) - 2 * Math.PI) < 1e-6);
    }
    await page.locator('#map').screenshot({ path: join(artifactsDir, 'console-radio-ghost.png') });

    // Ghost off: nothing is predicted any more.
    await page.locator('#show-ghost').uncheck();
    await page.waitForFunction(() => window.swarmpilot.map.radio.ghost === null);

    // A robot's panel says how it hears the operator.
    await page.evaluate(() => window.swarmpilot.select(0));
    await page.locator('#robot-facts', { hasText: /heard|out of reach/ }).waitFor();
    assert.deepEqual(errors, []);
  } finally {
    await browser.close();
    await server.stop();
  }
});

test('the pilot changes loss and latency live; a late observer sees them; the review replays them exactly', async () => {
  const server = await startServer(['--scenario', radioScenario()]);
  const browser = await launchBrowser();
  try {
    const errors = [];
    const pilot = await browser.context.newPage();
    pilot.on('pageerror', (e) => errors.push(e.message));
    pilot.on('dialog', (d) => d.accept());
    await pilot.goto(server.operatorUrl('#/live/1'));
    await pilot.locator('#take-control').click();
    await pilot.locator('#role-badge', { hasText: 'pilot' }).waitFor();
    await pilot.locator('#link-loss').fill('40');
    await pilot.locator('#link-bursts').check();
    await pilot.locator('#link-uplink').fill('200');
    await pilot.locator('#link-downlink').fill('300');
    await pilot.locator('#link-apply').click();
    await pilot.locator('#hud-link', { hasText: 'loss 40 % (bursts) · up 200 ms · down 300 ms' }).waitFor();
    // The HUD changes on the event, the ghost when the map next draws: wait for a drawing (up to
    // 5 s), then check the lead it drew.
    const leadS = () => window.swarmpilot.map.radio.ghost?.leadM / window.swarmpilot.frame.summary.meanSpeed;
    await pilot.waitForFunction(() => Math.abs(window.swarmpilot.map.radio.ghost?.leadM / window.swarmpilot.frame.summary.meanSpeed - 0.5) < 1e-9, null, { timeout: 5000 })
      .catch(() => {}); // the assertion below says what it was
    const lead = await pilot.evaluate(leadS);
    assert.ok(Math.abs(lead - 0.5) < 1e-9, `the ghost leads by ${lead} s, not 200 + 300 ms`);
    await pilot.locator('#link-loss').fill('95');
    await pilot.locator('#link-apply').click();
    await pilot.locator('#last-error', { hasText: 'at most 90 % loss' }).waitFor();

    const observer = await browser.context.newPage();
    observer.on('pageerror', (e) => errors.push(e.message));
    await observer.goto(`${server.url}#/live/1`);
    await observer.locator('#hud-link', { hasText: 'loss 40 % (bursts) · up 200 ms · down 300 ms' }).waitFor();
    assert.ok(await observer.locator('#link-apply').isDisabled(), 'an observer may not change the radio');

    // Steer through the lossy radio, then end the session and review it: every hash matches.
    await pilot.keyboard.down('ArrowLeft');
    await pilot.waitForTimeout(1500);
    await pilot.keyboard.up('ArrowLeft');
    await pilot.locator('#link-loss').fill('0');
    await pilot.locator('#link-bursts').uncheck();
    await pilot.locator('#link-apply').click();
    await pilot.locator('#hud-link', { hasText: 'loss 0 % · up 200 ms' }).waitFor();
    await pilot.waitForTimeout(500);
    await pilot.locator('#reset').click();
    const review = await browser.context.newPage();
    review.on('pageerror', (e) => errors.push(e.message));
    await review.goto(`${server.url}#/review/1`);
    await review.locator('#verify-badge[data-verified="true"]').waitFor({ timeout: 30000 });
    const events = (await (await fetch(`${server.url}api/sessions/1`)).json()).events
      .filter((e) => e.kind === 'link_conditions');
    assert.equal(events.length, 2);
    assert.equal(events[0].payload.loss.model, 'gilbert_elliott');
    assert.equal(events[0].payload.downlink.latency_ms, 300);
    // The review's HUD says the radio of the tick it shows: the scenario's, then each change.
    const radioAt = async (tick) => {
      await review.evaluate((t) => window.swarmpilot.replay('seek', { tick: t }), tick);
      await review.waitForFunction((t) => window.swarmpilot.frame?.tick === t, tick);
      return review.locator('#hud-link').innerText();
    };
    assert.equal(await radioAt(events[0].tick - 1), 'loss 0 % · up 500 ms · down 500 ms');
    assert.equal(await radioAt(Math.floor((events[0].tick + events[1].tick) / 2)), 'loss 40 % (bursts) · up 200 ms · down 300 ms');
    assert.equal(await radioAt(events[1].tick), 'loss 0 % · up 200 ms · down 300 ms');
    assert.equal(await radioAt(5), 'loss 0 % · up 500 ms · down 500 ms');
    await pilot.screenshot({ path: join(artifactsDir, 'console-radio-panel.png') });
    assert.deepEqual(errors, []);
  } finally {
    await browser.close();
    await server.stop();
  }
});

