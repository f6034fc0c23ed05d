// The radio on the map, for scenarios with a link model (control.link): the base station and its
// range, each robot ringed by how it hears the operator (amber through other robots, grey dashed
// not at all), and the predicted "ghost" of the swarm: each robot moved along its heading at the
// swarm's mean speed for the latency of the loop (downlink + uplink), where it will be when a
// command sent now acts on what the operator sees now. The ghost helps a pilot steer under delay.

import { FLAG_OUT_OF_REACH, hopsOf } from './proto.js';

const BASE_COLOUR = '#7fd4ff';
const RELAYED_COLOUR = '#ffb347';
const OUT_OF_REACH_COLOUR = '#9aa4ae';
const GHOST_COLOUR = 'rgba(200, 220, 255, 0.7)';

export class RadioOverlay {
  constructor() {
    this.showGhost = true;
    this.ghost = null; // {x: Float64Array, y: Float64Array, leadM, tick}: the last ghost drawn
  }

  // Seconds from what the operator sees to when a command sent now acts.
  static loopLatencyS(link) {
    return link ? (link.uplinkMs + link.downlinkMs) / 1000 : 0;
  }

  drawBase(ctx, link, toScreen, scale) {
    const [bx, by] = toScreen(link.base[0], link.base[1]);
    if (link.rangeM) {
      ctx.strokeStyle = 'rgba(127, 212, 255, 0.35)';
      ctx.lineWidth = 1;
      ctx.setLineDash([8, 6]);
      ctx.beginPath();
      ctx.arc(bx, by, link.rangeM * scale, 0, 2 * Math.PI);
      ctx.stroke();
      ctx.setLineDash([]);
    }
    ctx.fillStyle = BASE_COLOUR;
    ctx.beginPath();
    ctx.moveTo(bx, by - 9);
    ctx.lineTo(bx + 6, by + 5);
    ctx.lineTo(bx - 6, by + 5);
    ctx.closePath();
    ctx.fill();
    ctx.font = '11px sans-serif';
    ctx.fillText('base', bx + 8, by + 4);
  }

  // Rings around robots that hear through others or not at all, and the ghost.
  drawRobots(ctx, frame, link, transform, size) {
    const { x, y, heading, flags } = frame.robots;
    const { s, ox, oy } = transform;
    const relayed = new Path2D();
    const unreached = new Path2D();
    const r = Math.max(size * 1.6, 5);
    for (let i = 0; i < frame.count; i += 1) {
      const sx = ox + x[i] * s;
      const sy = oy - y[i] * s;
      const path = flags[i] & FLAG_OUT_OF_REACH ? unreached : hopsOf(flags[i]) > 0 ? relayed : null;
      if (!path) continue;
      path.moveTo(sx + r, sy);
      path.arc(sx, sy, r, 0, 2 * Math.PI);
    }
    ctx.lineWidth = 1.5;
    ctx.strokeStyle = RELAYED_COLOUR;
    ctx.stroke(relayed);
    ctx.setLineDash([3, 3]);
    ctx.strokeStyle = OUT_OF_REACH_COLOUR;
    ctx.stroke(unreached);
    ctx.setLineDash([]);
    this.ghost = null;
    const lead = RadioOverlay.loopLatencyS(link) * frame.summary.meanSpeed;
    if (!this.showGhost || lead <= 0 || frame.view) return;
    const gx = new Float64Array(frame.count);
    const gy = new Float64Array(frame.count);
    const ghosts = new Path2D();
    for (let i = 0; i < frame.count; i += 1) {
      gx[i] = x[i] + Math.cos(heading[i]) * lead;
      gy[i] = y[i] + Math.sin(heading[i]) * lead;
      const sx = ox + gx[i] * s;
      const sy = oy - gy[i] * s;
      ghosts.moveTo(sx + size, sy);
      ghosts.arc(sx, sy, size, 0, 2 * Math.PI);
    }
    ctx.lineWidth = 1;
    ctx.strokeStyle = GHOST_COLOUR;
    ctx.stroke(ghosts);
    this.ghost = { x: gx, y: gy, leadM: lead, tick: frame.tick };
  }
}
