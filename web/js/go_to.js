// Click-to-go, an assisted pilot: the pilot clicks a point and, until the swarm's main group
// (group.js: the largest group, never the middle of a split swarm, so a straggler neither holds
// the target nor drags the swarm's heading) is within ARRIVE_M of it (or has passed it within
// PASS_M) or the pilot touches any control, the console sends the commands a person would: a
// turn toward the target of at most the keys' step, at PilotInput's rate. The server sees ordinary commands, so recording and replay are unchanged;
// the target is sent as a `go_to` message, which the mission records and announces, so that a
// review shows the intent.
//
// Through a radio with latency (control.link) the frame shown is old and the commands act late,
// so steering by the frame alone overshoots. The assist steers by a prediction instead (a Smith
// predictor): the swarm's heading once the turns already sent but not yet seen have acted, each
// worth mu / (1 + mu) of its angle (eq. 10 on a command tick), and its centroid moved along that
// heading for the loop's latency at the swarm's mean velocity. With no latency the prediction is
// the frame.

import { STEP } from './pilot_input.js';

export const ARRIVE_M = 1.5;
// A swarm that passes the point within PASS_M (and is PASS_MARGIN_M past its closest) arrived too:
// going round again for the last half metre would cost a loop of the swarm's turning circle.
export const PASS_M = 2;
const PASS_MARGIN_M = 0.2;
const GAIN = 0.3; // degrees of command per degree of heading error, as the lab's route pilot

const wrap = (rad) => Math.atan2(Math.sin(rad), Math.cos(rad));
const RAD = Math.PI / 180;

export class GoTo {
  // frame(): the latest frame shown; group(frame): its main group {centroidX, centroidY,
  // meanHeading} (the frame's whole-swarm summary by default); latencyS(): seconds from what the
  // frame shows to when a command sent now acts (uplink + downlink), 0 without a link model;
  // now(): ms, a monotonic clock; changed(target, reason): the target was set ([x, y]) or ended
  // (null, with "arrived" or "cancelled").
  constructor({ frame, group = (f) => f.summary, latencyS = () => 0, now = () => performance.now(), changed }) {
    Object.assign(this, { frame, group, latencyS, now, changed });
    this.target = null;
    this.sent = []; // {at (ms), dAngleDeg} of the commands of the last loop latency
  }

  start(target) {
    this.target = target;
    this.sent = [];
    this.closest = Infinity;
    this.changed(target, null);
  }

  stop(reason) {
    if (!this.target) return;
    this.target = null;
    this.changed(null, reason);
  }

  // Manual input always wins.
  cancel() {
    this.stop('cancelled');
  }

  // Where the swarm is heading and will be once what was sent has acted: {x, y, heading}.
  predicted(summary) {
    const latencyMs = 1000 * this.latencyS();
    const since = this.now() - latencyMs;
    this.sent = this.sent.filter((c) => c.at > since);
    const mu = Number.isFinite(summary.meanMu) ? summary.meanMu : 0;
    const turnDeg = (mu / (1 + mu)) * this.sent.reduce((sum, c) => sum + c.dAngleDeg, 0);
    const heading = summary.meanHeading + turnDeg * RAD;
    // The centroid moves at the mean velocity: the mean speed times the polarization.
    const lead = (summary.meanSpeed * (summary.polarization ?? 1) * latencyMs) / 1000;
    const along = summary.meanHeading + (turnDeg / 2) * RAD;
    return { x: summary.centroidX + lead * Math.cos(along), y: summary.centroidY + lead * Math.sin(along), heading };
  }

  // What it steers by in frame f: the frame's summary with the main group's centroid and mean
  // heading (speed, mu and order stay the whole swarm's).
  steered(f) {
    const g = this.group(f) ?? f.summary;
    return { ...f.summary, centroidX: g.centroidX, centroidY: g.centroidY, meanHeading: g.meanHeading };
  }

  // This period's command, or null when there is nothing to do.
  command() {
    const f = this.frame();
    if (!this.target || !f) return null;
    const s = this.steered(f);
    const distance = Math.hypot(this.target[0] - s.centroidX, this.target[1] - s.centroidY);
    this.closest = Math.min(this.closest, distance);
    if (distance <= ARRIVE_M || (this.closest <= PASS_M && distance >= this.closest + PASS_MARGIN_M)) {
      this.stop('arrived');
      return null;
    }
    const p = this.predicted(s);
    // Will be there once what was sent has acted: nothing to correct (and no turning back).
    if (Math.hypot(this.target[0] - p.x, this.target[1] - p.y) <= ARRIVE_M) return null;
    const errorDeg = wrap(Math.atan2(this.target[1] - p.y, this.target[0] - p.x) - p.heading) / RAD;
    const dAngleDeg = Math.round(Math.max(-STEP.angleDeg, Math.min(STEP.angleDeg, GAIN * errorDeg)) * 1e4) / 1e4;
    if (Math.abs(dAngleDeg) < 0.01) return null;
    this.sent.push({ at: this.now(), dAngleDeg });
    return { dAngleDeg, dSpeed: 0, dZones: 0 };
  }
}
