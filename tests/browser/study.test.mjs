// An operator study in the browser, as its participants and its experimenter use it: two
// participants go through the shipped Fig. 6 study (trials shortened to 4 s) at once, from the
// invitation link: consent, training, each trial as the pilot of its own mission, NASA-TLX after
// each trial and SUS at the end. One reloads the page mid-trial (the trial starts again from its
// start) and has a trial aborted from the experimenter's page (kept, and flown again). Screenshots
// of every page go to the artifacts folder.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { readFileSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';
import { artifactsDir, launchBrowser, scratchDir, startServer, TEST_TOKEN } from './harness.mjs';

const TRIAL_S = 4;

// Study 1 in `dir`'s store: the shipped protocol with trials of TRIAL_S; returns its invitation.
function createStudy(dir) {
  const protocol = JSON.parse(readFileSync(new URL('../../studies/fig6_links_down.json', import.meta.url), 'utf8'));
  protocol.end.time_limit_s = TRIAL_S;
  protocol.conditions.training.end.time_limit_s = TRIAL_S;
  const file = join(dir, 'short.json');
  writeFileSync(file, JSON.stringify(protocol));
  const out = execFileSync(process.env.SWARMPILOT_BIN, ['study', '--db', join(dir, 'test.db'), 'create', file], { encoding: 'utf8' });
  return out.match(/participants open: (\S+)/)[1];
}

async function shot(page, name) {
  await page.screenshot({ path: join(artifactsDir, `study-${name}.png`) });
}

const stepOf = (page) => page.locator('#study-body').getAttribute('data-step');

// The step the page shows once it has one.
async function nextStep(page) {
  await page.locator('#study-body[data-step]').waitFor();
  return { step: await stepOf(page), position: Number(await page.locator('#study-body').getAttribute('data-position')) };
}

// Starts the trial shown and waits until this page is its pilot.
async function startTrial(page) {
  await page.locator('#trial-start').click();
  await page.locator('#mission-view').waitFor({ state: 'visible', timeout: 10000 });
  await page.waitForFunction(() => window.swarmpilot?.isPilot?.(), null, { timeout: 10000 });
  await page.keyboard.down('ArrowLeft');
  await page.waitForTimeout(300);
  await page.keyboard.up('ArrowLeft');
}

// The trial's end as the page says it, then on to the next step.
async function finishTrial(page) {
  const banner = page.locator('#banner[data-ended]');
  await banner.waitFor({ timeout: 15000 });
  const reason = await banner.getAttribute('data-ended');
  await Promise.all([page.waitForEvent('load'), page.locator('#trial-continue').click()]);
  return reason;
}

const shotsTaken = new Set();

async function answer(page, name) {
  const form = page.locator('#questionnaire');
  await form.waitFor();
  assert.equal(await form.getAttribute('data-name'), name);
  if (!shotsTaken.has(name)) {
    shotsTaken.add(name);
    await shot(page, name);
  }
  if (name === 'sus') {
    for (let q = 1; q <= 10; q += 1) await page.locator(`input[name="sus.q${q}"][value="${q % 2 ? 4 : 2}"]`).check();
  }
  await form.locator('button[type=submit]').click();
  await page.waitForFunction((n) => document.querySelector('#questionnaire')?.dataset.name !== n || document.querySelector('#study-body').dataset.step !== 'questionnaire', name);
}

// A participant through every step; `special[position]` runs instead of the first flight of a
// trial and must leave the page at that trial's start again.
async function participate(page, url, special = {}) {
  await page.goto(url);
  await page.locator('#consent-form').waitFor();
  if (!shotsTaken.has('consent')) {
    shotsTaken.add('consent');
    await shot(page, 'consent');
  }
  await page.locator('#consent-agree').check();
  await page.locator('#consent-age').fill('31');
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
      reasons.push(await finishTrial(page));
    }
  }
  return reasons;
}

test('two participants fly the Fig. 6 study at once; a reload and an abort each make a trial be flown again', async () => {
  const dir = scratchDir('study');
  const invitation = createStudy(dir);
  const server = await startServer([], { dir });
  // Each participant in a browser of their own, as they would be; the experimenter beside ana.
  const browser = await launchBrowser();
  const other = await launchBrowser();
  try {
    const ana = await browser.context.newPage();
    const ben = await other.context.newPage();
    const admin = await browser.context.newPage();
    await admin.goto(server.operatorUrl('#/studies/1'));
    await admin.locator('#study-invitation', { hasText: invitation }).waitFor();

    const shots = {
      0: async () => {  // the pages as a participant first sees them, then the training as usual
        await shot(ana, 'instructions');
        await startTrial(ana);
        await shot(ana, 'trial');
        assert.equal(await finishTrial(ana), 'time_limit');
        await nextStep(ana);
      },
      1: async () => {  // a reload mid-trial: the same trial, from its start
        await startTrial(ana);
        await ana.reload();
        const again = await nextStep(ana);
        assert.deepEqual(again, { step: 'trial', position: 1 });
      },
      2: async () => {  // the experimenter aborts it, with a reason
        await startTrial(ana);
        await admin.reload();  // at once, not at its next refresh
        const row = admin.locator('tr[data-pid="prolific-ana"]');
        await row.locator('button.abort').waitFor();
        await row.locator('input').fill('the participant asked a question');
        await shot(admin, 'experimenter');
        await row.locator('button.abort').click();
        assert.equal(await finishTrial(ana), 'aborted');
        await shot(ana, 'aborted');
        assert.deepEqual(await nextStep(ana), { step: 'trial', position: 2 });
      },
    };
    const [anaReasons, benReasons] = await Promise.all([
      participate(ana, `${server.url.replace(/\/$/, '')}${invitation}&pid=prolific-ana`, shots),
      participate(ben, `${server.url.replace(/\/$/, '')}${invitation}`),
    ]);
    await shot(ana, 'done');
    assert.match(await ana.locator('#study-body h2').textContent(), /Thank you/);
    assert.deepEqual(benReasons, Array(5).fill('time_limit'));
    assert.deepEqual(anaReasons, Array(4).fill('time_limit'), 'the training, reload and abort flights are counted apart');

    // The experimenter's table and export: every attempt kept, the aborted one with its reason.
    await admin.locator('tr[data-pid="prolific-ana"] td', { hasText: 'completed' }).waitFor();
    const wide = await admin.evaluate(async (token) => (await fetch('/api/studies/1/export/trials_wide.csv', { headers: { Authorization: `Bearer ${token}` } })).text(), TEST_TOKEN);
    const rows = wide.trim().split('\n').slice(1);
    const anaRows = rows.filter((r) => r.startsWith('prolific-ana,'));
    assert.equal(anaRows.length, 5 + 2, 'five done, one interrupted by the reload, one aborted');
    assert.ok(anaRows.some((r) => r.includes(',aborted,aborted,the participant asked a question,')));
    assert.ok(anaRows.some((r) => r.includes(',interrupted,interrupted,')));
    assert.equal(rows.length - anaRows.length, 5);
    await shot(admin, 'experimenter-done');

    // The aborted trial's session, reviewed from the experimenter's page (with the token: a
    // trial's session is hidden from observers): every stored hash matched.
    await admin.locator('tr[data-pid="prolific-ana"] a', { hasText: 'aborted' }).click();
    await admin.locator('#verify-badge', { hasText: /verified|match/ }).waitFor({ timeout: 20000 });
    await shot(admin, 'review-of-a-trial');
  } finally {
    await browser.close();
    await other.close();
    await server.stop();
  }
});
