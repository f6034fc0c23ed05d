// A study's trial as its participant flies it: the live view on the trial's own mission, with the
// trial's pilot key for a token. The participant takes the pilot's seat at once; what a trial
// refuses (pause, reset, the link tools and panel) is hidden, and so is the ghost display when the
// participant's condition or group goes without it. When the server says the trial ended, the
// socket stops (the mission is gone) and `ended(reason)` is called. A situation-awareness probe
// (the event `probe`: the trial is frozen) hides the robots and the figures and hands the probe to
// `probed(probe, view)`; a click on the map then marks the swarm's centre, and `answered()` shows
// the swarm again.

import { LiveView } from './live_view.js';
import { buildTakeControl } from './proto.js';
import { $ } from './dom.js';

export class TrialView extends LiveView {
  constructor({ trial, name, ended, probed }) {
    super({ missionId: trial.mission, token: trial.pilot_key, name });
    this.ended = ended;
    this.probed = probed;
    this.over = false;
    const piloting = this.input.enabled;
    this.input.enabled = () => piloting() && !this.map.probe;
    this.ghost = trial.console.ghost;
    document.body.classList.add('participant');
    if (!this.ghost) this.map.radio.showGhost = false;
  }

  showLink() {
    super.showLink();
    if (!this.ghost) $('ghost-option').hidden = true;
  }

  // The banner says why the trial ended; a frame still waiting to be drawn must not hide it.
  frameShown(frame) {
    if (!this.over) super.frameShown(frame);
  }

  welcomed(m) {
    super.welcomed(m);
    if (m.pilot !== this.clientId) this.socket.send(buildTakeControl());
  }

  clicked(robot, point) {
    if (!this.map.probe) super.clicked(robot, point);
    else if (point) {
      this.map.probe.mark = point;
      this.map.dirty = true;
    }
  }

  // The centre marked on the map during a probe, or null.
  probeMark() {
    return this.map.probe?.mark ?? null;
  }

  answered() {
    this.map.probe = null;
    this.map.dirty = true;
    document.body.classList.remove('probing');
  }

  other(m) {
    super.other(m);
    if (m.type !== 'event' || this.over) return;
    if (m.kind === 'probe') {
      this.input.releaseAll();
      this.goTo.cancel();
      this.map.probe = { mark: null };
      this.map.dirty = true;
      document.body.classList.add('probing');
      this.probed(m, this);
      return;
    }
    if (m.kind !== 'trial_end') return;
    this.over = true;
    this.answered();
    this.input.releaseAll();
    this.socket.stop();
    this.ended(m.reason);
  }
}
