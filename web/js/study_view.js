// The participant's pages of an operator study (studies/README.md): opened from the invitation
// link (/?study=ID&k=TOKEN, with &pid=ID from a platform), they go through consent, instructions,
// each trial and the questionnaires, as the server says (POST /api/studies/ID/..., PROTOCOL.md
// "Studies"). The invitation token and the participant's key are kept in this browser's
// localStorage and taken out of the address bar, so that a reload, or a return after a crash,
// resumes where the server says: at the start of an unfinished trial, never in its middle.

import { TrialView } from './trial_view.js';
import { $, el } from './dom.js';

const COUNTDOWN_S = 3;
const REASONS = {
  goal: 'Every robot reached the goal.',
  time_limit: 'The time was up.',
  aborted: 'The experimenter stopped this trial; you will fly it again.',
  interrupted: 'This trial was interrupted; you will fly it again from its start.',
};

// The study's credentials: from the invitation URL the first time, then from localStorage.
export function studyCredentials(url) {
  const study = url.searchParams.get('study');
  if (!/^\d{1,12}$/.test(study ?? '')) return null;
  const slot = `swarmpilot.study.${study}`;
  const saved = JSON.parse(localStorage.getItem(slot) ?? '{}');
  const token = url.searchParams.get('k') ?? saved.token;
  const pid = url.searchParams.get('pid') ?? saved.pid ?? '';
  const key = url.searchParams.get('key') ?? (saved.pid === pid || !url.searchParams.get('pid') ? saved.key : undefined);
  localStorage.setItem(slot, JSON.stringify({ token, pid, key }));
  for (const name of ['k', 'pid', 'key']) url.searchParams.delete(name);
  history.replaceState(null, '', url.pathname + url.search + url.hash);
  return { study: Number(study), slot, token, pid, key };
}

export class StudyView {
  constructor(credentials) {
    this.c = credentials;
    this.body = $('study-body');
    $('study-view').hidden = false;
    $('connection').textContent = 'study';
    $('connection').dataset.state = 'live';
  }

  save() {
    localStorage.setItem(this.c.slot, JSON.stringify({ token: this.c.token, pid: this.c.pid, key: this.c.key }));
  }

  async post(action, fields = {}) {
    const response = await fetch(`/api/studies/${this.c.study}/${action}`, {
      method: 'POST',
      headers: { 'Content-Type': 'application/json' },
      body: JSON.stringify({ token: this.c.token, pid: this.c.pid, key: this.c.key ?? '', ...fields }),
    });
    const reply = await response.json();
    if (!response.ok) throw new Error(reply.error ?? `HTTP ${response.status}`);
    return reply;
  }

  async start() {
    try {
      const state = this.c.key ? await this.post('state') : await this.join();
      this.show(state);
    } catch (e) {
      this.fail(e.message);
    }
  }

  async join() {
    const state = await this.post('join');
    this.c.pid = state.pid;
    this.c.key = state.key;
    this.save();
    return state;
  }

  fail(text) {
    $('study-error').textContent = text;
  }

  page(heading, ...content) {
    $('study-title').textContent = this.title ?? 'Study';
    this.body.replaceChildren(el('h2', { text: heading }), ...content);
  }

  show(state) {
    this.title = state.title;
    document.title = `${state.title} · swarmpilot`;
    $('study-progress').textContent = `participant ${state.pid} · ${state.done} of ${state.trials} trials done`;
    this.body.dataset.step = state.step;
    this.body.dataset.position = state.step === 'trial' ? String(state.position) : '';
    if (state.step === 'consent') this.consent(state);
    else if (state.step === 'trial') this.beforeTrial(state);
    else if (state.step === 'questionnaire') this.questionnaire(state);
    else this.page('Thank you', el('p', { text: 'You have finished the study. You may close this page.' }));
  }

  consent(state) {
    const agree = el('input', { type: 'checkbox', id: 'consent-agree', required: '' });
    const items = state.demographics ?? [];
    const form = el('form', { id: 'consent-form' },
      el('div', { class: 'consent-text', text: state.consent }),
      el('p', {}, el('label', {}, agree, ' I have read this and agree to take part.')));
    if (items.length > 0) form.append(el('h3', { text: 'About you' }));
    for (const item of items) form.append(itemField('demographics', item));
    form.append(el('button', { type: 'submit', text: 'Continue' }));
    form.onsubmit = async (e) => {
      e.preventDefault();
      const demographics = {};
      for (const item of items) {
        const value = answerOf(form, 'demographics', item);
        if (value !== null) demographics[item.id] = value;
      }
      try {
        this.show(await this.post('consent', { demographics }));
      } catch (err) {
        this.fail(err.message);
      }
    };
    this.page('Consent', form);
  }

  beforeTrial(state) {
    const label = state.training ? 'Training trial' : `Trial ${state.position + 1} of ${state.trials}`;
    const go = el('button', { type: 'button', id: 'trial-start', text: 'Start the trial' });
    go.onclick = () => this.countdown(state, go);
    const limit = `It ends after ${state.time_limit_s} s${state.ends_at_goal ? ', or as soon as every robot is in the goal' : ''}.`;
    this.page(label, el('p', { text: state.instructions }), el('p', { text: limit }), go);
  }

  countdown(state, button) {
    button.disabled = true;
    let left = COUNTDOWN_S;
    const shown = el('p', { id: 'countdown', class: 'countdown', text: String(left) });
    this.body.append(shown);
    const timer = setInterval(async () => {
      left -= 1;
      shown.textContent = String(left);
      if (left > 0) return;
      clearInterval(timer);
      try {
        this.fly(await this.post('start', { position: state.position }));
      } catch (e) {
        this.fail(e.message);
      }
    }, 1000);
  }

  fly(trial) {
    $('study-view').hidden = true;
    $('mission-view').hidden = false;
    const view = new TrialView({
      trial,
      name: `participant ${this.c.pid}`,
      ended: (reason) => this.trialEnded(reason),
      probed: (probe, trialView) => this.probe(probe, trialView),
    });
    view.setWorld(trial.scenario_json);
    view.start();
  }

  // A situation-awareness probe over the hidden map: the number of robots cut off, and the
  // swarm's centre clicked on the map, as the probe asks; sent, the trial goes on.
  probe(probe, view) {
    const asks = (what) => probe.ask.includes(what);
    const count = el('input', { type: 'number', id: 'probe-cut-off', min: '0', max: '100000', step: '1', required: '' });
    const note = el('p', { class: 'note', id: 'probe-note' });
    const form = el('form', { id: 'probe', class: 'probe', 'data-index': String(probe.index) },
      el('h3', { text: 'The trial is paused: answer from memory' }));
    if (asks('cut_off')) form.append(el('p', {}, el('label', {}, 'How many robots are cut off from the swarm? ', count)));
    if (asks('centre')) form.append(el('p', { text: 'Click on the map where the centre of the swarm is.' }));
    form.append(note, el('button', { type: 'submit', text: 'Send and go on' }));
    form.onsubmit = async (e) => {
      e.preventDefault();
      const answers = {};
      if (asks('cut_off')) answers.cut_off = Number(count.value);
      if (asks('centre')) {
        const mark = view.probeMark();
        if (!mark) {
          note.textContent = 'Click on the map first, where you think the swarm\'s centre is.';
          return;
        }
        answers.centre = mark;
      }
      try {
        await this.post('probe', { probe: probe.index, answers });
        form.remove();
        view.answered();
      } catch (err) {
        note.textContent = err.message;
      }
    };
    document.querySelector('#mission-view .stage').append(form);
    (asks('cut_off') ? count : $('map')).focus();
  }

  trialEnded(reason) {
    document.getElementById('probe')?.remove();
    const banner = $('banner');
    banner.hidden = false;
    banner.replaceChildren(el('span', { text: `${REASONS[reason] ?? reason} ` }));
    const next = el('button', { type: 'button', id: 'trial-continue', text: 'Continue' });
    // A fresh page for the next step: a trial's view leaves nothing behind for the next one.
    next.onclick = () => location.reload();
    banner.append(next);
    banner.dataset.ended = reason;
    banner.classList.add('ended');
  }

  questionnaire(state) {
    const [first] = state.questionnaires;
    const form = el('form', { id: 'questionnaire', 'data-name': first.name });
    for (const item of first.items) form.append(itemField(first.name, item));
    form.append(el('button', { type: 'submit', text: 'Send' }));
    form.onsubmit = async (e) => {
      e.preventDefault();
      const answers = {};
      for (const item of first.items) {
        const value = answerOf(form, first.name, item);
        if (value !== null) answers[item.id] = value;
      }
      try {
        this.show(await this.post('answers', { scope: state.scope, questionnaire: first.name, answers }));
      } catch (err) {
        this.fail(err.message);
      }
    };
    const names = { nasa_tlx: 'How demanding was this trial?', sus: 'How usable was the console?' };
    this.page(names[first.name] ?? 'A few questions', form);
  }
}

function fieldName(questionnaire, item) {
  return `${questionnaire}.${item.id}`;
}

// One item as a form field: a slider in steps of 5 for a TLX subscale, a number field, or a row
// of choices (Likert points 1..N, or the choices' texts).
function itemField(questionnaire, item) {
  const name = fieldName(questionnaire, item);
  const required = item.required ? { required: '' } : {};
  const box = el('fieldset', { class: 'item' }, el('legend', { text: item.text }));
  if (item.kind === 'number' && questionnaire === 'nasa_tlx') {
    const out = el('output', { text: '50' });
    const range = el('input', { type: 'range', name, min: '0', max: '100', step: '5', value: '50' });
    range.oninput = () => { out.textContent = range.value; };
    box.append(el('label', {}, 'very low ', range, ' very high '), out);
  } else if (item.kind === 'number') {
    box.append(el('input', { type: 'number', name, min: String(item.min), max: String(item.max), step: 'any', ...required }));
  } else {
    const options = item.kind === 'likert' ? Array.from({ length: item.points }, (_, i) => String(i + 1)) : item.choices;
    options.forEach((option, i) => {
      box.append(el('label', { class: 'choice' }, el('input', { type: 'radio', name, value: option, ...(i === 0 ? required : {}) }), ` ${option}`));
    });
  }
  return box;
}

function answerOf(form, questionnaire, item) {
  const field = form.elements.namedItem(fieldName(questionnaire, item));
  if (!field) return null;
  const value = field.value;
  if (value === '' || value === undefined) return null;
  return item.kind === 'choice' ? value : Number(value);
}
