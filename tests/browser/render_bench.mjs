// Browser benchmark (not a test; `make bench` runs it): how long the console takes to decode and
// draw one state frame at 1,000, 10,000 and 100,000 robots in headless Chromium (software
// rendering, --disable-gpu), measured inside the requestAnimationFrame callback that does the
// work, and the animation-frame rate the page keeps meanwhile; at 100,000 also zoomed in, where
// the console receives view frames. Prints a table; asserts nothing.
//
//   SWARMPILOT_BIN=build/bench/server/swarmpilot node tests/browser/render_bench.mjs [seconds] [robots]
import { join } from 'node:path';
import { artifactsDir, fieldScenario, launchBrowser, startServer } from './harness.mjs';

const seconds = Number(process.argv[2] ?? 5);
const onlyRobots = process.argv[3] ? Number(process.argv[3]) : null;

function summary(values) {
  const sorted = [...values].sort((a, b) => a - b);
  const at = (q) => sorted[Math.min(sorted.length - 1, Math.floor(q * sorted.length))];
  const mean = sorted.reduce((s, v) => s + v, 0) / Math.max(1, sorted.length);
  return { mean, p50: at(0.5), p95: at(0.95), max: sorted[sorted.length - 1] };
}

async function measure(robots, { trails = false, zoomToSwarm = false, zoomIn = false } = {}) {
  const server = await startServer(['--scenario', fieldScenario(robots), '--max-robots', String(robots), '--sim-threads', '2']);
  const browser = await launchBrowser();
  try {
    const page = await browser.context.newPage();
    await page.goto(`${server.url}#/live/1`);
    await page.locator('#hud-robots', { hasText: String(robots) }).waitFor({ timeout: 30000 });
    if (trails) await page.locator('#show-trails').check();
    if (zoomToSwarm) await page.locator('#fit-swarm').click();
    if (zoomIn) {
      const box = await page.locator('#map').boundingBox();
      await page.mouse.move(box.x + box.width / 2, box.y + box.height / 2);
      for (let k = 0; k < 8; k += 1) await page.mouse.wheel(0, -240);
    }
    await page.waitForTimeout(1500);
    const result = await page.evaluate(async (ms) => {
      const stats = window.swarmpilot.stats;
      stats.drawMs.length = 0;
      const received0 = stats.received;
      const bytes0 = stats.bytes;
      const drawn0 = stats.drawn;
      const stamps = [];
      let running = true;
      const tick = (t) => { stamps.push(t); if (running) requestAnimationFrame(tick); };
      requestAnimationFrame(tick);
      await new Promise((resolve) => setTimeout(resolve, ms));
      running = false;
      const intervals = stamps.slice(1).map((t, k) => t - stamps[k]);
      return {
        drawMs: [...stats.drawMs],
        received: stats.received - received0,
        bytes: stats.bytes - bytes0,
        drawn: stats.drawn - drawn0,
        intervals,
      };
    }, seconds * 1000);
    await page.screenshot({ path: join(artifactsDir, `render-${robots}${trails ? '-trails' : ''}${zoomToSwarm ? '-swarm' : ''}${zoomIn ? '-zoomed' : ''}.png`) });
    const draw = summary(result.drawMs);
    const interval = summary(result.intervals);
    return {
      robots,
      view: `${zoomIn ? 'zoomed in (view frames)' : zoomToSwarm ? 'fit swarm' : 'fit map'}${trails ? ' + trails' : ''}`,
      framesPerS: (result.received / seconds).toFixed(1),
      kbPerFrame: (result.bytes / Math.max(1, result.received) / 1000).toFixed(1),
      drawnPerS: (result.drawn / seconds).toFixed(1),
      drawMean: draw.mean.toFixed(2),
      drawP95: draw.p95.toFixed(2),
      drawMax: draw.max.toFixed(2),
      rafFps: (1000 / interval.mean).toFixed(1),
      rafP95Ms: interval.p95.toFixed(1),
    };
  } finally {
    await browser.close();
    await server.stop();
  }
}

const rows = [];
const cases = [[1000, {}], [1000, { trails: true }], [10000, {}], [10000, { trails: true }], [10000, { zoomToSwarm: true }],
  [100000, {}], [100000, { zoomIn: true }]];
for (const [robots, options] of cases.filter(([n]) => onlyRobots === null || n === onlyRobots)) {
  process.stderr.write(`render_bench: ${robots} robots ${JSON.stringify(options)} for ${seconds} s\n`);
  rows.push(await measure(robots, options));
}
console.log('| robots | view | frames in /s | KB a frame | frames drawn /s | decode+draw mean ms | p95 ms | max ms | rAF fps | rAF p95 interval ms |');
console.log('|---|---|---|---|---|---|---|---|---|---|');
for (const r of rows) {
  console.log(`| ${r.robots} | ${r.view} | ${r.framesPerS} | ${r.kbPerFrame} | ${r.drawnPerS} | ${r.drawMean} | ${r.drawP95} | ${r.drawMax} | ${r.rafFps} | ${r.rafP95Ms} |`);
}
