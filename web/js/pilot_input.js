// The pilot's inputs turned into commands (PROTOCOL.md `command`, paper eq. 6-10): the keyboard
// (left/right arrows: heading, up/down: speed, [ and ]: zones), a gamepad through the Gamepad API
// (left stick: heading, right stick up/down: speed, triggers: zones) and the on-screen buttons.
// While any input is held a command goes out COMMANDS_PER_S times a second; nothing is sent
// when nothing is held. A gamepad that can rumble does so in proportion to the swarm's mean
// suppression 1 - mu/mu_max, so the pilot feels the swarm resist (the paper's further work).

export const COMMANDS_PER_S = 15;
// Per command, so per second at 15 Hz: 45 degrees of turn, speed x1.56, zones x1.56.
export const STEP = { angleDeg: 3, speed: 0.03, zones: 0.03 };
const DEADZONE = 0.15;
const RUMBLE_EVERY_MS = 250;

const KEYS = { ArrowLeft: 'left', ArrowRight: 'right', ArrowUp: 'faster', ArrowDown: 'slower', '[': 'zones-', ']': 'zones+' };

function axis(value) {
  return Math.abs(value) < DEADZONE ? 0 : value;
}

export class PilotInput {
  // send({dSpeed, dZones, dAngleDeg}); enabled(): whether this client is the pilot;
  // onGamepad(text): describes the connected pad.
  constructor({ send, enabled, onGamepad, buttons }) {
    Object.assign(this, { send, enabled, onGamepad });
    this.held = new Set();
    this.suppression = 0;
    this.lastRumble = 0;
    this.padName = null;
    this.buttons = buttons;
    this.assist = null; // {command(), cancel()}: steers while nothing manual is held (go_to.js)
    this.onKey = (e) => this.key(e);
    window.addEventListener('keydown', this.onKey);
    window.addEventListener('keyup', this.onKey);
    this.onBlur = () => this.releaseAll();
    window.addEventListener('blur', this.onBlur);
    for (const button of buttons) this.bindButton(button);
    this.timer = setInterval(() => this.tick(), 1000 / COMMANDS_PER_S);
  }

  dispose() {
    clearInterval(this.timer);
    window.removeEventListener('keydown', this.onKey);
    window.removeEventListener('keyup', this.onKey);
    window.removeEventListener('blur', this.onBlur);
  }

  // 0 (every robot follows the operator) .. 1 (the swarm ignores the operator).
  setSuppression(value) {
    this.suppression = Math.min(1, Math.max(0, value));
  }

  key(e) {
    const action = KEYS[e.key];
    if (!action || e.target.closest?.('input, select, textarea')) return;
    e.preventDefault();
    if (e.type === 'keydown') this.held.add(action);
    else this.held.delete(action);
    this.showHeld();
  }

  bindButton(button) {
    const action = button.dataset.hold;
    const up = () => { this.held.delete(action); this.showHeld(); };
    button.addEventListener('pointerdown', (e) => {
      if (button.disabled) return;
      this.held.add(action);
      try {
        button.setPointerCapture(e.pointerId); // keeps the hold while a finger slides off
      } catch {
        // a pointer the browser does not track (synthetic events): hold without capture
      }
      this.showHeld();
    });
    button.addEventListener('pointerup', up);
    button.addEventListener('pointercancel', up);
    button.addEventListener('lostpointercapture', up);
  }

  releaseAll() {
    this.held.clear();
    this.showHeld();
  }

  showHeld() {
    for (const b of this.buttons) b.classList.toggle('held', this.held.has(b.dataset.hold));
  }

  // The command the held keys and buttons ask for this period.
  fromHeld() {
    const h = this.held;
    return {
      dAngleDeg: (h.has('left') ? STEP.angleDeg : 0) - (h.has('right') ? STEP.angleDeg : 0),
      dSpeed: (h.has('faster') ? STEP.speed : 0) - (h.has('slower') ? STEP.speed : 0),
      dZones: (h.has('zones+') ? STEP.zones : 0) - (h.has('zones-') ? STEP.zones : 0),
    };
  }

  gamepad() {
    const pads = navigator.getGamepads?.() ?? [];
    for (const pad of pads) {
      if (pad && pad.connected) return pad;
    }
    return null;
  }

  fromGamepad(pad) {
    const speedAxis = pad.axes.length > 3 ? pad.axes[3] : pad.axes[1] ?? 0;
    const trigger = (k) => pad.buttons[k]?.value ?? 0;
    return {
      dAngleDeg: -axis(pad.axes[0] ?? 0) * STEP.angleDeg * 1.5,
      dSpeed: -axis(speedAxis) * STEP.speed * 1.5,
      dZones: (axis(trigger(7)) - axis(trigger(6))) * STEP.zones * 1.5,
    };
  }

  tick() {
    const pad = this.gamepad();
    const name = pad ? pad.id : null;
    if (name !== this.padName) {
      this.padName = name;
      this.onGamepad?.(pad ? `Gamepad: ${pad.id}${pad.vibrationActuator ? ' (rumble)' : ''}` : 'No gamepad (press a button on one to use it)');
    }
    if (!this.enabled()) return;
    const keys = this.fromHeld();
    const stick = pad ? this.fromGamepad(pad) : { dAngleDeg: 0, dSpeed: 0, dZones: 0 };
    const command = {
      dAngleDeg: clamp(keys.dAngleDeg + stick.dAngleDeg, 45),
      dSpeed: clamp(keys.dSpeed + stick.dSpeed, 0.5),
      dZones: clamp(keys.dZones + stick.dZones, 0.5),
    };
    if (command.dAngleDeg !== 0 || command.dSpeed !== 0 || command.dZones !== 0) {
      this.assist?.cancel();
      this.send(command);
    } else {
      const assisted = this.assist?.command();
      if (assisted) this.send(assisted);
    }
    if (pad) this.rumble(pad);
  }

  rumble(pad) {
    const now = performance.now();
    if (!pad.vibrationActuator || now - this.lastRumble < RUMBLE_EVERY_MS || this.suppression < 0.05) return;
    this.lastRumble = now;
    pad.vibrationActuator.playEffect?.('dual-rumble', {
      duration: RUMBLE_EVERY_MS, strongMagnitude: this.suppression, weakMagnitude: this.suppression / 2,
    }).catch(() => {});
  }
}

function clamp(value, limit) {
  return Math.round(Math.min(limit, Math.max(-limit, value)) * 1e4) / 1e4;
}
