// Recent positions of each robot for the map's trails: a sample every SAMPLE_EVERY ticks, the last
// MAX_SAMPLES of them (about 5 s at 30 Hz), for at most MAX_ROBOTS robots (the lowest indices),
// so that trails of a 10,000-robot swarm cost no more than those of 2,000.

const SAMPLE_EVERY = 3;
const MAX_SAMPLES = 50;
const MAX_ROBOTS = 2000;

export class TrailBuffer {
  constructor() {
    this.clear();
  }

  clear() {
    this.samples = []; // ring of Float32Array(2 * robots)
    this.head = 0;
    this.robots = 0;
    this.lastTick = -1;
    this.scratch = new Float32Array(2 * MAX_SAMPLES);
  }

  // Takes a decoded frame; a replay that jumps back, or a new swarm, starts the trails afresh.
  add(frame) {
    const robots = Math.min(frame.count, MAX_ROBOTS);
    if (robots !== this.robots || frame.tick < this.lastTick || frame.tick - this.lastTick > 30 * SAMPLE_EVERY) {
      this.clear();
      this.robots = robots;
    }
    if (this.lastTick >= 0 && frame.tick - this.lastTick < SAMPLE_EVERY) return;
    this.lastTick = frame.tick;
    let sample;
    if (this.samples.length < MAX_SAMPLES) {
      sample = new Float32Array(2 * robots);
      this.samples.push(sample);
    } else {
      sample = this.samples[this.head]; // the oldest, overwritten
      this.head = (this.head + 1) % MAX_SAMPLES;
    }
    for (let i = 0; i < robots; i += 1) {
      sample[2 * i] = frame.robots.x[i];
      sample[2 * i + 1] = frame.robots.y[i];
    }
  }

  // visit(points, length) per robot, oldest point first; `points` is reused between calls.
  forEachTrail(visit) {
    const n = this.samples.length;
    if (n < 2) return;
    const start = n < MAX_SAMPLES ? 0 : this.head;
    for (let i = 0; i < this.robots; i += 1) {
      for (let k = 0; k < n; k += 1) {
        const s = this.samples[(start + k) % n];
        this.scratch[2 * k] = s[2 * i];
        this.scratch[2 * k + 1] = s[2 * i + 1];
      }
      visit(this.scratch, n);
    }
  }
}
