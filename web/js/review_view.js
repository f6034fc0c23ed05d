// The review of a recorded session: a replay cursor of this viewer's own (hello {replay}), the
// timeline with command and event marks, play/pause, speed 0.25x-16x, step +-1, the session's
// plots from /api/sessions/ID/series, its CSV export and whether every stored hash matched.

import { buildHello, buildReplay } from './proto.js';
import { MissionView, setText } from './mission_view.js';
import { Timeline } from './timeline.js';
import { $ } from './dom.js';
import { nodeQuery } from './cluster.js';


export class ReviewView extends MissionView {
  constructor({ sessionId, node, name, token }) {
    super({ name });
    this.sessionId = sessionId;
    this.node = node;
    // The operator token opens a study trial's session too (PROTOCOL.md "Studies").
    this.token = token;
    this.auth = token ? { headers: { Authorization: `Bearer ${token}` } } : {};
    this.status = null;
    this.timeline = null;
    this.divergence = null;
    this.linkChange = undefined; // the link_conditions event shown (null: the scenario's radio)
    $('live-panel').hidden = true;
    $('review-panel').hidden = false;
    $('timeline-box').hidden = false;
    for (const el of document.querySelectorAll('.pilot-only')) el.hidden = true;
    $('export-csv').href = `/api/sessions/${sessionId}/export.csv?every=30${node ? `&node=${node}` : ''}`;
    $('export-csv').download = `session-${sessionId}.csv`;
    if (token) $('export-csv').onclick = (e) => { e.preventDefault(); this.downloadCsv(); };
    $('replay-play').onclick = () => this.replay(this.status?.playing ? 'pause' : 'play');
    $('replay-back').onclick = () => this.replay('step', { ticks: -1 });
    $('replay-forward').onclick = () => this.replay('step', { ticks: 1 });
    $('replay-speed').onchange = (e) => this.replay('speed', { speed: Number(e.target.value) });
    window.addEventListener('keydown', (e) => {
      if (e.target.closest?.('input, select, textarea')) return;
      if (e.key === ',') this.replay('step', { ticks: -1 });
      else if (e.key === '.') this.replay('step', { ticks: 1 });
      else if (e.key === ' ') { e.preventDefault(); $('replay-play').click(); }
    });
  }

  // The export as a download that carries the token in a header.
  async downloadCsv() {
    const link = $('export-csv');
    const response = await fetch(link.getAttribute('href'), this.auth);
    if (!response.ok) return this.showError(`export: ${(await response.json()).error}`);
    const saved = document.createElement('a');
    saved.href = URL.createObjectURL(await response.blob());
    saved.download = link.download;
    saved.click();
    URL.revokeObjectURL(saved.href);
    return undefined;
  }

  replay(action, options) {
    this.socket.send(buildReplay(action, options));
  }

  hello() {
    return buildHello({ replay: this.sessionId, name: this.name || undefined, node: this.node, token: this.token || undefined });
  }

  joinedLabel() {
    return 'replay';
  }

  // A new connection (the server restarted, or this page's edge died and the next one took over)
  // opens a cursor of its own at tick 0: move it to where this one was, as it was going.
  welcomed() {
    if (this.shownTick === undefined) return;
    const was = this.status;
    this.replay('seek', { tick: this.shownTick });
    if (was?.speed && was.speed !== 1) this.replay('speed', { speed: was.speed });
    if (was?.playing) this.replay('play');
  }

  errorElementId() {
    return 'review-error';
  }

  // The session's record and its series (the series re-simulates the session on the server the
  // first time, which can take a while for a long one).
  async load() {
    const response = await fetch(`/api/sessions/${this.sessionId}${nodeQuery(this.node)}`, this.auth);
    if (!response.ok) throw new Error(`session ${this.sessionId}: ${(await response.json()).error ?? response.status}`);
    const session = await response.json();
    this.session = session;
    this.tickHz = session.tick_hz;
    this.setWorld(session.scenario_json);
    setText('crumbs', `session ${session.id} · ${session.mission_name} · ${session.scenario} · ${session.robots} robots · ${session.end_reason ?? 'still recording'}`);
    this.timeline = new Timeline($('timeline'), {
      lastTick: session.last_tick,
      commands: session.commands,
      events: session.events,
      onSeek: (tick) => this.replay('seek', { tick }),
    });
    this.presence = { clients: [{ id: -1, name: 'you', role: 'replay' }], pilot: null };
    this.showPresence();
    this.loadSeries();
  }

  async loadSeries() {
    const response = await fetch(`/api/sessions/${this.sessionId}/series${nodeQuery(this.node)}`, this.auth);
    if (!response.ok) {
      this.showVerification(null, 'series unavailable');
      return;
    }
    const series = await response.json();
    const times = series.tick.map((t) => t / this.tickHz);
    this.swarmPlot.set(times, series.mean_mu, series.largest_group_fraction, series.polarization);
    this.showVerification(series);
  }

  showVerification(series, failure) {
    const badge = $('verify-badge');
    if (failure) {
      badge.textContent = failure;
      badge.className = 'badge';
      return;
    }
    const diverged = series.divergence_tick ?? this.divergence;
    if (series.verified && diverged === null) {
      badge.textContent = `every hash matched (${series.hashes_checked ?? 'all'} checked)`;
      badge.className = 'badge ok';
    } else {
      badge.textContent = `diverged at tick ${diverged}`;
      badge.className = 'badge bad';
    }
    badge.dataset.verified = String(badge.className.includes('ok'));
  }

  sampleSwarm() {} // the recorded series is plotted whole

  frameShown(frame) {
    this.shownTick = frame.tick;
    this.timeline?.setCursor(frame.tick);
    this.swarmPlot.setMarker(frame.time);
    this.map.setGoTarget(this.lastEventAt('go_to', frame.tick)?.payload.target ?? null);
    this.showRecordedLink(frame.tick);
  }

  // The session's last recorded event of `kind` at or before `tick` (events come in tick order), or null.
  lastEventAt(kind, tick) {
    let last = null;
    for (const e of this.session?.events ?? []) {
      if (e.tick > tick) break;
      if (e.kind === kind) last = e;
    }
    return last;
  }

  // The radio as it was at this tick: the pilot's last recorded change, or the scenario's own.
  showRecordedLink(tick) {
    const change = this.lastEventAt('link_conditions', tick);
    if (change === this.linkChange) return;
    this.linkChange = change;
    this.linkConditionsChanged(change?.payload ?? this.session.scenario_json.control?.link ?? {});
  }

  other(m) {
    if (m.type !== 'replay_status') return;
    this.status = m;
    setText('replay-play', m.playing ? 'Pause' : 'Play');
    $('replay-speed').value = String(m.speed);
    if (m.divergence_tick !== null && this.divergence === null) {
      this.divergence = m.divergence_tick;
      const badge = $('verify-badge');
      badge.textContent = `diverged at tick ${m.divergence_tick}`;
      badge.className = 'badge bad';
      badge.dataset.verified = 'false';
    }
  }
}
