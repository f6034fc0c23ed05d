// The shipped radio study in the browser, with a situation-awareness probe in every trial: the
// experimenter adds a participant, gives them another order of the trials (a wrong one is refused
// with the server's reason), and watches their trial while it is frozen for its probe; the
// participant (in the group without the ghost display) answers each probe on the hidden map, and
// the export holds every probe's score.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { launchBrowser, scratchDir, startServer, TEST_TOKEN } from './harness.mjs';
import { answerProbe, createStudy, finishTrial, nameShots, participate, shot, startTrial } from './study_steps.mjs';

const TRIAL_S = 5;
nameShots('study-radio');

async function studyDetail(page) {
  return page.evaluate(async (token) => (await fetch('/api/studies/1', { headers: { Authorization: `Bearer ${token}` } })).json(), TEST_TOKEN);
}

test('a participant answers a probe in each trial of the radio study, in the order the experimenter set, watched while frozen', async () => {
  const dir = scratchDir('study-probe');
  createStudy(dir, 'radio_latency', (protocol) => {
    protocol.end.time_limit_s = TRIAL_S;
    protocol.conditions.training.end.time_limit_s = TRIAL_S;
    protocol.probes = [{ at_s: 2, ask: ['cut_off', 'centre'] }];
  });
  const server = await startServer([], { dir });
  const browser = await launchBrowser();
  const other = await launchBrowser();
  try {
    const admin = await browser.context.newPage();
    await admin.goto(server.operatorUrl('#/studies/1'));
    await admin.locator('#study-new-pid').fill('carl');
    await admin.locator('#study-add').click();
    await admin.locator('#study-new-invitation', { hasText: 'pid=carl' }).waitFor();
    const invitation = (await admin.locator('#study-new-invitation').textContent()).trim();
    assert.match(invitation, /\?study=1&k=\w+&pid=carl&key=\w+$/);

    // Another order of carl's trials: the training stays first, the block is reversed.
    const row = admin.locator('tr[data-pid="carl"]');
    const order = row.locator('input.order');
    const dealt = (await order.inputValue()).split(', ');
    assert.equal(dealt.length, 4);
    await order.fill([dealt[1], dealt[0], ...dealt.slice(2)].join(', '));
    await row.locator('button.reorder').click();
    await admin.locator('#study-admin-error', { hasText: 'Trial 1: ' }).waitFor();  // the training moved: refused
    const reversed = [dealt[0], ...dealt.slice(1).reverse()];
    await row.locator('input.order').fill(reversed.join(', '));
    await row.locator('button.reorder').click();
    await admin.waitForFunction(() => document.querySelector('#study-admin-error').textContent === '');
    const planned = (await studyDetail(admin)).participant_list.find((p) => p.pid === 'carl').plan.map((t) => t.condition);
    assert.deepEqual(planned, reversed);

    // carl flies: the experimenter watches the first trial of the block while it is frozen.
    const carl = await other.context.newPage();
    const watch = async () => {
      await admin.reload();
      await admin.locator('tr[data-pid="carl"] a.watch').click();
      await admin.waitForFunction(() => /^\d+$/.test(document.querySelector('#hud-tick')?.textContent ?? ''));
      await shot(admin, 'experimenter-watching');
      assert.equal(await admin.locator('#role-badge').textContent(), 'observer');
      await admin.locator('#hud-pilot', { hasText: 'participant carl' }).waitFor();  // presence, though frozen
      await admin.goBack();
      await admin.locator('tr[data-pid="carl"]').waitFor();
    };
    const special = {
      1: async () => {
        await startTrial(carl);
        assert.ok(await carl.locator('#ghost-option').isHidden(), 'carl is in the group without the ghost display');
        await answerProbe(carl, {
          cutOff: 1,
          whileFrozen: async (page) => {
            for (const hidden of ['#hud', '.plots', '#legend']) {
              assert.equal(await page.locator(hidden).evaluate((e) => getComputedStyle(e).visibility), 'hidden', `${hidden} is hidden during a probe`);
            }
            await watch();
            await shot(page, 'probe');
          },
        });
        assert.equal(await finishTrial(carl), 'time_limit');
      },
    };
    const reasons = await participate(carl, invitation, special, { probes: 1 });
    assert.deepEqual(reasons, Array(3).fill('time_limit'), 'the training and two trials besides the watched one');
    assert.match(await carl.locator('#study-body h2').textContent(), /Thank you/);

    const detail = await studyDetail(admin);
    const flown = detail.participant_list.find((p) => p.pid === 'carl');
    assert.equal(flown.group, 'ghost_off');
    const wide = await admin.evaluate(async (token) => (await fetch('/api/studies/1/export/trials_wide.csv', { headers: { Authorization: `Bearer ${token}` } })).text(), TEST_TOKEN);
    const [header, ...rows] = wide.trim().split('\n').map((line) => line.split(','));
    const column = (name) => header.indexOf(name);
    assert.equal(rows.length, 4);
    assert.deepEqual(rows.map((r) => r[column('condition')]), reversed, 'flown in the order set');
    for (const r of rows) {
      assert.equal(r[column('sa_probes')], '1');
      assert.ok(Number(r[column('sa_centre_error_m')]) >= 0, r.join(','));
      assert.ok(Number(r[column('sa_cut_off_error')]) >= 0);
    }
  } finally {
    await browser.close();
    await other.close();
    await server.stop();
  }
});
