// The experimenter's page of a study (#/studies/ID, with the operator token): every participant's
// progress and trials, the trial in flight with an abort (the last done one with a redo) that asks
// for a reason, another order of a participant's trials before their first, a new participant
// with a personal invitation, and the export files
// (GET /api/studies/ID..., PROTOCOL.md "Studies"). Refreshed every two seconds.

import { $, el } from './dom.js';

const REFRESH_MS = 2000;
const EXPORTS = ['trials_wide.csv', 'trials_long.csv', 'participants.csv', 'answers.csv', 'codebook.csv', 'protocol.json'];

export class StudyAdminView {
  constructor({ studyId, token }) {
    this.id = studyId;
    this.token = token;
    $('study-admin').hidden = false;
    $('connection').textContent = 'study';
    $('connection').dataset.state = 'live';
    $('study-add').onclick = () => this.addParticipant();
    const list = $('study-exports');
    for (const name of EXPORTS) {
      const button = el('button', { type: 'button', 'data-file': name, text: name });
      button.onclick = () => this.download(name);
      list.append(el('li', {}, button));
    }
  }

  request(path, options = {}) {
    return fetch(`/api/studies/${this.id}${path}`, {
      ...options,
      headers: { Authorization: `Bearer ${this.token}`, 'Content-Type': 'application/json' },
    });
  }

  async start() {
    if (!this.token) {
      $('study-admin-error').textContent = 'The experimenter\'s page needs the operator token: open it from the operator URL that swarmpilot serve printed.';
      return;
    }
    await this.refresh();
    this.timer = setInterval(() => this.refresh(), REFRESH_MS);
  }

  async refresh() {
    const response = await this.request('');
    const study = await response.json();
    if (!response.ok) {
      $('study-admin-error').textContent = study.error;
      clearInterval(this.timer);
      return;
    }
    $('crumbs').textContent = `study ${study.id} · ${study.name}`;
    $('study-admin-title').textContent = study.title;
    $('study-invitation').textContent = `${location.origin}${study.invitation}`;
    $('study-summary').textContent = `${study.participants} participant(s), ${study.completed} completed · protocol ${study.protocol_hash}`;
    // Not while the experimenter types a reason or an order: the rows would be made again.
    if (document.activeElement?.matches('#study-participants input')) return;
    $('study-participants').replaceChildren(...study.participant_list.map((p) => this.row(p)));
  }

  row(p) {
    const flying = p.trials.find((t) => t.state === 'flying');
    const cells = [
      el('td', { text: p.pid }),
      el('td', { text: p.group ?? '–' }),
      el('td', { text: `${p.done} of ${p.plan.length}` }),
      el('td', { text: p.completed_at ? 'completed' : p.step }),
      el('td', {}, ...this.trialLinks(p.trials)),
    ];
    const action = el('td');
    const reason = el('input', { type: 'text', placeholder: 'why', 'aria-label': `reason for ${p.pid}'s trial`, maxlength: '500' });
    const lastDone = [...p.trials].reverse().find((t) => t.state === 'done');
    if (flying) {
      const abort = el('button', { type: 'button', class: 'abort', text: `Abort trial ${flying.position + 1}` });
      abort.onclick = () => this.act('abort', flying.trial, reason.value.trim());
      const watch = el('a', { href: `#/live/${flying.mission}/watch`, class: 'watch', text: 'watch' });
      action.append(watch, ' ', reason, abort);
    } else if (lastDone) {
      const redo = el('button', { type: 'button', class: 'redo', text: `Redo trial ${lastDone.position + 1}` });
      redo.onclick = () => this.act('redo', lastDone.trial, reason.value.trim());
      action.append(reason, redo);
    } else if (p.trials.length === 0) {
      action.append(...this.orderControl(p));
    }
    cells.push(action);
    return el('tr', { 'data-pid': p.pid }, ...cells);
  }

  // Before a participant's first trial: their trials' conditions in order, to be given another
  // order of the same trials (each block's trials among themselves; the server says what not).
  orderControl(p) {
    const order = el('input', {
      type: 'text', class: 'order', size: '48', value: p.plan.map((t) => t.condition).join(', '),
      'aria-label': `order of ${p.pid}'s trials`,
    });
    const set = el('button', { type: 'button', class: 'reorder', text: 'Set order' });
    set.onclick = () => this.reorder(p, order.value);
    return [order, set];
  }

  async reorder(p, text) {
    const names = text.split(',').map((name) => name.trim()).filter(Boolean);
    if (names.length !== p.plan.length) {
      $('study-admin-error').textContent = `List ${p.plan.length} conditions, as many as ${p.pid}'s trials.`;
      return;
    }
    const plan = p.plan.map((trial, i) => ({ ...trial, condition: names[i] }));
    const moved = misplaced(p.plan, plan);
    if (moved) {
      $('study-admin-error').textContent = moved;
      return;
    }
    const response = await this.request('/plan', { method: 'POST', body: JSON.stringify({ pid: p.pid, plan }) });
    $('study-admin-error').textContent = response.ok ? '' : (await response.json()).error;
    document.activeElement?.blur();
    await this.refresh();
  }

  // Each attempt as "position.attempt state", a link to its recorded session's review.
  trialLinks(trials) {
    if (trials.length === 0) return ['–'];
    return trials.flatMap((t, i) => {
      const label = `${t.position + 1}.${t.attempt} ${t.state}${t.abort_reason ? ` (${t.abort_reason})` : ''}`;
      const item = t.session ? el('a', { href: `#/review/${t.session}`, 'data-session': String(t.session), text: label }) : label;
      return i === 0 ? [item] : [', ', item];
    });
  }

  // Abort the trial in flight, or redo the last one done: either is kept with the reason, and
  // the trial is flown again.
  async act(what, trial, reason) {
    if (!reason) {
      $('study-admin-error').textContent = `Say why (${what}): the trial is kept with the reason, and flown again.`;
      return;
    }
    const response = await this.request(`/${what}`, { method: 'POST', body: JSON.stringify({ trial, reason }) });
    $('study-admin-error').textContent = response.ok ? '' : (await response.json()).error;
    document.activeElement?.blur();
    await this.refresh();
  }

  async addParticipant() {
    const response = await this.request('/participants', { method: 'POST', body: JSON.stringify({ pid: $('study-new-pid').value.trim() }) });
    const reply = await response.json();
    $('study-admin-error').textContent = response.ok ? '' : reply.error;
    if (response.ok) $('study-new-invitation').textContent = `${location.origin}${reply.invitation}`;
    await this.refresh();
  }

  // A download that carries the token in a header: fetched, then saved from a blob.
  async download(name) {
    const response = await this.request(`/export/${name}`);
    if (!response.ok) {
      $('study-admin-error').textContent = (await response.json()).error;
      return;
    }
    const link = el('a', { href: URL.createObjectURL(await response.blob()), download: `study-${this.id}-${name}` });
    link.click();
    URL.revokeObjectURL(link.href);
  }
}

// Why `plan` is not a reordering of `before` within each block (and repetition), or null. The
// server checks it too; this spares a request that would be refused.
function misplaced(before, plan) {
  const key = (t) => `${t.block}/${t.repetition}`;
  const left = new Map();
  for (const t of before) left.set(`${key(t)}:${t.condition}`, (left.get(`${key(t)}:${t.condition}`) ?? 0) + 1);
  for (const [i, t] of plan.entries()) {
    const slot = `${key(t)}:${t.condition}`;
    if (!left.get(slot)) return `Trial ${i + 1}: ${t.condition} is not a trial of ${t.block === 'training' ? 'the training' : `block ${t.block}`} there; an order may only reorder each block's trials.`;
    left.set(slot, left.get(slot) - 1);
  }
  return null;
}
