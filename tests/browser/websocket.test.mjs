import { test } from 'node:test';
import assert from 'node:assert/strict';
import { launchBrowser, startServer } from './harness.mjs';

// In the page: open /ws, say hello, and report the welcome and the first state frame (decoded
// with the console's own codec), or how the connection failed.
async function joinFromPage(page, wsUrl) {
  return page.evaluate(async (url) => {
    const result = await new Promise((resolve) => {
      const ws = new WebSocket(url);
      ws.binaryType = 'arraybuffer';
      const out = {};
      ws.onopen = () => ws.send(JSON.stringify({ type: 'hello', role: 'observer', name: 'browser' }));
      ws.onmessage = (e) => {
        if (typeof e.data === 'string') {
          const m = JSON.parse(e.data);
          if (m.type === 'welcome') out.welcome = m;
        } else {
          out.frame = e.data;
          ws.close(1000);
          resolve(out);
        }
      };
      ws.onclose = (e) => resolve({ ...out, closed: e.code });
    });
    if (!result.frame) return result;
    const proto = await import('/js/proto.js');
    const frame = proto.decodeFrame(result.frame);
    return { welcome: result.welcome, robots: frame.count, tick: frame.tick };
  }, wsUrl);
}

test('a console page on the server\'s own origin joins the mission over /ws', async () => {
  const server = await startServer();
  const browser = await launchBrowser();
  try {
    const page = await browser.context.newPage();
    await page.goto(server.url);
    const wsUrl = server.url.replace('http://', 'ws://') + 'ws';
    const joined = await joinFromPage(page, wsUrl);
    assert.equal(joined.welcome?.role, 'observer', JSON.stringify(joined));
    assert.equal(joined.welcome.mission.scenario, 'zigzag');
    assert.equal(joined.robots, 10);
  } finally {
    await browser.close();
    await server.stop();
  }
});

test('a page from a foreign origin is refused the WebSocket (DNS rebinding)', async () => {
  const server = await startServer();
  // A foreign name that resolves to loopback, as DNS rebinding arranges: the page really comes
  // from the server, yet its origin is http://evil.example:PORT, and the browser says so.
  // The refused handshake is what the test provokes; the browser logs it.
  const browser = await launchBrowser(['--host-resolver-rules=MAP evil.example 127.0.0.1'],
    { allow: [/ws:\/\/evil\.example:\d+\/ws' failed: .*403/] });
  try {
    const page = await browser.context.newPage();
    const foreign = server.url.replace('127.0.0.1', 'evil.example');
    await page.goto(foreign);
    const outcome = await page.evaluate((url) => new Promise((resolve) => {
      const ws = new WebSocket(url);
      ws.onopen = () => resolve('open');
      ws.onclose = (e) => resolve(`closed ${e.code}`);
    }), foreign.replace('http://', 'ws://') + 'ws');
    assert.equal(outcome, 'closed 1006');  // the upgrade got 403, so no WebSocket ever opened
    const metrics = await (await fetch(server.url + 'metrics')).text();
    assert.match(metrics, /swarmpilot_connections_refused_total\{reason="origin"\} 1/);
  } finally {
    await browser.close();
    await server.stop();
  }
});

// The check every browser test relies on: a refused request and a console error on any page are
// noted (and fail the test unless it allows them, as this one does).
test('the harness notes every refused request and console error of a page', async () => {
  const server = await startServer();
  const browser = await launchBrowser([], { allow: [/no-such-file|deliberate|404/] });
  try {
    const page = await browser.context.newPage();
    await page.goto(server.url);
    await page.evaluate(async () => {
      await fetch('/no-such-file');
      console.error('deliberate');
    });
    await page.waitForTimeout(200);
    assert.ok(browser.problems.some((p) => /HTTP 404: GET http:\/\/127\.0\.0\.1:\d+\/no-such-file/.test(p)), browser.problems.join('\n'));
    assert.ok(browser.problems.some((p) => /console error on .*: deliberate/.test(p)), browser.problems.join('\n'));
  } finally {
    await browser.close();
    await server.stop();
  }
});

// A full server (--max-clients) closes with 1013 and says when to retry; the console waits that
// long (plus up to a second at random, so a refused crowd does not return at once), says so, and
// joins once a place is free, without a reload.
test('a console refused by a full server retries after the time it is told, then joins', async () => {
  const server = await startServer(['--max-clients', '1']);
  const browser = await launchBrowser();
  try {
    const first = await browser.context.newPage();
    await first.goto(server.url + '#/live/1');
    await first.locator('#connection[data-state="live"]').waitFor();
    const second = await browser.context.newPage();
    await second.goto(server.url + '#/live/1');
    const status = second.locator('#connection[data-state="reconnecting"]');
    await status.waitFor();
    const told = await status.textContent();
    assert.match(told, /the server is full; retrying in (5\.\d|6\.0) s/);
    const refusedAt = Date.now();
    await first.close();
    await second.locator('#connection[data-state="live"]').waitFor({ timeout: 15000 });
    const waitedMs = Date.now() - refusedAt;
    assert.ok(waitedMs >= 4000, `joined ${waitedMs} ms after the refusal: sooner than told`);
    const metrics = await (await fetch(server.url + 'metrics')).text();
    assert.match(metrics, /swarmpilot_connections_refused_total\{reason="full"\} 1\b/);
  } finally {
    await browser.close();
    await server.stop();
  }
});
