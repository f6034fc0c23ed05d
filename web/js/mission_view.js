// What the live view and the review share: the socket, the map, the HUD, the presence list, the
// selected robot (and its `focus` telemetry) and the two plots. Frames are decoded in the
// animation frame that draws them, so a frame that is never shown costs nothing but its bytes.

import { decodeFrame, buildFocus, frameDecided, frameSlotOf, frameSwarmCount, hopsOf, FLAG_IN_CONTACT, FLAG_LINK_DOWN, FLAG_OUT_OF_REACH } from './proto.js';
import { MapView } from './map_view.js';
import { SwarmSocket } from './socket.js';
import { ViewTracker } from './view_tracker.js';
import { linkConditions, worldFromScenario } from './world.js';
import { largestGroupFraction } from './group.js';
import { robotPlot, swarmPlot } from './plots.js';
import { $ } from './dom.js';

const SWARM_SAMPLE_EVERY_MS = 200;
const GROUP_TIME_SHARE = 20;
const ROBOT_SAMPLE_EVERY_TICKS = 3;
const DRAW_SAMPLES_KEPT = 600;

export function setText(id, text) {
  const el = $(id);
  if (el.textContent !== text) el.textContent = text;
}

export const fixed = (value, digits) => (Number.isFinite(value) ? value.toFixed(digits) : '–');

export class MissionView {
  constructor({ name }) {
    this.name = name;
    this.map = new MapView($('map'));
    this.world = null;
    this.frame = null;
    this.pendingFrame = null;
    this.clientId = null;
    this.role = null;
    this.selected = null;
    this.telemetry = null;
    this.tickHz = 30;
    this.presence = { clients: [], pilot: null };
    this.lastSwarmSample = 0;
    this.framesDropped = 0;
    this.lastLiveTick = -1;
    // Read by the browser benchmark and tests: frames received and what decode + draw cost.
    this.stats = { received: 0, bytes: 0, drawn: 0, drawMs: [] };
    window.swarmpilot = this;
    this.swarmPlot = swarmPlot($('swarm-plot'), 600);
    this.robotPlot = robotPlot($('robot-plot'), 600);
    this.map.onClick = (px, py) => this.clicked(this.map.robotAt(px, py), this.map.camera.toWorld(px, py));
    $('fit-map').onclick = () => this.map.fitMap();
    $('fit-swarm').onclick = () => this.map.fitSwarm();
    $('show-trails').onchange = (e) => { this.map.showTrails = e.target.checked; this.map.dirty = true; };
    $('show-zones').onchange = (e) => { this.map.showZones = e.target.checked; this.map.dirty = true; };
    $('show-ghost').onchange = (e) => { this.map.radio.showGhost = e.target.checked; this.map.dirty = true; };
    $('robot-clear').onclick = () => this.select(null);
    $('help-open').onclick = () => this.openHelp();
    window.addEventListener('keydown', (e) => {
      if (e.key === '?' && !e.target.closest?.('input, select, textarea')) this.openHelp();
    });
    $('my-name').value = name;
    this.views = new ViewTracker((text) => this.socket.send(text));
    this.socket = new SwarmSocket({
      hello: () => this.hello(),
      onMessage: (m) => this.message(m),
      onFrame: (data) => this.frameArrived(data),
      onState: (state, detail) => this.connectionState(state, detail),
    });
  }

  start() {
    this.socket.start();
    const loop = () => {
      this.animate();
      requestAnimationFrame(loop);
    };
    requestAnimationFrame(loop);
  }

  setWorld(scenario) {
    this.world = worldFromScenario(scenario);
    this.map.setWorld(this.world);
    for (const el of document.querySelectorAll('.link-only')) el.hidden = !this.world.link;
    if (this.world.link && this.conditions) this.world.link = linkConditions(this.world.link, this.conditions);
    this.showLink();
  }

  // A `link_conditions` event (also sent on joining): the link panel changed the loss or the
  // delays. It may come before the scenario does; setWorld applies it then.
  linkConditionsChanged(conditions) {
    this.conditions = conditions;
    if (!this.world?.link) return;
    this.world.link = linkConditions(this.world.link, conditions);
    this.map.dirty = true;
    this.showLink();
  }

  showLink() {
    const link = this.world?.link;
    $('ghost-option').hidden = !link || link.uplinkMs + link.downlinkMs <= 0;
    if (!link) return;
    const loss = `loss ${(100 * link.loss).toFixed(0)} %${link.bursty ? ' (bursts)' : ''}`;
    setText('hud-link', `${loss} · up ${link.uplinkMs} ms · down ${link.downlinkMs} ms`);
  }

  animate() {
    const began = performance.now();
    if (this.pendingFrame) {
      const data = this.pendingFrame;
      this.pendingFrame = null;
      try {
        this.showFrame(decodeFrame(data));
      } catch (e) {
        this.showError(`a state frame did not decode: ${e.message}`);
      }
    }
    if (this.frame) {
      const { width, height } = this.map.cssSize();
      this.views.update(this.map.shownRect(), [width, height], this.world?.bounds ?? this.frame.bounds,
        frameSwarmCount(this.frame));
    }
    if (this.map.draw()) {
      this.stats.drawn += 1;
      this.stats.drawMs.push(performance.now() - began);
      if (this.stats.drawMs.length > DRAW_SAMPLES_KEPT) this.stats.drawMs.shift();
    }
  }

  // Every frame that arrives counts; only the newest waiting one is decoded and drawn. A gap in
  // the live ticks is frames the server skipped for this client (a slow link): "frames dropped".
  frameArrived(data) {
    this.stats.received += 1;
    this.stats.bytes += data.byteLength;
    this.pendingFrame = data;
    if (data.byteLength < 16) return;
    const view = new DataView(data);
    if (view.getUint8(5) !== 1) return;
    const tick = Number(view.getBigUint64(8, true));
    if (this.lastLiveTick >= 0 && tick > this.lastLiveTick + 1) this.framesDropped += tick - this.lastLiveTick - 1;
    this.lastLiveTick = tick;
  }

  showFrame(frame) {
    this.frame = frame;
    this.map.setFrame(frame);
    if (!this.world) this.map.fitMap();
    this.updateHud(frame);
    const now = performance.now();
    if (now - this.lastSwarmSample >= SWARM_SAMPLE_EVERY_MS) {
      this.lastSwarmSample = now;
      this.sampleSwarm(frame);
    }
    this.frameShown(frame);
  }

  // Live: a sample every 200 ms; the review overrides this with the recorded series.
  sampleSwarm(frame) {
    const zoa = (this.world?.zones.zoa ?? 4) * frame.summary.meanZoneScale;
    const mean = frame.muMax > 0 ? frame.summary.meanMu / frame.muMax : 0;
    this.swarmPlot.push(frame.time, mean, this.groupFraction(frame, zoa), frame.summary.polarization);
  }

  // The largest group's share, recomputed so that it takes at most 1/GROUP_TIME_SHARE of the
  // time (73 ms for 100,000 robots): large swarms show the last value between computations. A
  // view frame holds part of the swarm: no fraction from it.
  groupFraction(frame, zoa) {
    if (frame.view) return null;
    const now = performance.now();
    if (this.group && now < this.group.due) return this.group.value;
    const value = largestGroupFraction(frame, zoa);
    const took = performance.now() - now;
    this.group = { value, due: now + GROUP_TIME_SHARE * took };
    return value;
  }

  frameShown() {}

  updateHud(frame) {
    const s = frame.summary;
    let contacts = 0;
    for (let i = 0; i < frame.count; i += 1) if (frame.robots.flags[i] & FLAG_IN_CONTACT) contacts += 1;
    setText('hud-tick', String(frame.tick));
    setText('hud-time', `${frame.time.toFixed(1)} s`);
    setText('hud-speed', `${fixed(s.meanSpeed, 2)} m/s`);
    setText('hud-zones', `×${fixed(s.meanZoneScale, 2)}`);
    const decided = frameDecided(frame);
    setText('hud-mean-mu', decided ? fixed(s.meanMu, 2) : '—');
    setText('hud-min-mu', decided ? fixed(s.minMu, 2) : '—');
    setText('hud-contacts', frame.view ? `${contacts} in view` : String(contacts));
    setText('hud-robots', String(frameSwarmCount(frame)));
    setText('hud-dropped', String(this.framesDropped));
    if (this.world?.link) {
      let reached = 0;
      let relayed = 0;
      for (let i = 0; i < frame.count; i += 1) {
        const f = frame.robots.flags[i];
        if (!(f & FLAG_OUT_OF_REACH)) reached += 1;
        if (!(f & FLAG_OUT_OF_REACH) && hopsOf(f) > 0) relayed += 1;
      }
      setText('hud-reach', `${reached} of ${frame.count}${relayed ? `, ${relayed} relayed` : ''}`);
    }
    setText('hud-ping', this.socket.rttMs === null ? '–' : `${this.socket.rttMs.toFixed(0)} ms`);
    if (this.selected !== null && frameSlotOf(frame, this.selected) >= 0) this.updateRobotPanel(frame);
  }

  connectionState(state, detail = '') {
    const el = $('connection');
    const label = { connecting: 'connecting…', joined: this.joinedLabel(), reconnecting: 'reconnecting', closed: 'closed' }[state];
    el.dataset.state = state === 'joined' ? this.joinedLabel() : state;
    el.textContent = detail ? `${label}: ${detail}` : label;
    if (state === 'reconnecting') this.lastLiveTick = -1;
  }

  joinedLabel() {
    return 'live';
  }

  message(m) {
    switch (m.type) {
      case 'welcome':
        this.clientId = m.client_id;
        this.role = m.role;
        this.views.forget();
        this.welcomed(m);
        if (this.selected !== null) this.socket.send(buildFocus(this.selected));
        break;
      case 'presence':
        this.presence = m;
        this.showPresence();
        break;
      case 'robot':
        this.robotTelemetry(m);
        break;
      case 'error':
        this.showError(`${m.code}: ${m.message}`);
        break;
      default:
        this.other(m);
    }
  }

  openHelp() {
    const help = $('help');
    if (!help.open) help.showModal();
  }

  welcomed() {}
  other() {}

  showError(text) {
    const el = $(this.errorElementId());
    el.textContent = text;
    clearTimeout(this.errorTimer);
    this.errorTimer = setTimeout(() => { el.textContent = ''; }, 6000);
  }

  errorElementId() {
    return 'last-error';
  }

  showPresence() {
    const list = $('presence');
    const { clients, pilot } = this.presence;
    list.replaceChildren(...clients.map((c) => {
      const li = document.createElement('li');
      li.dataset.client = c.id;
      li.dataset.role = c.role;
      const star = c.id === pilot ? '★ ' : '';
      li.textContent = `${star}${c.name} · ${c.id === pilot ? 'pilot' : c.role}${c.id === this.clientId ? ' (you)' : ''}`;
      if (c.id === pilot) li.classList.add('pilot-mark');
      return li;
    }));
    // A crowd is named in part (PROTOCOL.md `presence`): the rest as a number.
    const count = this.presence.count ?? clients.length;
    if (count > clients.length) {
      const more = document.createElement('li');
      more.textContent = `… and ${count - clients.length} more observers`;
      list.append(more);
    }
    const pilotClient = clients.find((c) => c.id === pilot);
    setText('hud-pilot', pilotClient ? pilotClient.name : 'nobody');
    setText('hud-watchers', String(count));
  }

  // --- the selected robot ------------------------------------------------------------------

  clicked(robot) {
    this.select(robot);
  }

  select(robot) {
    this.selected = robot;
    this.map.select(robot);
    this.robotPlot.clear();
    $('robot-panel').hidden = robot === null;
    $('robot-plot-hint').hidden = robot !== null;
    this.socket.send(buildFocus(robot));
    if (robot !== null) setText('robot-id', `#${robot}`);
  }

  robotTelemetry(m) {
    if (m.robot !== this.selected) return;
    this.map.telemetry = m;
    this.map.dirty = true;
    this.telemetry = m;
    if (m.mu !== null && m.tick % ROBOT_SAMPLE_EVERY_TICKS === 0) {
      const hz = this.tickHz ?? 30;
      this.robotPlot.push(m.tick / hz, m.mu, m.d_n, m.d_o);
    }
  }

  updateRobotPanel(frame) {
    const i = frameSlotOf(frame, this.selected);
    const t = this.telemetry?.robot === this.selected ? this.telemetry : null;
    const linkDown = (frame.robots.flags[i] & FLAG_LINK_DOWN) !== 0;
    const parts = [
      `μ ${frameDecided(frame) ? fixed(t?.mu ?? frame.robots.mu[i], 2) : '—'}`,
      `d_N ${fixed(t?.d_n, 2)} m`, `d_O ${fixed(t?.d_o, 2)} m`,
      t ? `zones ${fixed(t.zones.zor, 2)} / ${fixed(t.zones.zoo, 2)} / ${fixed(t.zones.zoa, 2)} m` : '',
      t ? `${fixed(t.speed, 2)} m/s` : '',
      linkDown ? 'link DOWN' : 'link up',
      t && 'hops' in t ? (t.hops === null ? 'out of reach' : t.hops === 0 ? 'heard from the base' : `heard through ${t.hops} robot${t.hops > 1 ? 's' : ''}`) : '',
      t?.recent_loss !== undefined && t.recent_loss !== null ? `lost ${(100 * t.recent_loss).toFixed(0)} % of the last commands` : '',
    ];
    setText('robot-facts', parts.filter(Boolean).join(' · '));
    setText('robot-link', linkDown ? 'Restore link' : 'Cut link');
  }
}
