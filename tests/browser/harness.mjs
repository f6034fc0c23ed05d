// Shared by the browser tests: a real `swarmpilot serve` on an ephemeral loopback port and
// Debian's Chromium driven by playwright-core (never a downloaded browser).
import { spawn } from 'node:child_process';
import { mkdtempSync, mkdirSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { afterEach } from 'node:test';
import { chromium } from 'playwright-core';

export const artifactsDir = process.env.SWARM_ARTIFACTS ?? join(tmpdir(), 'swarmpilot-artifacts');
mkdirSync(artifactsDir, { recursive: true });

export const TEST_TOKEN = 'browser-test-operator-token';

// One scratch folder per test process, removed with everything in it when the process exits
// (also after failed tests): the files a test makes do not outlive it.
const scratch = mkdtempSync(join(tmpdir(), 'swarmpilot-test-'));
process.on('exit', () => rmSync(scratch, { recursive: true, force: true }));

// A fresh empty folder in the scratch folder, named after `tag`.
export function scratchDir(tag) {
  return mkdtempSync(join(scratch, `${tag}-`));
}

// A scenario file: open_field with `robots` robots spread at 0.3 robots per square metre.
export function fieldScenario(robots) {
  const scenario = JSON.parse(readFileSync(new URL('../../sim/scenarios/open_field.json', import.meta.url), 'utf8'));
  const side = Math.ceil(Math.sqrt(robots / 0.3));
  scenario.name = `field_${robots}`;
  scenario.world.bounds = [0, 0, side, side];
  scenario.swarm.count = robots;
  scenario.swarm.spawn.box = [1, 1, side - 1, side - 1];
  scenario.route = [];
  scenario.goal = { box: [side * 0.7, side * 0.7, side - 1, side - 1] };
  const path = join(scratchDir('scenario'), `field_${robots}.json`);
  writeFileSync(path, JSON.stringify(scenario));
  return path;
}

// A scenario in which only the operator turns the swarm: 10 robots heading east, spawned so close
// that each lies inside every other's orientation zone (zor 0.3 m, zoo 8 m), in an empty 100 m
// square. Unsteered, the mean heading stays at 0 to the degree; 2 s of left commands at 4.5 degrees
// and 15 Hz turn it 61-62 degrees (`swarmpilot run`, seeds 1-3). The fuzzy controller still damps
// the commands a little (mean mu 0.82-0.85), so a gamepad has something to rumble about.
export function steeringScenario() {
  const scenario = {
    name: 'steering',
    world: { bounds: [0, 0, 100, 100] },
    swarm: { count: 10, spawn: { box: [47, 47, 53, 53] }, heading_deg: 0, speed: 0.5, zones: { zor: 0.3, zoo: 8, zoa: 10 } },
    sim: { dt: 1 / 30, seed: 1 },
  };
  const path = join(scratchDir('scenario'), 'steering.json');
  writeFileSync(path, JSON.stringify(scenario));
  return path;
}

// Clicks the robot in slot `slot` of the page's latest frame, as a user would, and waits for
// its panel.
export async function clickRobot(page, slot) {
  const at = await page.evaluate((i) => {
    const v = window.swarmpilot;
    const [x, y] = v.map.toScreen(v.frame.robots.x[i], v.frame.robots.y[i]);
    return { x, y };
  }, slot);
  await page.locator('#map').click({ position: at });
  await page.locator('#robot-panel').waitFor({ state: 'visible' });
}

// `swarmpilot serve` with the test token. `dir` keeps the database in a folder of the caller's
// (for a restart); by default a fresh folder is made and removed by stop().
export async function startServer(extraArgs = [], { dir: keptDir, port = 0 } = {}) {
  const dir = keptDir ?? mkdtempSync(join(tmpdir(), 'swarmpilot-browser-'));
  const args = ['serve', '--port', String(port), '--db', join(dir, 'test.db'), '--operator-token', TEST_TOKEN, ...extraArgs];
  return spawnServing(args, () => { if (!keptDir) rmSync(dir, { recursive: true, force: true }); });
}

// `swarmpilot edge` on the cluster of NATS server `natsUrl` (startNats).
export async function startEdge(natsUrl, extraArgs = []) {
  return spawnServing(['edge', '--port', '0', '--nats', natsUrl, ...extraArgs], () => {});
}

// Runs a serving subcommand until it prints its console URL; stop() ends it with SIGTERM (or
// the signal given).
async function spawnServing(args, cleanup) {
  const bin = process.env.SWARMPILOT_BIN;
  if (!bin) throw new Error('SWARMPILOT_BIN is not set');
  const child = spawn(bin, args, {
    stdio: ['ignore', 'pipe', 'inherit'],
  });
  let output = '';
  const url = await new Promise((resolve, reject) => {
    const timer = setTimeout(() => reject(new Error(`server did not start: ${output}`)), 20000);
    child.stdout.on('data', (chunk) => {
      output += chunk;
      const match = output.match(/console: (https?:\/\/\S+)/);
      if (match) {
        clearTimeout(timer);
        resolve(match[1]);
      }
    });
    child.on('exit', (code) => reject(new Error(`server exited (${code}): ${output}`)));
  });
  return {
    url,
    port: Number(new URL(url).port),
    operatorUrl: (hash = '') => `${url}?token=${TEST_TOKEN}${hash}`,
    output: () => output,
    async stop(signal = 'SIGTERM') {
      if (child.exitCode === null && child.signalCode === null) {
        const exited = new Promise((resolve) => child.once('exit', resolve));
        child.kill(signal);
        await exited;
      }
      cleanup();
    },
  };
}

// Debian's nats-server on a free loopback port (it picks one and logs which); stop() ends it.
export async function startNats() {
  const child = spawn('/usr/sbin/nats-server', ['-a', '127.0.0.1', '-p', '-1'], {
    stdio: ['ignore', 'ignore', 'pipe'],
  });
  let log = '';
  const port = await new Promise((resolve, reject) => {
    const timer = setTimeout(() => reject(new Error(`nats-server did not start: ${log}`)), 10000);
    child.stderr.on('data', (chunk) => {
      log += chunk;
      const match = log.match(/Listening for client connections on 127\.0\.0\.1:(\d+)[\s\S]*Server is ready/);
      if (match) {
        clearTimeout(timer);
        resolve(Number(match[1]));
      }
    });
    child.on('exit', (code) => reject(new Error(`nats-server exited (${code}): ${log}`)));
  });
  return {
    url: `nats://127.0.0.1:${port}`,
    async stop() {
      if (child.exitCode === null) {
        const exited = new Promise((resolve) => child.once('exit', resolve));
        child.kill('SIGTERM');
        await exited;
      }
    },
  };
}

// What a page must never show in normal use: a console error, an uncaught exception, a request
// that failed or was refused (HTTP 400 and above). Each is noted with the page it happened on.
function watchForProblems(page, problems) {
  page.on('console', (m) => { if (m.type() === 'error') problems.push(`console error on ${page.url()}: ${m.text()}`); });
  page.on('pageerror', (e) => problems.push(`uncaught on ${page.url()}: ${e.message}`));
  page.on('requestfailed', (r) => {
    // A request the page itself gave up (it navigated, closed or aborted a fetch) is no fault.
    if (r.failure()?.errorText !== 'net::ERR_ABORTED') problems.push(`request failed: ${r.method()} ${r.url()}: ${r.failure()?.errorText}`);
  });
  page.on('response', (r) => { if (r.status() >= 400) problems.push(`HTTP ${r.status()}: ${r.request().method()} ${r.url()}`); });
}

// The browsers launched since the last test ended, each with what it saw and what it allows.
const launched = [];

// Every test fails, after its own clean-up, when a page of a browser it launched had a problem
// (watchForProblems) that the browser's `allow` list did not expect.
afterEach(() => {
  const unexpected = launched.splice(0).flatMap(({ problems, allow }) =>
    problems.filter((p) => !allow.some((pattern) => pattern.test(p))));
  if (unexpected.length > 0) throw new Error(`the browser saw problems:\n  ${unexpected.join('\n  ')}`);
});

// Debian's Chromium. `allow`: regular expressions of the problems a test provokes on purpose (a
// server it stops, a page it refuses); any other fails the test.
export async function launchBrowser(extraArgs = [], { allow = [] } = {}) {
  const profile = mkdtempSync(join(tmpdir(), 'swarmpilot-chromium-'));
  const context = await chromium.launchPersistentContext(profile, {
    executablePath: '/usr/bin/chromium',
    headless: true,
    viewport: { width: 1280, height: 800 },
    args: [
      '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
      '--disable-background-networking', '--disable-component-update', '--disable-sync',
      ...extraArgs,
    ],
  });
  const problems = [];
  context.pages().forEach((page) => watchForProblems(page, problems));
  context.on('page', (page) => watchForProblems(page, problems));
  launched.push({ problems, allow });
  return {
    context,
    problems,
    async close() {
      await context.close();
      rmSync(profile, { recursive: true, force: true });
    },
  };
}
