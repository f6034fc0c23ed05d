// Home: the running missions and the recorded sessions (newest first, 20 a page), refreshed every
// few seconds, each a link to its live view or its review. On an edge of a cluster the missions
// are every node's, and the sessions those of one node, chosen when there are several.

import { $ } from './dom.js';
import { nodeSuffix } from './cluster.js';

const PAGE = 20;
const REFRESH_MS = 3000;

function item(href, title, meta, data) {
  const li = document.createElement('li');
  const a = document.createElement('a');
  a.href = href;
  a.textContent = title;
  Object.assign(a.dataset, data);
  const small = document.createElement('div');
  small.className = 'meta';
  small.textContent = meta;
  a.append(small);
  li.append(a);
  return li;
}

function empty(text) {
  const li = document.createElement('li');
  li.className = 'empty';
  li.textContent = text;
  return li;
}

function duration(seconds) {
  const m = Math.floor(seconds / 60);
  return m > 0 ? `${m} min ${Math.round(seconds % 60)} s` : `${seconds.toFixed(1)} s`;
}

export class HomeView {
  constructor({ token }) {
    this.offset = 0;
    $('home-view').hidden = false;
    $('crumbs').textContent = 'missions and sessions';
    $('connection').textContent = 'home';
    $('connection').dataset.state = 'live';
    $('role-note').textContent = token
      ? 'You hold the operator token: a mission opens with Take control available.'
      : 'You will watch as an observer. To pilot, open the operator URL that swarmpilot serve printed.';
    $('sessions-newer').onclick = () => { this.offset = Math.max(0, this.offset - PAGE); this.refresh(); };
    $('sessions-older').onclick = () => { this.offset += PAGE; this.refresh(); };
    $('sessions-node').onchange = (e) => { this.node = e.target.value; this.offset = 0; this.refresh(); };
  }

  start() {
    this.refresh();
    setInterval(() => this.refresh(), REFRESH_MS);
  }

  async refresh() {
    try {
      const missions = await fetch('/api/missions').then((r) => r.json());
      this.showNodes(missions);
      const query = `offset=${this.offset}&limit=${PAGE}${this.node ? `&node=${encodeURIComponent(this.node)}` : ''}`;
      const sessions = await fetch(`/api/sessions?${query}`).then((r) => r.json());
      this.showMissions(missions);
      this.showSessions(sessions);
      $('connection').textContent = 'online';
      $('connection').dataset.state = 'live';
    } catch (e) {
      $('connection').textContent = `offline: ${e.message}`;
      $('connection').dataset.state = 'offline';
    }
  }

  // The nodes the missions run on (an edge lists them; a node's own list has none): the sessions
  // shown are one node's, the first until another is chosen.
  showNodes(missions) {
    const nodes = [...new Set(missions.map((m) => m.node).filter(Boolean))].sort();
    if (!nodes.includes(this.node)) this.node = nodes[0];
    const select = $('sessions-node');
    select.parentElement.hidden = nodes.length < 2;
    if (select.options.length !== nodes.length || nodes.some((n, i) => select.options[i].value !== n)) {
      select.replaceChildren(...nodes.map((n) => new Option(n, n)));
    }
    if (this.node) select.value = this.node;
  }

  showMissions(missions) {
    $('missions').replaceChildren(...(missions.length ? missions.map((m) => item(
      `#/live/${m.id}${nodeSuffix(m.node)}`, `${m.name} (${m.scenario})`,
      `mission ${m.id}${m.node ? ` on ${m.node}` : ''} · ${m.robots} robots · ${m.time.toFixed(0)} s · ${m.clients} connected · ${m.pilot === null ? 'no pilot' : 'piloted'}${m.paused ? ' · paused' : ''}`,
      m.node ? { mission: m.id, node: m.node } : { mission: m.id },
    )) : [empty('none running')]));
  }

  showSessions({ total, sessions }) {
    $('sessions').replaceChildren(...(sessions.length ? sessions.map((s) => item(
      `#/review/${s.id}${nodeSuffix(this.node)}`, `#${s.id} ${s.mission_name} (${s.scenario})`,
      `${new Date(s.started_at).toLocaleString()} · ${duration(s.duration_s)} · ${s.robots} robots · ${s.end_reason ?? 'recording now'}`,
      { session: s.id },
    )) : [empty('none recorded')]));
    $('sessions-range').textContent = total ? `${this.offset + 1}–${this.offset + sessions.length} of ${total}` : '';
    $('sessions-newer').disabled = this.offset === 0;
    $('sessions-older').disabled = this.offset + sessions.length >= total;
  }
}
