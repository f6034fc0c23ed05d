import { test } from 'node:test';
import assert from 'node:assert/strict';
import { join } from 'node:path';
import { artifactsDir, launchBrowser, startServer } from './harness.mjs';

test('the console page loads in Chromium from swarmpilot serve', async () => {
  const server = await startServer();
  const browser = await launchBrowser();
  try {
    const page = await browser.context.newPage();
    const errors = [];
    page.on('pageerror', (e) => errors.push(e.message));
    const response = await page.goto(server.url);
    assert.equal(response.status(), 200);
    assert.equal(await page.title(), 'swarmpilot console');
    assert.ok(await page.locator('canvas#map').isVisible());
    const cssColor = await page.evaluate(() => getComputedStyle(document.body).backgroundColor);
    assert.equal(cssColor, 'rgb(16, 20, 24)', 'the stylesheet was served and applied');
    await page.screenshot({ path: join(artifactsDir, 'console-loads.png') });
    assert.deepEqual(errors, []);
  } finally {
    await browser.close();
    await server.stop();
  }
});
