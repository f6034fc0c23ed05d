// A study's trial as its participant flies it: the live view on the trial's own mission, with the
// trial's pilot key for a token. The participant takes the pilot's seat at once; what a trial
// refuses (pause, reset, the link tools and panel) is hidden, and so is the ghost display when the
// participant's condition or group goes without it. When the server says the trial ended, the
// socket stops (the mission is gone) and `ended(reason)` is called.

import { LiveView } from './live_view.js';
import { buildTakeControl } from './proto.js';
import { $ } from './dom.js';

export class TrialView extends LiveView {
  constructor({ trial, name, ended }) {
    super({ missionId: trial.mission, token: trial.pilot_key, name });
    this.ended = ended;
    this.over = false;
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

  other(m) {
    super.other(m);
    if (m.type !== 'event' || m.kind !== 'trial_end' || this.over) return;
    this.over = true;
    this.input.releaseAll();
    this.socket.stop();
    this.ended(m.reason);
  }
}
