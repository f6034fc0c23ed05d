// Interest management for large swarms (PROTOCOL.md "Views"): when the swarm is large and the map
// shows only part of the world, the console asks the server for the robots in and around what it
// shows, and a density grid of the rest, instead of every robot in every frame. It tells the
// server again when the picture has moved beyond the margin it asked for or zoomed in a lot, at
// most a few times a second; showing the whole world, or a small swarm, returns to whole frames.

import { buildView } from './proto.js';

export const VIEW_MIN_ROBOTS = 20000; // below this, whole frames are small enough
const MARGIN = 0.25; // of the shown width and height, asked for on every side
const MIN_INTERVAL_MS = 200;
const MAX_COORDINATE = 1e7; // m, the protocol's limit

export class ViewTracker {
  // send(text): sends a client message.
  constructor(send) {
    this.send = send;
    this.forget();
  }

  // After a (re)connection the server knows no view.
  forget() {
    this.sent = null; // {rect, pixels} last asked for, null: whole frames
    this.lastSentAt = -Infinity;
  }

  // Called every animation frame: `shown` the world rectangle the map shows [x0, y0, x1, y1],
  // `pixels` its CSS size [w, h], `bounds` the world's, `swarmCount` robots in the swarm.
  update(shown, pixels, bounds, swarmCount, now = performance.now()) {
    const want = this.wanted(shown, pixels, bounds, swarmCount);
    if (!this.needsSending(want, shown) || now - this.lastSentAt < MIN_INTERVAL_MS) return;
    this.send(buildView(want ? want.rect : null, want?.pixels));
    this.sent = want;
    this.lastSentAt = now;
  }

  wanted(shown, pixels, bounds, swarmCount) {
    if (swarmCount < VIEW_MIN_ROBOTS || !bounds) return null;
    const [x0, y0, x1, y1] = shown;
    const mx = (x1 - x0) * MARGIN;
    const my = (y1 - y0) * MARGIN;
    const clampC = (v) => Math.max(-MAX_COORDINATE, Math.min(MAX_COORDINATE, v));
    const rect = [clampC(x0 - mx), clampC(y0 - my), clampC(x1 + mx), clampC(y1 + my)];
    if (rect[0] <= bounds[0] && rect[1] <= bounds[1] && rect[2] >= bounds[2] && rect[3] >= bounds[3]) return null;
    const clampP = (v) => Math.max(16, Math.min(16384, Math.round(v)));
    return { rect, pixels: [clampP(pixels[0]), clampP(pixels[1])] };
  }

  needsSending(want, shown) {
    if (!want || !this.sent) return want !== this.sent;
    const [sx0, sy0, sx1, sy1] = this.sent.rect;
    const [x0, y0, x1, y1] = shown;
    const covered = x0 >= sx0 && y0 >= sy0 && x1 <= sx1 && y1 <= sy1;
    const zoomedIn = (sx1 - sx0) > 3 * (want.rect[2] - want.rect[0]);
    const resized = want.pixels[0] !== this.sent.pixels[0] || want.pixels[1] !== this.sent.pixels[1];
    return !covered || zoomedIn || resized;
  }
}
