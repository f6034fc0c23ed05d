// Click-to-go, an assisted pilot (issue 24): the pilot clicks a point and, until the swarm's
// centroid is within ARRIVE_M of it or the pilot touches any control, the console sends the
// commands a person would: a turn toward the target of at most the keys' step, at PilotInput's
// rate. The server sees ordinary commands, so recording and replay are unchanged; the target is
// sent as a `go_to` message, which the mission records and announces, so a review shows intent.

import { STEP } from './pilot_input.js';

export const ARRIVE_M = 1.5;
const GAIN = 0.3; // degrees of command per degree of heading error, as the lab's route pilot

const wrap = (rad) => Math.atan2(Math.sin(rad), Math.cos(rad));

export class GoTo {
  // frame(): the latest frame shown; changed(target, reason): the target was set ([x, y]) or
  // ended (null, with "arrived" or "cancelled").
  constructor({ frame, changed }) {
    Object.assign(this, { frame, changed });
    this.target = null;
  }

  start(target) {
    this.target = target;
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

  // This period's command, or null when there is nothing to do.
  command() {
    const f = this.frame();
    if (!this.target || !f) return null;
    const s = f.summary;
    const dx = this.target[0] - s.centroidX;
    const dy = this.target[1] - s.centroidY;
    if (Math.hypot(dx, dy) <= ARRIVE_M) {
      this.stop('arrived');
      return null;
    }
    const errorDeg = (wrap(Math.atan2(dy, dx) - s.meanHeading) * 180) / Math.PI;
    const dAngleDeg = Math.max(-STEP.angleDeg, Math.min(STEP.angleDeg, GAIN * errorDeg));
    if (Math.abs(dAngleDeg) < 0.01) return null;
    return { dAngleDeg: Math.round(dAngleDeg * 1e4) / 1e4, dSpeed: 0, dZones: 0 };
  }
}
