// A live mission: everything MissionView shows, plus piloting. Only the pilot's controls are
// enabled; an operator (who holds the token) sees Take control, an observer a note saying how to
// become one. Commands come from PilotInput; link tools, pause, resume and reset from buttons.

import { buildCommand, buildGoTo, buildHello, buildMission, buildReleaseControl, buildSetLinkConditions, buildSetLinks, buildTakeControl, frameRobotAt, frameSlotOf, FLAG_LINK_DOWN } from './proto.js';
import { MissionView, setText } from './mission_view.js';
import { PilotInput } from './pilot_input.js';
import { GoTo } from './go_to.js';
import { mainGroup } from './group.js';
import { RadioOverlay } from './radio_overlay.js';
import { $ } from './dom.js';
import { meanLoss } from './world.js';

const MAX_LINKS_PER_MESSAGE = 10000; // PROTOCOL.md limit of set_links.robots
const BURST_LEAVE = 0.1; // bursts of the link panel last 10 commands on average
const MAIN_GROUP_MAX_ROBOTS = 20000; // mainGroupOf(): about 15 ms a frame there

export class LiveView extends MissionView {
  constructor({ missionId, node, token, name, watch = false }) {
    super({ name });
    this.missionId = missionId;
    this.node = node;
    this.token = token;
    this.watch = watch; // an observer that shows the token: the experimenter watching a trial
    this.seq = 0;
    this.paused = false;
    $('review-panel').hidden = true;
    $('live-panel').hidden = false;
    this.input = new PilotInput({
      send: (c) => this.socket.send(buildCommand(this.seq++, c)),
      enabled: () => this.isPilot(),
      onGamepad: (text) => setText('gamepad-state', text),
      buttons: [...document.querySelectorAll('[data-hold]')],
    });
    this.goTo = new GoTo({
      frame: () => this.frame,
      group: (f) => this.mainGroupOf(f),
      latencyS: () => RadioOverlay.loopLatencyS(this.world?.link),
      changed: (target, reason) => {
        this.map.setGoTarget(target);
        if (this.isPilot()) this.socket.send(buildGoTo(target, reason));
      },
    });
    this.input.assist = this.goTo;
    $('take-control').onclick = () => this.socket.send(buildTakeControl());
    $('release-control').onclick = () => this.socket.send(buildReleaseControl());
    $('pause').onclick = () => this.socket.send(buildMission('pause'));
    $('resume').onclick = () => this.socket.send(buildMission('resume'));
    $('reset').onclick = () => {
      if (confirm('Reset the mission? The current session ends and a new one starts.')) this.socket.send(buildMission('reset'));
    };
    $('cut-random').onclick = () => this.cutRandom(Number($('cut-count').value));
    $('restore-all').onclick = () => this.restoreAll();
    $('robot-link').onclick = () => this.toggleLink(this.selected);
    $('link-apply').onclick = () => this.applyLinkConditions();
    $('link-tool').onchange = (e) => $('map').classList.toggle('link-tool', e.target.checked);
    $('my-name').onchange = (e) => {
      localStorage.setItem('swarmpilot.name', e.target.value);
      this.name = e.target.value;
    };
    this.showRole();
  }

  hello() {
    const name = this.name || undefined;
    const where = { name, mission: this.missionId, node: this.node };
    if (this.token && !this.watch) return buildHello({ role: 'operator', token: this.token, ...where });
    return buildHello({ role: 'observer', token: this.watch ? this.token : undefined, ...where });
  }

  isPilot() {
    return this.clientId !== null && this.presence.pilot === this.clientId && this.socket.ws?.readyState === WebSocket.OPEN;
  }

  welcomed(m) {
    this.tickHz = m.mission.tick_hz;
    this.presence = { ...this.presence, pilot: m.pilot };
    setText('crumbs', `mission ${m.mission.id} · ${m.mission.name} · ${m.mission.scenario}`);
    this.showRole();
  }

  connectionState(state, detail) {
    super.connectionState(state, detail);
    if (state !== 'joined') {
      this.clientId = null;
      this.input.releaseAll();
      this.showRole();
    }
  }

  showPresence() {
    super.showPresence();
    this.showRole();
  }

  // Which controls this client may use, and what it is told about why.
  showRole() {
    const pilot = this.isPilot();
    const operator = this.role === 'operator';
    for (const el of document.querySelectorAll('.control, #link-tool')) el.disabled = !pilot;
    $('take-control').hidden = !operator || pilot;
    $('release-control').hidden = !pilot;
    const badge = $('role-badge');
    badge.textContent = pilot ? 'pilot' : this.role ?? 'not joined';
    badge.className = `badge${pilot ? ' ok' : ''}`;
    const pilotName = this.presence.clients.find((c) => c.id === this.presence.pilot)?.name;
    let note;
    if (pilot) note = 'You are the pilot: ← → heading, ↑ ↓ speed, [ ] zones, a gamepad, or the buttons below; click the map to send the swarm there.';
    else if (operator) note = pilotName ? `${pilotName} is piloting. Take control to take over.` : 'Nobody is piloting. Take control to steer the swarm.';
    else if (this.role === 'observer') note = 'You are watching. To pilot, open the operator URL that swarmpilot serve printed (it ends in ?token=…).';
    else note = '';
    setText('pilot-note', note);
    if (!pilot) {
      this.input.releaseAll();
      this.goTo?.cancel(); // no longer ours to steer; a non-pilot's go_to would be refused, so none is sent
    }
  }

  frameShown(frame) {
    this.input.setSuppression(frame.muMax > 0 ? 1 - frame.summary.meanMu / frame.muMax : 0);
    const banner = $('banner');
    banner.hidden = !frame.paused;
    if (frame.paused) banner.textContent = 'Paused';
  }

  other(m) {
    if (m.type === 'event' && m.kind === 'link_conditions') {
      this.linkConditionsChanged(m);
      this.showLinkPanel(m);
    }
    if (m.type === 'event' && m.kind === 'go_to' && m.by !== this.clientId) this.map.setGoTarget(m.target);
    if (m.type === 'event' && m.kind === 'reset') {
      this.lastLiveTick = -1;
      this.swarmPlot.clear();
      this.robotPlot.clear();
      this.map.trails.clear();
    }
  }

  // The panel's fields as the mission's conditions are now.
  showLinkPanel({ loss, uplink, downlink }) {
    const bursty = loss.model === 'gilbert_elliott';
    $('link-loss').value = String(Math.round(100 * meanLoss(loss)));
    $('link-bursts').checked = bursty;
    $('link-uplink').value = String(uplink.latency_ms);
    $('link-downlink').value = String(downlink.latency_ms);
  }

  // Mean loss as Bernoulli loss, or as bursts that lose everything and last 10 commands, whose
  // onset gives the same mean (at most 90 %, where bursts begin on every command).
  applyLinkConditions() {
    const mean = Number($('link-loss').value) / 100;
    const up = Number($('link-uplink').value);
    const down = Number($('link-downlink').value);
    if (!(mean >= 0 && mean <= 1)) return this.showError('radio: loss must be 0 to 100 %');
    if (!(up >= 0 && up <= 60000 && down >= 0 && down <= 60000)) return this.showError('radio: latency must be 0 to 60000 ms');
    const bursts = $('link-bursts').checked;
    const onset = (BURST_LEAVE * mean) / (1 - mean);
    if (bursts && !(onset <= 1)) return this.showError('radio: bursts of 10 commands allow at most 90 % loss');
    const loss = bursts
      ? { model: 'gilbert_elliott', loss_good: 0, loss_bad: 1, good_to_bad: onset, bad_to_good: BURST_LEAVE }
      : { model: 'bernoulli', p: mean };
    this.socket.send(buildSetLinkConditions({ loss, uplink: { latency_ms: up }, downlink: { latency_ms: down } }));
    return undefined;
  }

  // A robot: select it (or, with the link tool, cut or restore it). Empty map, as the pilot:
  // go there (click-to-go).
  // The frame's main group for click-to-go, linked at r_ZOA as the HUD's largest-group figure;
  // once per frame. Null (click-to-go then uses the whole swarm's summary) for a view frame,
  // which holds part of the swarm, and above MAIN_GROUP_MAX_ROBOTS, where grouping every frame
  // would cost more than a frame's time.
  mainGroupOf(frame) {
    if (frame.view || frame.count > MAIN_GROUP_MAX_ROBOTS) return null;
    if (this.mainGroupCache?.frame !== frame) {
      const link = (this.world?.zones.zoa ?? 4) * frame.summary.meanZoneScale;
      this.mainGroupCache = { frame, group: mainGroup(frame, link) };
    }
    return this.mainGroupCache.group;
  }

  clicked(robot, point) {
    if (robot !== null && $('link-tool').checked && this.isPilot()) this.toggleLink(robot);
    else if (robot === null && this.isPilot() && point) this.goTo.start(point);
    else this.select(robot);
  }

  toggleLink(robot) {
    const slot = robot === null || !this.frame ? -1 : frameSlotOf(this.frame, robot);
    if (slot < 0) return;
    const down = (this.frame.robots.flags[slot] & FLAG_LINK_DOWN) !== 0;
    this.socket.send(buildSetLinks([robot], down));
  }

  // The robots the latest frame holds (in a view frame, those in view) whose link is down or up.
  robotsWhere(linkDown) {
    const out = [];
    for (let i = 0; i < (this.frame?.count ?? 0); i += 1) {
      if (((this.frame.robots.flags[i] & FLAG_LINK_DOWN) !== 0) === linkDown) out.push(frameRobotAt(this.frame, i));
    }
    return out;
  }

  cutRandom(k) {
    const candidates = this.robotsWhere(false);
    if (!Number.isInteger(k) || k < 1) {
      this.showError('cut: give a whole number of robots, at least 1');
      return;
    }
    // A partial Fisher-Yates shuffle: K distinct robots whose link is up.
    const n = Math.min(k, candidates.length, MAX_LINKS_PER_MESSAGE);
    for (let i = 0; i < n; i += 1) {
      const j = i + Math.floor(Math.random() * (candidates.length - i));
      [candidates[i], candidates[j]] = [candidates[j], candidates[i]];
    }
    if (n > 0) this.socket.send(buildSetLinks(candidates.slice(0, n).sort((a, b) => a - b), false));
  }

  restoreAll() {
    const down = this.robotsWhere(true);
    for (let i = 0; i < down.length; i += MAX_LINKS_PER_MESSAGE) {
      this.socket.send(buildSetLinks(down.slice(i, i + MAX_LINKS_PER_MESSAGE), true));
    }
  }
}
