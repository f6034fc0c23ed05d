// The console end to end: a real `swarmpilot serve`, Debian's Chromium, and only what a user
// does (open the printed URLs, press keys, click). State frames are read off the page's own
// WebSocket with the console's decoder, so that the swarm's heading is checked where the server
// sent it, not where the page drew it.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { join } from 'node:path';
import { mkdtempSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { artifactsDir, clickRobot, fieldScenario, launchBrowser, startServer, steeringScenario } from './harness.mjs';
import { decodeFrame } from '../../web/js/proto.js';

// Runs `body` against a fresh server and browser, and stops both whatever happens.
async function withServerAndBrowser(body, serverArgs = []) {
  const server = await startServer(serverArgs);
  const browser = await launchBrowser();
  try {
    await body(server, browser);
  } finally {
    await browser.close();
    await server.stop();
  }
}

async function openPage(browser, url) {
  const page = await browser.context.newPage();
  page.errors = [];
  page.on('pageerror', (e) => page.errors.push(e.message));
  page.on('dialog', (d) => d.accept());
  await page.goto(url);
  return page;
}

const hudNumber = async (page, id) => Number.parseFloat(await page.locator(`#${id}`).innerText());

async function waitForHud(page, id, predicate, what, timeout = 10000) {
  const deadline = Date.now() + timeout;
  for (;;) {
    const value = await hudNumber(page, id);
    if (predicate(value)) return value;
    if (Date.now() > deadline) throw new Error(`${what}: #${id} is ${value}`);
    await page.waitForTimeout(100);
  }
}

const canvasPicture = (page, id = 'map') => page.evaluate((el) => document.getElementById(el).toDataURL(), id);

// The latest live state frame the page's socket received.
function watchFrames(page) {
  const seen = { last: null, count: 0 };
  page.on('websocket', (ws) => ws.on('framereceived', ({ payload }) => {
    if (typeof payload === 'string') return;
    seen.last = decodeFrame(payload);
    seen.count += 1;
  }));
  return seen;
}

async function becomePilot(page) {
  await page.locator('#take-control').click();
  await page.locator('#role-badge', { hasText: 'pilot' }).waitFor();
}

async function holdKey(page, key, ms) {
  await page.keyboard.down(key);
  await page.waitForTimeout(ms);
  await page.keyboard.up(key);
}

test('home lists the running mission and the recorded sessions', () => withServerAndBrowser(async (server, browser) => {
  const page = await openPage(browser, server.url);
  assert.equal(await page.title(), 'swarmpilot console');
  const cssColor = await page.evaluate(() => getComputedStyle(document.body).backgroundColor);
  assert.equal(cssColor, 'rgb(16, 20, 24)', 'the stylesheet was served and applied');
  const mission = page.locator('#missions a[data-mission="1"]');
  await mission.waitFor();
  assert.match(await mission.innerText(), /zigzag/);
  await page.locator('#sessions a[data-session="1"]').waitFor();
  await page.screenshot({ path: join(artifactsDir, 'console-home.png') });
  await mission.click();
  await page.locator('#hud-robots', { hasText: '10' }).waitFor();
  assert.deepEqual(page.errors, []);
}));

test('an observer sees the swarm move and its controls are disabled', () => withServerAndBrowser(async (server, browser) => {
  const page = await openPage(browser, `${server.url}#/live/1`);
  const first = await waitForHud(page, 'hud-tick', (t) => t > 0, 'the HUD shows no tick');
  const before = await canvasPicture(page);
  await page.waitForTimeout(1000);
  const later = await waitForHud(page, 'hud-tick', (t) => t > first + 10, 'the tick does not rise');
  assert.ok(later > first);
  assert.notEqual(await canvasPicture(page), before, 'the map did not change');
  for (const control of await page.locator('#live-panel .control').all()) {
    assert.ok(await control.isDisabled(), `${await control.innerText()} is enabled for an observer`);
  }
  assert.ok(await page.locator('#take-control').isHidden(), 'an observer without the token is offered control');
  assert.match(await page.locator('#pilot-note').innerText(), /operator URL/);
  await holdKey(page, 'ArrowLeft', 500); // an observer's keys send nothing
  const metrics = await (await fetch(`${server.url}metrics`)).text();
  assert.match(metrics, /^swarmpilot_commands_accepted_total 0$/m);
  await page.screenshot({ path: join(artifactsDir, 'console-observer.png') });
  assert.deepEqual(page.errors, []);
}));

// The steering tests fly a swarm that nothing else turns (steeringScenario): in zigzag the walls
// and the swarm's own dynamics moved the mean heading by tens of degrees either way.
test('a pilot holding ← turns the swarm left and ↑ raises the speed in the HUD', () => withServerAndBrowser(async (server, browser) => {
  const page = await browser.context.newPage();
  const frames = watchFrames(page);
  await page.goto(server.operatorUrl('#/live/1'));
  assert.ok(!page.url().includes('token='), 'the token stays in the address bar');
  await becomePilot(page);
  for (const control of await page.locator('#live-panel .control').all()) assert.ok(await control.isEnabled());
  await waitForHud(page, 'hud-tick', (t) => t > 0, 'no frames');
  const headingBefore = frames.last.summary.meanHeading;
  await holdKey(page, 'ArrowLeft', 2500);
  await page.waitForTimeout(300);
  const turned = (Math.atan2(Math.sin(frames.last.summary.meanHeading - headingBefore),
    Math.cos(frames.last.summary.meanHeading - headingBefore)) * 180) / Math.PI;
  console.log(`mean heading turned by ${turned.toFixed(1)} degrees (left is positive)`);
  assert.ok(turned > 15, `the swarm turned by ${turned.toFixed(1)} degrees, not left`);

  const speedBefore = await hudNumber(page, 'hud-speed');
  await holdKey(page, 'ArrowUp', 1000);
  const speedAfter = await waitForHud(page, 'hud-speed', (v) => v > speedBefore + 0.1, 'the speed did not rise', 3000);
  console.log(`HUD speed ${speedBefore} -> ${speedAfter} m/s`);
  const metrics = await (await fetch(`${server.url}metrics`)).text();
  const accepted = Number(metrics.match(/^swarmpilot_commands_accepted_total (\d+)$/m)[1]);
  // 3.5 s held at 15 commands a second.
  assert.ok(accepted >= 30 && accepted <= 70, `${accepted} commands accepted`);
  await page.screenshot({ path: join(artifactsDir, 'console-pilot.png') });
}, ['--scenario', steeringScenario()]));

test('two operators hand over control, and a second observer appears in the presence list', async () => {
  const server = await startServer();
  const ana = await launchBrowser();
  const ben = await launchBrowser();
  try {
    const anaPage = await openPage(ana, server.operatorUrl('#/live/1'));
    await becomePilot(anaPage);
    const benPage = await openPage(ben, server.operatorUrl('#/live/1'));
    await benPage.locator('#pilot-note', { hasText: 'is piloting' }).waitFor();
    assert.ok(await benPage.locator('#pause').isDisabled());
    await becomePilot(benPage);
    // Ana is told, loses the controls and may take control back.
    await anaPage.locator('#take-control').waitFor({ state: 'visible' });
    assert.equal(await anaPage.locator('#role-badge').innerText(), 'operator');
    assert.ok(await anaPage.locator('#pause').isDisabled());
    assert.ok(await benPage.locator('#pause').isEnabled());
    const benId = await benPage.evaluate(() => window.swarmpilot.clientId);
    await anaPage.locator(`#presence li[data-client="${benId}"].pilot-mark`).waitFor();

    const before = await anaPage.locator('#presence li').count();
    const watcher = await openPage(ben, `${server.url}#/live/1`); // no token: an observer
    await anaPage.locator('#presence li[data-role="observer"]').waitFor();
    assert.equal(await anaPage.locator('#presence li').count(), before + 1);
    assert.equal(await anaPage.locator('#hud-watchers').innerText(), String(before + 1));
    await anaPage.screenshot({ path: join(artifactsDir, 'console-handover-ana.png') });
    await benPage.screenshot({ path: join(artifactsDir, 'console-handover-ben.png') });
    assert.deepEqual([...anaPage.errors, ...benPage.errors, ...watcher.errors], []);
  } finally {
    await ana.close();
    await ben.close();
    await server.stop();
  }
});

test('review: seeking moves the tick and the picture, the plots have data, every hash matched', () => withServerAndBrowser(async (server, browser) => {
  // Fly a session: a turn, cut links, then reset, which ends session 1.
  const pilot = await openPage(browser, server.operatorUrl('#/live/1'));
  await becomePilot(pilot);
  await holdKey(pilot, 'ArrowRight', 800);
  await pilot.locator('#cut-count').fill('2');
  await pilot.locator('#cut-random').click();
  await holdKey(pilot, ']', 600);
  await waitForHud(pilot, 'hud-tick', (t) => t > 150, 'the session is too short', 15000);
  await pilot.locator('#reset').click();
  await waitForHud(pilot, 'hud-tick', (t) => t < 60, 'the reset did not start over');

  const page = await openPage(browser, `${server.url}#/review/1`);
  await page.locator('#verify-badge[data-verified="true"]').waitFor({ timeout: 30000 });
  assert.ok(Number(await page.locator('#swarm-plot').getAttribute('data-points')) > 10, 'the swarm plot is empty');
  const timeline = await page.locator('#timeline').boundingBox();
  const seekTo = async (fraction) => {
    await page.mouse.click(timeline.x + 6 + fraction * (timeline.width - 12), timeline.y + timeline.height / 2);
  };
  const lastTick = await page.evaluate(() => window.swarmpilot.session.last_tick);
  await seekTo(0.2);
  const early = await waitForHud(page, 'hud-tick', (t) => Math.abs(t - 0.2 * lastTick) <= 2, 'the seek to 20% did not land');
  await page.waitForTimeout(200);
  const earlyPicture = await canvasPicture(page);
  await seekTo(0.8);
  const late = await waitForHud(page, 'hud-tick', (t) => Math.abs(t - 0.8 * lastTick) <= 2, 'the seek to 80% did not land');
  await page.waitForTimeout(200);
  assert.ok(late > early);
  assert.notEqual(await canvasPicture(page), earlyPicture, 'the picture did not change with the seek');
  await page.locator('#replay-forward').click();
  await waitForHud(page, 'hud-tick', (t) => t === late + 1, 'step +1');
  await page.locator('#replay-back').click();
  await waitForHud(page, 'hud-tick', (t) => t === late, 'step -1');

  // Select a robot and play: its Fig. 7 plot fills.
  await seekTo(0.1);
  await waitForHud(page, 'hud-tick', (t) => Math.abs(t - 0.1 * lastTick) <= 2, 'the seek to 10%');
  await clickRobot(page, 0);
  await page.locator('#replay-speed').selectOption('4');
  await page.locator('#replay-play').click();
  await page.waitForFunction(() => Number(document.getElementById('robot-plot').dataset.points) > 5);
  assert.match(await page.locator('#robot-facts').innerText(), /d_N \d+\.\d+ m · d_O \d+\.\d+ m/);
  assert.match(await page.locator('#export-csv').getAttribute('href'), /\/api\/sessions\/1\/export\.csv/);
  await page.screenshot({ path: join(artifactsDir, 'console-review.png') });
  assert.deepEqual([...pilot.errors, ...page.errors], []);
}));

test('the live view reconnects by itself after the server restarts', async () => {
  const dir = mkdtempSync(join(tmpdir(), 'swarmpilot-restart-'));
  let server = await startServer([], { dir });
  // While the server is down, the console's socket and requests are refused: that is the fault.
  const browser = await launchBrowser([], { allow: [/ERR_CONNECTION_REFUSED/] });
  try {
    const page = await openPage(browser, `${server.url}#/live/1`);
    await waitForHud(page, 'hud-tick', (t) => t > 30, 'no frames');
    const { port } = server;
    await server.stop();
    await page.locator('#connection[data-state="reconnecting"]').waitFor();
    await page.screenshot({ path: join(artifactsDir, 'console-reconnecting.png') });
    server = await startServer([], { dir, port });
    await page.locator('#connection[data-state="live"]').waitFor({ timeout: 15000 });
    // The restarted mission began again from tick 0.
    await waitForHud(page, 'hud-tick', (t) => t < 100, 'frames of the new server');
    assert.deepEqual(page.errors, []);
  } finally {
    await browser.close();
    await server.stop();
    rmSync(dir, { recursive: true, force: true });
  }
});

test('a gamepad steers and rumbles with suppression; on-screen buttons and the link tool work', () => withServerAndBrowser(async (server, browser) => {
  const page = await browser.context.newPage();
  // A standard-mapping pad whose left stick is pushed fully left, with a rumble motor.
  await page.addInitScript(() => {
    window.rumbles = [];
    const pad = {
      id: 'Test pad (STANDARD GAMEPAD)', connected: true, mapping: 'standard', index: 0,
      axes: [-1, 0, 0, 0], buttons: Array.from({ length: 17 }, () => ({ pressed: false, value: 0 })),
      vibrationActuator: { playEffect: (type, p) => { window.rumbles.push({ type, ...p }); return Promise.resolve('complete'); } },
    };
    window.testPad = pad;
    navigator.getGamepads = () => [pad];
  });
  const frames = watchFrames(page);
  page.errors = [];
  page.on('pageerror', (e) => page.errors.push(e.message));
  await page.goto(server.operatorUrl('#/live/1'));
  await page.locator('#gamepad-state', { hasText: 'Test pad' }).waitFor();
  await waitForHud(page, 'hud-tick', (t) => t > 0, 'no frames');
  const headingBefore = frames.last.summary.meanHeading;
  await becomePilot(page);
  await page.waitForTimeout(2000);
  await page.evaluate(() => { window.testPad.axes[0] = 0; });
  await page.waitForTimeout(300);
  const turned = (Math.atan2(Math.sin(frames.last.summary.meanHeading - headingBefore),
    Math.cos(frames.last.summary.meanHeading - headingBefore)) * 180) / Math.PI;
  console.log(`the stick turned the swarm by ${turned.toFixed(1)} degrees`);
  assert.ok(turned > 15, `the stick turned the swarm by ${turned.toFixed(1)} degrees`);
  const rumbles = await page.evaluate(() => window.rumbles);
  assert.ok(rumbles.length > 0, 'the pad never rumbled');
  const suppression = 1 - frames.last.summary.meanMu / frames.last.muMax;
  const last = rumbles[rumbles.length - 1];
  assert.equal(last.type, 'dual-rumble');
  assert.ok(Math.abs(last.strongMagnitude - suppression) < 0.1, `rumble ${last.strongMagnitude} for suppression ${suppression}`);

  // The on-screen "faster" button, held down with the pointer.
  const speedBefore = await hudNumber(page, 'hud-speed');
  const button = await page.locator('[data-hold="faster"]').boundingBox();
  await page.mouse.move(button.x + button.width / 2, button.y + button.height / 2);
  await page.mouse.down();
  await page.waitForTimeout(1000);
  await page.mouse.up();
  await waitForHud(page, 'hud-speed', (v) => v > speedBefore + 0.1, 'the faster button did nothing', 3000);

  // The link tool: clicking robot 4 cuts its link, which the next frames carry.
  await page.locator('#link-tool').check();
  const at = await page.evaluate(() => {
    const v = window.swarmpilot;
    const [x, y] = v.map.toScreen(v.frame.robots.x[4], v.frame.robots.y[4]);
    return { x, y };
  });
  await page.locator('#map').click({ position: at });
  const deadline = Date.now() + 5000;
  while (!(frames.last.robots.flags[4] & 1)) {
    assert.ok(Date.now() < deadline, 'robot 4 kept its link');
    await page.waitForTimeout(50);
  }
  await page.screenshot({ path: join(artifactsDir, 'console-gamepad-links.png') });
  assert.deepEqual(page.errors, []);
}, ['--scenario', steeringScenario()]));

test('zoomed in on a large swarm, the console asks for a view and draws the rest as density', async () => {
  const robots = 25000;
  const server = await startServer(['--scenario', fieldScenario(robots)]);
  const browser = await launchBrowser();
  try {
    const page = await openPage(browser, `${server.url}#/live/1`);
    const seen = watchFrames(page);
    const sizes = { whole: 0, view: 0 };
    page.on('websocket', (ws) => ws.on('framereceived', ({ payload }) => {
      if (typeof payload !== 'string') sizes[decodeFrame(payload).view ? 'view' : 'whole'] = payload.length;
    }));
    await page.locator('#hud-robots', { hasText: String(robots) }).waitFor();
    const until = async (predicate, what) => {
      const deadline = Date.now() + 30000;
      while (!predicate()) {
        if (Date.now() > deadline) throw new Error(what);
        await page.waitForTimeout(100);
      }
    };
    await until(() => seen.last && !seen.last.view, 'no whole frame while the whole map shows');

    const box = await page.locator('#map').boundingBox();
    await page.mouse.move(box.x + box.width / 2, box.y + box.height / 2);
    for (let k = 0; k < 6; k += 1) await page.mouse.wheel(0, -240); // zoom in
    await until(() => seen.last?.view, 'no view frame after zooming in');
    const shown = await page.evaluate(() => window.swarmpilot.map.shownRect());
    const rect = seen.last.view.rect;
    assert.ok(rect[0] <= shown[0] && rect[1] <= shown[1] && rect[2] >= shown[2] && rect[3] >= shown[3],
      `the view ${rect} covers what the map shows, ${shown}`);
    assert.equal(seen.last.view.swarmCount, robots);
    const counted = seen.last.view.density.reduce((a, b) => a + b, 0);
    assert.equal(counted + seen.last.count, robots);
    assert.ok(sizes.view > 0 && sizes.view * 4 < sizes.whole, `view frames ${sizes.view} B, whole ${sizes.whole} B`);
    await page.locator('#hud-robots', { hasText: String(robots) }).waitFor();
    assert.ok(await page.evaluate(() => Boolean(window.swarmpilot.frame.view)), 'the page draws the view frame');
    await page.screenshot({ path: join(artifactsDir, 'console-view-25000.png') });

    await page.locator('#fit-map').click();
    await until(() => seen.last && !seen.last.view, 'no whole frame after Fit map');
    assert.deepEqual(page.errors, []);
  } finally {
    await browser.close();
    await server.stop();
  }
});
