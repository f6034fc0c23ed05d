// Built-in TLS (`serve --tls-cert --tls-key`), tried with node's own https and tls modules and the
// `ws` package, each trusting only a self-signed certificate that the test makes with openssl:
// https:// and wss:// on one port, a mission piloted over wss, TLS 1.2 as the oldest version,
// and a plain-text request to the TLS port answered with a clear 400 while everyone else goes on.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import http from 'node:http';
import https from 'node:https';
import tls from 'node:tls';
import { decodeFrame } from '../../../web/js/proto.js';
import { launchBrowser, scratchDir, startServer, steeringScenario, TEST_TOKEN } from '../harness.mjs';
import { sleep, waitFor, WebSocket } from './peers.mjs';

function selfSignedCertificate() {
  const dir = scratchDir('tls');
  const cert = join(dir, 'cert.pem');
  const key = join(dir, 'key.pem');
  execFileSync('openssl', ['req', '-x509', '-newkey', 'ec', '-pkeyopt', 'ec_paramgen_curve:prime256v1',
    '-nodes', '-keyout', key, '-out', cert, '-days', '2', '-subj', '/CN=swarmpilot test',
    '-addext', 'subjectAltName=IP:127.0.0.1,DNS:localhost'], { stdio: 'ignore' });
  return { cert, key, ca: readFileSync(cert) };
}

function get(module, url, options = {}) {
  return new Promise((resolve, reject) => {
    module.get(url, options, (res) => {
      let body = '';
      res.on('data', (c) => { body += c; });
      res.on('end', () => resolve({ status: res.statusCode, body }));
    }).on('error', reject);
  });
}

// A TLS handshake with the given version range; resolves to the protocol agreed or the error.
function handshake(port, ca, options) {
  return new Promise((resolve) => {
    const socket = tls.connect({ host: '127.0.0.1', port, ca, ...options }, () => {
      const version = socket.getProtocol();
      socket.end();
      resolve({ version });
    });
    socket.on('error', (error) => resolve({ error: error.code ?? error.message }));
  });
}

function circularMeanDeg(angles) {
  const s = angles.reduce((a, h) => a + Math.sin(h), 0);
  const c = angles.reduce((a, h) => a + Math.cos(h), 0);
  return (Math.atan2(s, c) * 180) / Math.PI;
}

test('https and wss on one port: a mission piloted over TLS, plain text refused cleanly', async () => {
  const { cert, key, ca } = selfSignedCertificate();
  const server = await startServer(['--tls-cert', cert, '--tls-key', key, '--scenario', steeringScenario()]);
  try {
    assert.match(server.url, /^https:\/\/127\.0\.0\.1:\d+\/$/);
    assert.match(server.output(), /TLS: https:\/\/ and wss:\/\/ only/);
    const health = await get(https, `${server.url}healthz`, { ca });
    assert.equal(health.status, 200);
    assert.equal(health.body.trim(), 'ok');
    assert.equal((await get(https, server.url, { ca })).status, 200);
    // Trusting nothing else: the certificate served is the self-signed one.
    await assert.rejects(get(https, `${server.url}healthz`), /self.signed/i);

    // TLS 1.2 and 1.3 are spoken; 1.1 is refused by the server (the client allows it here).
    assert.equal((await handshake(server.port, ca, { minVersion: 'TLSv1.2', maxVersion: 'TLSv1.2' })).version, 'TLSv1.2');
    assert.equal((await handshake(server.port, ca, { minVersion: 'TLSv1.3' })).version, 'TLSv1.3');
    const old = await handshake(server.port, ca, { minVersion: 'TLSv1', maxVersion: 'TLSv1.1', ciphers: 'DEFAULT@SECLEVEL=0' });
    // The server's alert, not the client's own refusal: protocol_version (70).
    assert.match(String(old.error), /TLSV1_ALERT_PROTOCOL_VERSION/, `TLS 1.1: ${old.error ?? old.version}`);

    // The pilot over wss: hello with the token, take control, 2 s of left commands.
    const ws = new WebSocket(`wss://127.0.0.1:${server.port}/ws`, { ca });
    const seen = { frames: [], acks: 0, welcome: null, presence: null, errors: [] };
    ws.on('message', (data, binary) => {
      if (binary) {
        seen.frames.push(decodeFrame(new Uint8Array(data)));
        if (seen.frames.length > 100) seen.frames.shift();
        return;
      }
      const m = JSON.parse(data.toString());
      if (m.type === 'welcome') seen.welcome = m;
      if (m.type === 'presence') seen.presence = m;
      if (m.type === 'ack') seen.acks += 1;
      if (m.type === 'error') seen.errors.push(m);
    });
    await new Promise((resolve, reject) => { ws.once('open', resolve); ws.once('error', reject); });
    ws.send(JSON.stringify({ type: 'hello', role: 'operator', name: 'tls pilot', token: TEST_TOKEN }));
    await waitFor('the welcome', () => seen.welcome);
    ws.send(JSON.stringify({ type: 'take_control' }));
    await waitFor('the pilot seat', () => seen.presence?.pilot === seen.welcome.client_id);
    const heading = () => circularMeanDeg(Array.from(seen.frames.at(-1).robots.heading));
    assert.ok(Math.abs(heading()) < 2, `heading ${heading()} before any command`);

    // Meanwhile a plain-text request to the TLS port: a clear 400, and the pilot goes on.
    const plain = await get(http, `http://127.0.0.1:${server.port}/healthz`);
    assert.equal(plain.status, 400);
    assert.match(plain.body, /TLS only: use https/);
    const plainWs = new WebSocket(`ws://127.0.0.1:${server.port}/ws`);
    await assert.rejects(new Promise((resolve, reject) => { plainWs.once('open', resolve); plainWs.once('error', reject); }));

    for (let seq = 1; seq <= 30; seq += 1) {
      ws.send(JSON.stringify({ type: 'command', seq, d_angle_deg: 4.5 }));
      await sleep(66);
    }
    await waitFor('30 acks', () => seen.acks >= 30);
    await sleep(500);
    assert.deepEqual(seen.errors, []);
    assert.ok(heading() > 40, `the swarm turned ${heading()} degrees over wss`);
    const metrics = await get(https, `${server.url}metrics`, { ca });
    assert.match(metrics.body, /swarmpilot_commands_accepted_total 30\b/);
    ws.close();
  } finally {
    await server.stop();
  }
});

test('a certificate without its key, or a missing file, stops the server with a clear error', () => {
  const { cert } = selfSignedCertificate();
  const bin = process.env.SWARMPILOT_BIN;
  const run = (args) => {
    try {
      execFileSync(bin, ['serve', '--port', '0', '--db', join(scratchDir('tls-bad'), 'x.db'), ...args], { stdio: 'pipe', timeout: 20000 });
      return { code: 0, output: '' };
    } catch (error) {
      return { code: error.status, output: `${error.stdout}${error.stderr}` };
    }
  };
  const alone = run(['--tls-cert', cert]);
  assert.notEqual(alone.code, 0);
  assert.match(alone.output, /--tls-cert requires --tls-key/);
  const missing = run(['--tls-cert', cert, '--tls-key', '/nonexistent/key.pem']);
  assert.equal(missing.code, 1);
  assert.match(missing.output, /--tls-key \/nonexistent\/key\.pem: no such file/);
  const wrong = run(['--tls-cert', cert, '--tls-key', cert]);
  assert.equal(wrong.code, 1);
  assert.match(wrong.output, /--tls-key/);
});

// Debian's Chromium, told to accept the test's self-signed certificate: the console over https
// and wss runs under its Content-Security-Policy with no page problem (the harness fails the test
// on any console error, CSP violations included, or refused request).
test('the console over https shows the live mission under its Content-Security-Policy', async () => {
  const { cert, key } = selfSignedCertificate();
  const server = await startServer(['--tls-cert', cert, '--tls-key', key]);
  const browser = await launchBrowser(['--ignore-certificate-errors']);
  try {
    const page = await browser.context.newPage();
    const response = await page.goto(`${server.url}#/live/1`);
    assert.match(response.headers()['content-security-policy'], /frame-ancestors 'none'/);
    assert.equal(response.headers()['referrer-policy'], 'no-referrer');
    await page.locator('#connection[data-state="live"]').waitFor({ timeout: 15000 });
    await page.waitForFunction(() => Number(document.getElementById('hud-tick').textContent) > 30,
      null, { timeout: 15000 });
    assert.equal(await page.evaluate(() => location.protocol), 'https:');
  } finally {
    await browser.close();
    await server.stop();
  }
});
