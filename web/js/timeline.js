// The review's timeline: the whole session from tick 0 to its last tick, commands as short blue
// marks, events as taller marks coloured by kind, and the cursor. Clicking or dragging seeks;
// while dragging, seeks go out at most SEEKS_PER_S times a second and the last one on release.

const SEEKS_PER_S = 8;
const EVENT_COLOURS = {
  take_control: '#8de0a0', release_control: '#9aa7b4', links: '#ff5cf0', pause: '#ffd27a',
  resume: '#ffd27a', reset: '#ff9a9a', join: '#4a5a6a', leave: '#4a5a6a', go_to: '#ffe066',
};

export class Timeline {
  constructor(canvas, { lastTick, commands, events, onSeek }) {
    Object.assign(this, { canvas, lastTick: Math.max(1, lastTick), commands, events, onSeek });
    this.cursor = 0;
    this.dragging = false;
    this.lastSeek = 0;
    this.bind();
    new ResizeObserver(() => this.draw()).observe(canvas);
  }

  setCursor(tick) {
    if (this.dragging) return;
    this.cursor = tick;
    this.draw();
  }

  tickAt(clientX) {
    const r = this.canvas.getBoundingClientRect();
    const f = Math.min(1, Math.max(0, (clientX - r.left - 6) / Math.max(1, r.width - 12)));
    return Math.round(f * this.lastTick);
  }

  bind() {
    const seek = (e, force) => {
      this.cursor = this.tickAt(e.clientX);
      this.draw();
      const now = performance.now();
      if (force || now - this.lastSeek >= 1000 / SEEKS_PER_S) {
        this.lastSeek = now;
        this.onSeek(this.cursor);
      }
    };
    this.canvas.addEventListener('pointerdown', (e) => {
      this.canvas.setPointerCapture(e.pointerId);
      this.dragging = true;
      seek(e, true);
    });
    this.canvas.addEventListener('pointermove', (e) => { if (this.dragging) seek(e, false); });
    const end = (e) => {
      if (!this.dragging) return;
      seek(e, true);
      this.dragging = false;
    };
    this.canvas.addEventListener('pointerup', end);
    this.canvas.addEventListener('pointercancel', () => { this.dragging = false; });
  }

  draw() {
    const dpr = window.devicePixelRatio || 1;
    const width = this.canvas.clientWidth;
    const height = this.canvas.clientHeight;
    this.canvas.width = Math.round(width * dpr);
    this.canvas.height = Math.round(height * dpr);
    const ctx = this.canvas.getContext('2d');
    ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
    ctx.clearRect(0, 0, width, height);
    const x = (tick) => 6 + (tick / this.lastTick) * (width - 12);
    ctx.fillStyle = '#26303a';
    ctx.fillRect(6, height / 2 - 2, width - 12, 4);
    ctx.fillStyle = 'rgba(140, 200, 255, 0.7)';
    for (const c of this.commands) ctx.fillRect(x(c.tick), height / 2 - 7, 1, 5);
    for (const e of this.events) {
      ctx.fillStyle = EVENT_COLOURS[e.kind] ?? '#dde3ea';
      ctx.fillRect(x(e.tick) - 1, height / 2 + 3, 2, 12);
    }
    ctx.fillStyle = '#ffd27a';
    ctx.fillRect(x(this.cursor) - 1.5, 2, 3, height - 4);
  }
}
