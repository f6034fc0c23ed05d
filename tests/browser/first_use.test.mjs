// What a first-time operator needs to read the console, at 1440 x 900 as the issue tried it:
// legible robots at Fit map, a legend and a scale bar, "—" for an undecided mu, the help, and
// the Fig. 7 panel saying how to fill it.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { join } from 'node:path';
import { artifactsDir, clickRobot, launchBrowser, startServer } from './harness.mjs';

async function withConsole(body) {
  const server = await startServer();
  const browser = await launchBrowser();
  try {
    const page = await browser.context.newPage();
    await page.setViewportSize({ width: 1440, height: 900 });
    page.errors = [];
    page.on('pageerror', (e) => page.errors.push(e.message));
    page.on('dialog', (d) => d.accept());
    await body(server, page);
    assert.deepEqual(page.errors, []);
  } finally {
    await browser.close();
    await server.stop();
  }
}

test('at Fit map every zigzag robot is a triangle of 8 px or more; legend and scale bar are there', () => withConsole(async (server, page) => {
  await page.goto(`${server.url}#/live/1`);
  await page.locator('#hud-robots', { hasText: '10' }).waitFor();
  await page.waitForFunction(() => window.swarmpilot?.frame?.tick > 5);
  await page.locator('#fit-map').click();
  await page.waitForFunction(() => window.swarmpilot.map.markerPx !== undefined);
  const state = await page.evaluate(() => {
    const { map, frame } = window.swarmpilot;
    const natural = (map.world?.robotRadius ?? 0.15) * 2 * map.camera.scale;
    return { marker: map.markerPx, natural, count: frame.count, scaleBar: map.scaleBar, scale: map.camera.scale };
  });
  assert.ok(state.natural < 8, `zigzag at Fit map draws a robot ${state.natural.toFixed(1)} px wide to scale, so the minimum matters`);
  assert.equal(state.marker.pixels, false, 'ten robots are triangles, not pixels');
  assert.ok(state.marker.along >= 8 && state.marker.across >= 8, `markers are ${state.marker.along} x ${state.marker.across} px`);

  // The scale bar: a round length, drawn to the camera's scale.
  assert.ok([1, 2, 5].includes(state.scaleBar.metres / 10 ** Math.floor(Math.log10(state.scaleBar.metres) + 1e-9)));
  assert.ok(Math.abs(state.scaleBar.px - state.scaleBar.metres * state.scale) < 1e-9);
  assert.ok(state.scaleBar.px >= 60 && state.scaleBar.px <= 300, `the bar is ${state.scaleBar.px} px`);
  assert.match(state.scaleBar.label, /^\d+ (m|cm|km)$/);

  const legend = page.locator('#legend');
  assert.ok(await legend.isVisible());
  const text = await legend.innerText();
  for (const item of ['μ', 'link cut', 'goal', 'route']) assert.ok(text.includes(item), `the legend lacks ${item}`);
  assert.ok(!text.includes('base station'), 'no radio in zigzag, no radio in the legend');
  assert.ok(await page.locator('#link-apply').isHidden(), 'no radio in zigzag, no radio panel');
  assert.ok(await page.locator('#hud-link').isHidden());

  // Fig. 7 says how to fill it, until a robot is selected.
  assert.match(await page.locator('#robot-plot-hint').innerText(), /Click a robot/);
  await clickRobot(page, 0);
  assert.ok(await page.locator('#robot-plot-hint').isHidden());
  await page.locator('#robot-clear').click();
  await page.locator('#fit-map').click();
  await page.waitForTimeout(300);
  await page.screenshot({ path: join(artifactsDir, 'console-fit-map.png') });
}));

test('? opens the help with the controls and the figures; Esc closes it', () => withConsole(async (server, page) => {
  await page.goto(`${server.url}#/live/1`);
  await page.locator('#hud-robots', { hasText: '10' }).waitFor();
  assert.equal(await page.locator('#help').isVisible(), false);
  await page.keyboard.press('?');
  await page.locator('#help').waitFor({ state: 'visible' });
  const help = await page.locator('#help').innerText();
  for (const part of ['← →', 'Gamepad', 'touch', 'pilot', 'Observers', 'μ', 'frames dropped']) {
    assert.ok(help.includes(part), `the help does not mention ${part}`);
  }
  await page.screenshot({ path: join(artifactsDir, 'console-help.png') });
  await page.keyboard.press('Escape');
  await page.locator('#help').waitFor({ state: 'hidden' });
  await page.locator('#help-open').click();
  await page.locator('#help').waitFor({ state: 'visible' });
  await page.locator('#help-close').click();
  await page.locator('#help').waitFor({ state: 'hidden' });
}));

test('a review at tick 0 says — for mu and draws the robots grey, then numbers after a step', () => withConsole(async (server, page) => {
  await page.goto(`${server.url}#/review/1`);
  await page.waitForFunction(() => window.swarmpilot?.frame !== null && window.swarmpilot?.frame !== undefined);
  await page.locator('#hud-tick', { hasText: /^0$/ }).waitFor();
  assert.equal(await page.locator('#hud-mean-mu').innerText(), '—');
  assert.equal(await page.locator('#hud-min-mu').innerText(), '—');
  // The picture: no robot pixel is red (mu 0) at tick 0.
  const red = await page.evaluate(() => {
    const canvas = document.getElementById('map');
    const data = canvas.getContext('2d').getImageData(0, 0, canvas.width, canvas.height).data;
    let count = 0;
    for (let k = 0; k < data.length; k += 4) if (data[k] > 200 && data[k + 1] < 90 && data[k + 2] < 90) count += 1;
    return count;
  });
  assert.equal(red, 0, 'robots drawn red (fully suppressed) before anything was decided');
  await page.locator('#replay-forward').click();
  await page.locator('#hud-tick', { hasText: /^1$/ }).waitFor();
  assert.match(await page.locator('#hud-mean-mu').innerText(), /^\d\.\d\d$/);
}));
