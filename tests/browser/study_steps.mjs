// The steps of a study's pages as a participant takes them, for the browser tests of studies:
// the study created from a shipped protocol, each step waited for, questionnaires answered, and a
// screenshot of each page the first time it shows.
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { readFileSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';
import { artifactsDir } from './harness.mjs';

// Study 1 in `dir`'s store: the shipped protocol `name` as `adjust(protocol)` leaves it (shorter
// trials); returns its invitation path.
export function createStudy(dir, name, adjust) {
  const protocol = JSON.parse(readFileSync(new URL(`../../studies/${name}.json`, import.meta.url), 'utf8'));
  adjust(protocol);
  const file = join(dir, 'short.json');
  writeFileSync(file, JSON.stringify(protocol));
  const out = execFileSync(process.env.SWARMPILOT_BIN, ['study', '--db', join(dir, 'test.db'), 'create', file], { encoding: 'utf8' });
  return out.match(/participants open: (\S+)/)[1];
}

let shotPrefix = 'study';

// The screenshots' names begin with `prefix` (one test file a study).
export function nameShots(prefix) {
  shotPrefix = prefix;
}

export async function shot(page, name) {
  await page.screenshot({ path: join(artifactsDir, `${shotPrefix}-${name}.png`) });
}

export const stepOf = (page) => page.locator('#study-body').getAttribute('data-step');

// The step the page shows once it has one.
export async function nextStep(page) {
  await page.locator('#study-body[data-step]').waitFor();
  return { step: await stepOf(page), position: Number(await page.locator('#study-body').getAttribute('data-position')) };
}

// Starts the trial shown and waits until this page is its pilot.
export async function startTrial(page) {
  await page.locator('#trial-start').click();
  await page.locator('#mission-view').waitFor({ state: 'visible', timeout: 10000 });
  await page.waitForFunction(() => window.swarmpilot?.isPilot?.(), null, { timeout: 10000 });
  await page.keyboard.down('ArrowLeft');
  await page.waitForTimeout(300);
  await page.keyboard.up('ArrowLeft');
}

// The trial's end as the page says it, then on to the next step.
export async function finishTrial(page) {
  const banner = page.locator('#banner[data-ended]');
  await banner.waitFor({ timeout: 15000 });
  const reason = await banner.getAttribute('data-ended');
  await Promise.all([page.waitForEvent('load'), page.locator('#trial-continue').click()]);
  return reason;
}

const shotsTaken = new Set();

export async function answer(page, name) {
  const form = page.locator('#questionnaire');
  await form.waitFor();
  assert.equal(await form.getAttribute('data-name'), name);
  if (!shotsTaken.has(name)) {
    shotsTaken.add(name);
    await shot(page, name);
  }
  if (name === 'sus') {
    for (let q = 1; q <= 10; q += 1) await page.locator(`input[name="sus.q${q}"][value="${q % 2 ? 4 : 2}"]`).check();
  } else {
    // Each row of choices of a form: its first choice.
    for (const box of await form.locator('fieldset.item:has(input[type=radio])').all()) await box.locator('input[type=radio]').first().check();
  }
  await form.locator('button[type=submit]').click();
  await page.waitForFunction((n) => document.querySelector('#questionnaire')?.dataset.name !== n || document.querySelector('#study-body').dataset.step !== 'questionnaire', name);
}

// A participant through every step; `special[position]` runs instead of the first flight of a
// trial and must leave the page at that trial's start again.
// `options.probe(page)`: answers each situation-awareness probe of a trial (by default: none
// robots cut off, the map's middle clicked as the centre).
export async function participate(page, url, special = {}, options = {}) {
  await page.goto(url);
  await page.locator('#consent-form').waitFor();
  if (!shotsTaken.has('consent')) {
    shotsTaken.add('consent');
    await shot(page, 'consent');
  }
  await page.locator('#consent-agree').check();
  if (await page.locator('input[name="demographics.age"]').count()) {
    await page.locator('input[name="demographics.age"]').fill('31');
    await page.locator('input[name="demographics.games"][value="every week"]').check();
  }
  await page.locator('#consent-form button[type=submit]').click();
  const reasons = [];
  for (;;) {
    const { step, position } = await nextStep(page);
    if (step === 'done') break;
    if (step === 'questionnaire') {
      await answer(page, await page.locator('#questionnaire').getAttribute('data-name'));
    } else if (special[position]) {
      const run = special[position];
      delete special[position];
      await run();
    } else {
      await startTrial(page);
      for (let k = 0; k < (options.probes ?? 0); k += 1) await answerProbe(page, options);
      reasons.push(await finishTrial(page));
    }
  }
  return reasons;
}

// Waits for the trial's probe, answers it (`options.cutOff` robots, the centre clicked at the
// map's middle), and waits until the swarm shows again.
export async function answerProbe(page, options = {}) {
  const probe = page.locator('form#probe');
  await probe.waitFor({ timeout: 15000 });
  await options.whileFrozen?.(page);
  if (await page.locator('#probe-cut-off').count()) await page.locator('#probe-cut-off').fill(String(options.cutOff ?? 0));
  const box = await page.locator('#map').boundingBox();
  await page.mouse.click(box.x + box.width / 2, box.y + box.height / 2);
  await probe.locator('button[type=submit]').click();
  await probe.waitFor({ state: 'detached' });
}
