// An operator study in the browser, as its participants and its experimenter use it: two
// participants go through the shipped Fig. 6 study (trials shortened to 4 s) at once, from the
// invitation link: consent, training, each trial as the pilot of its own mission, NASA-TLX after
// each trial and SUS at the end. One reloads the page mid-trial (the trial starts again from its
// start) and has a trial aborted from the experimenter's page (kept, and flown again). Screenshots
// of every page go to the artifacts folder.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { launchBrowser, scratchDir, startServer, TEST_TOKEN } from './harness.mjs';
import { createStudy, finishTrial, nextStep, participate, shot, startTrial } from './study_steps.mjs';

const TRIAL_S = 4;

test('two participants fly the Fig. 6 study at once; a reload and an abort each make a trial be flown again', async () => {
  const dir = scratchDir('study');
  const invitation = createStudy(dir, 'fig6_links_down', (protocol) => {
    protocol.end.time_limit_s = TRIAL_S;
    protocol.conditions.training.end.time_limit_s = TRIAL_S;
  });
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
    const answers = await admin.evaluate(async (token) => (await fetch('/api/studies/1/export/answers.csv', { headers: { Authorization: `Bearer ${token}` } })).text(), TEST_TOKEN);
    assert.match(answers, /^prolific-ana,demographics,demographics,age,31,/m, 'the demographic items, stored item by item');
    assert.match(answers, /^prolific-ana,demographics,demographics,games,2,/m, 'a choice as its index');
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
