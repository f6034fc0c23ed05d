// The swarm map on a 2D canvas: walls, obstacles, goal and route, the robots as triangles pointing
// along their heading and coloured by mu, failed links ringed, the zones of the selected robot and
// trails. World coordinates are metres with y up; the camera (camera.js) maps them to CSS pixels.
//
// Drawing 10,000 robots: software rasterising (headless or GPU-less browsers) fills thousands of
// tiny paths slowly (about 100 ms a frame for 10,000 triangles here), so robots smaller than
// SPRITE_MAX_PX are written as pixels into one ImageData (a 3x3 body and a nose pixel ahead of it)
// and composited in one drawImage; larger ones are triangles, one Path2D per colour bucket (8
// fills in all). Robots outside the view are skipped. Trails are pixels too.
//
// A view frame (a large swarm seen in part, PROTOCOL.md "Views") holds only the robots in and
// around the view; the others are drawn as the density grid it carries, a shaded cell per count.

import { Camera } from './camera.js';
import { bindGestures } from './pointer.js';
import { FLAG_LINK_DOWN, frameDecided, frameRobotAt, frameSlotOf } from './proto.js';
import { RadioOverlay } from './radio_overlay.js';
import { TrailBuffer } from './trails.js';

const MU_BUCKETS = 8;
// Red (mu 0: the operator's command fully suppressed) through amber to green (full weight).
const BUCKET_COLOURS = Array.from({ length: MU_BUCKETS }, (_, k) => `hsl(${Math.round((k / (MU_BUCKETS - 1)) * 130)}, 85%, 55%)`);
const MIN_ROBOT_PX = 3; // a robot of a large swarm stays visible when zoomed far out
// A swarm this small is drawn with triangles at least LEGIBLE_MIN_PX (the nose's length from the
// centre): 12 px long and 8 px wide, so that where each robot points shows at any zoom. Only
// thousands of robots, which would cover each other, shrink to pixels.
const LEGIBLE_MAX_ROBOTS = 2000;
const LEGIBLE_MIN_PX = 7;
// Before the first step nothing was decided: mu is not 0 but unknown, drawn grey.
const UNDECIDED_COLOUR = '#8a96a3';
const UNDECIDED_RGBA = packRgba(138, 150, 163);
const SCALE_BAR_MIN_PX = 60;
const SPRITE_MAX_PX = 4; // robots drawn this small or smaller are pixels, not paths
const PICK_RADIUS_PX = 12;
const LINK_DOWN_RGBA = packRgba(255, 92, 240);
const TRAIL_RGBA = packRgba(140, 170, 200, 150);
const BUCKET_RGBA = Array.from({ length: MU_BUCKETS }, (_, k) => packRgba(...hslToRgb((k / (MU_BUCKETS - 1)) * 130, 0.85, 0.55)));
// A ring of 3 px radius around a robot whose link is down.
const RING = Array.from({ length: 16 }, (_, k) => [Math.round(3 * Math.cos((k * Math.PI) / 8)), Math.round(3 * Math.sin((k * Math.PI) / 8))]);

export class MapView {
  constructor(canvas) {
    this.canvas = canvas;
    this.ctx = canvas.getContext('2d');
    this.world = null;
    this.frame = null;
    this.camera = new Camera(() => this.cssSize());
    this.showTrails = false;
    this.showZones = true;
    this.selected = null; // robot index
    this.telemetry = null; // the selected robot's last `robot` message
    this.trails = new TrailBuffer();
    this.radio = new RadioOverlay();
    this.goTarget = null; // click-to-go's target [x, y] in m
    // A situation-awareness probe: the robots are not drawn, only the world and `mark` (the
    // participant's answer [x, y] in m, or null).
    this.probe = null; // { mark }
    this.dirty = true;
    bindGestures(canvas, {
      pan: (dx, dy) => { this.camera.panBy(dx, dy); this.dirty = true; },
      zoom: (px, py, factor) => { this.camera.zoomAt(px, py, factor); this.dirty = true; },
      click: (px, py) => this.onClick?.(px, py),
    });
  }

  setWorld(world) {
    this.world = world;
    this.fitMap();
  }

  setFrame(frame) {
    this.frame = frame;
    if (frame.view) this.trails.clear(); // trails need every robot in every frame
    else this.trails.add(frame);
    this.dirty = true;
  }

  // The world rectangle the canvas shows, [x0, y0, x1, y1].
  shownRect() {
    const { width, height } = this.cssSize();
    const [x0, y1] = this.camera.toWorld(0, 0);
    const [x1, y0] = this.camera.toWorld(width, height);
    return [x0, y0, x1, y1];
  }

  setGoTarget(target) {
    if (target === this.goTarget) return;
    this.goTarget = target;
    this.dirty = true;
  }

  // A crosshair at click-to-go's target.
  drawGoTarget(ctx) {
    this.drawCrosshair(ctx, this.goTarget, '#ffe066');
  }

  drawCrosshair(ctx, [x, y], colour) {
    const [sx, sy] = this.toScreen(x, y);
    ctx.strokeStyle = colour;
    ctx.lineWidth = 2;
    ctx.beginPath();
    ctx.arc(sx, sy, 9, 0, 2 * Math.PI);
    ctx.moveTo(sx - 14, sy);
    ctx.lineTo(sx + 14, sy);
    ctx.moveTo(sx, sy - 14);
    ctx.lineTo(sx, sy + 14);
    ctx.stroke();
  }

  select(index) {
    this.selected = index;
    this.telemetry = null;
    this.dirty = true;
  }

  // --- camera ------------------------------------------------------------------------------

  // The whole map; the camera follows resizes again until the user moves it.
  fitMap() {
    const b = this.world?.bounds ?? this.frame?.bounds;
    if (b) this.camera.fitBox(b[0], b[1], b[2], b[3]);
    this.camera.userMoved = false;
    this.dirty = true;
  }

  fitSwarm() {
    const f = this.frame;
    if (!f) return;
    let x0 = Infinity; let y0 = Infinity; let x1 = -Infinity; let y1 = -Infinity;
    const include = (x, y) => {
      x0 = Math.min(x0, x); x1 = Math.max(x1, x);
      y0 = Math.min(y0, y); y1 = Math.max(y1, y);
    };
    for (let i = 0; i < f.count; i += 1) include(f.robots.x[i], f.robots.y[i]);
    if (f.view) forEachDensityCell(f, (cx0, cy0, cx1, cy1) => { include(cx0, cy0); include(cx1, cy1); });
    if (x0 > x1) return;
    const pad = (this.world?.zones.zoa ?? 2) / 2;
    this.camera.fitBox(x0 - pad, y0 - pad, x1 + pad, y1 + pad);
    this.camera.userMoved = true;
    this.dirty = true;
  }

  cssSize() {
    return { width: this.canvas.clientWidth || 800, height: this.canvas.clientHeight || 600 };
  }

  toScreen(x, y) {
    return this.camera.toScreen(x, y);
  }

  // The robot nearest to a point on the canvas (CSS px), within a few pixels; null when none.
  robotAt(px, py) {
    const f = this.frame;
    if (!f) return null;
    let best = null;
    let bestD2 = PICK_RADIUS_PX * PICK_RADIUS_PX;
    for (let i = 0; i < f.count; i += 1) {
      const [sx, sy] = this.toScreen(f.robots.x[i], f.robots.y[i]);
      const d2 = (sx - px) ** 2 + (sy - py) ** 2;
      if (d2 < bestD2) { bestD2 = d2; best = i; }
    }
    return best === null ? null : frameRobotAt(f, best);
  }

  // --- drawing -----------------------------------------------------------------------------

  // Redraws when something changed; returns true when it drew.
  draw() {
    const dpr = window.devicePixelRatio || 1;
    const { width, height } = this.cssSize();
    const w = Math.round(width * dpr);
    const h = Math.round(height * dpr);
    if (this.canvas.width !== w || this.canvas.height !== h) {
      this.canvas.width = w;
      this.canvas.height = h;
      if (!this.camera.userMoved) this.fitMap();
      this.dirty = true;
    }
    if (!this.dirty) return false;
    this.dirty = false;
    const ctx = this.ctx;
    ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
    ctx.clearRect(0, 0, width, height);
    if (this.world) this.drawWorld(ctx);
    const link = this.world?.link;
    if (link) this.radio.drawBase(ctx, link, (x, y) => this.toScreen(x, y), this.camera.scale);
    if (this.probe) {
      if (this.probe.mark) this.drawCrosshair(ctx, this.probe.mark, '#ff8fd0');
      this.drawScaleBar(ctx, height);
      return true;
    }
    if (this.frame?.view) this.drawDensity(ctx);
    if (this.frame) {
      const size = this.robotSizePx();
      const sprites = size <= SPRITE_MAX_PX;
      if (sprites || this.showTrails) {
        const pixels = this.pixelLayer(w, h);
        if (this.showTrails) this.drawTrailPixels(pixels, dpr);
        if (sprites) this.drawRobotPixels(pixels, dpr);
        this.layerCtx.putImageData(pixels.image, 0, 0);
        ctx.drawImage(this.layer, 0, 0, width, height);
      }
      if (!sprites) this.drawRobots(ctx, width, height, size);
      if (link) this.radio.drawRobots(ctx, this.frame, link, this.camera.transform(), size);
      if (this.selected !== null && frameSlotOf(this.frame, this.selected) >= 0) this.drawSelection(ctx);
    }
    if (this.goTarget) this.drawGoTarget(ctx);
    this.drawScaleBar(ctx, height);
    return true;
  }

  robotSizePx() {
    const legible = (this.frame?.count ?? 0) <= LEGIBLE_MAX_ROBOTS;
    return Math.max(legible ? LEGIBLE_MIN_PX : MIN_ROBOT_PX, (this.world?.robotRadius ?? 0.15) * this.camera.scale * 1.4);
  }

  // A bar of a round length (1, 2 or 5 times a power of ten metres) at least SCALE_BAR_MIN_PX
  // long, in the bottom left corner. Kept in this.scaleBar for the tests.
  drawScaleBar(ctx, height) {
    const perMetre = this.camera.scale;
    const wanted = SCALE_BAR_MIN_PX / perMetre;
    const power = 10 ** Math.floor(Math.log10(wanted));
    const metres = [1, 2, 5, 10].map((k) => k * power).find((m) => m >= wanted);
    const px = metres * perMetre;
    const x = 16;
    const y = height - 18;
    ctx.strokeStyle = '#d7dee6';
    ctx.lineWidth = 2;
    ctx.beginPath();
    ctx.moveTo(x, y - 5);
    ctx.lineTo(x, y);
    ctx.lineTo(x + px, y);
    ctx.lineTo(x + px, y - 5);
    ctx.stroke();
    ctx.fillStyle = '#d7dee6';
    ctx.font = '11px sans-serif';
    const label = metres >= 1000 ? `${metres / 1000} km` : metres >= 1 ? `${metres} m` : `${Math.round(metres * 100)} cm`;
    ctx.fillText(label, x + px + 6, y + 4);
    this.scaleBar = { metres, px, label };
  }

  // An ImageData of the canvas's device-pixel size, cleared, with a 32-bit view; reused.
  pixelLayer(w, h) {
    if (!this.layer || this.layer.width !== w || this.layer.height !== h) {
      this.layer = document.createElement('canvas');
      this.layer.width = w;
      this.layer.height = h;
      this.layerCtx = this.layer.getContext('2d');
      const image = this.layerCtx.createImageData(w, h);
      this.pixels = { image, data: new Uint32Array(image.data.buffer), w, h };
    }
    this.pixels.data.fill(0);
    return this.pixels;
  }

  drawRobotPixels({ data, w, h }, dpr) {
    const { x, y, heading, mu, flags } = this.frame.robots;
    const muScale = this.frame.muMax > 0 ? (MU_BUCKETS - 1) / this.frame.muMax : 0;
    const { s, ox, oy } = this.camera.transform(dpr);
    const nose = 2.5 * Math.max(1, dpr);
    const undecided = !frameDecided(this.frame);
    this.markerPx = { along: 3 / dpr, across: 3 / dpr, pixels: true };
    for (let i = 0; i < this.frame.count; i += 1) {
      const px = Math.round(ox + x[i] * s);
      const py = Math.round(oy - y[i] * s);
      if (px < 4 || py < 4 || px >= w - 4 || py >= h - 4) continue;
      const colour = undecided ? UNDECIDED_RGBA : BUCKET_RGBA[Math.min(MU_BUCKETS - 1, Math.round(mu[i] * muScale))];
      for (let dy = -1; dy <= 1; dy += 1) {
        const row = (py + dy) * w + px;
        data[row - 1] = colour;
        data[row] = colour;
        data[row + 1] = colour;
      }
      data[Math.round(py - Math.sin(heading[i]) * nose) * w + Math.round(px + Math.cos(heading[i]) * nose)] = colour;
      if (flags[i] & FLAG_LINK_DOWN) {
        for (const [dx, dy] of RING) data[(py + dy) * w + px + dx] = LINK_DOWN_RGBA;
      }
    }
  }

  drawTrailPixels({ data, w, h }, dpr) {
    const { s, ox, oy } = this.camera.transform(dpr);
    this.trails.forEachTrail((points, length) => {
      for (let k = 0; k < length; k += 1) {
        const px = Math.round(ox + points[2 * k] * s);
        const py = Math.round(oy - points[2 * k + 1] * s);
        if (px >= 0 && py >= 0 && px < w && py < h) data[py * w + px] = TRAIL_RGBA;
      }
    });
  }

  drawWorld(ctx) {
    const { bounds, walls, obstacles, goal, route } = this.world;
    const line = (x1, y1, x2, y2) => {
      const [a, b] = this.toScreen(x1, y1);
      const [c, d] = this.toScreen(x2, y2);
      ctx.moveTo(a, b);
      ctx.lineTo(c, d);
    };
    if (goal) {
      const [gx0, gy0] = this.toScreen(goal[0], goal[3]);
      const [gx1, gy1] = this.toScreen(goal[2], goal[1]);
      ctx.fillStyle = 'rgba(80, 170, 110, 0.12)';
      ctx.fillRect(gx0, gy0, gx1 - gx0, gy1 - gy0);
      ctx.strokeStyle = 'rgba(110, 200, 140, 0.6)';
      ctx.setLineDash([6, 4]);
      ctx.strokeRect(gx0, gy0, gx1 - gx0, gy1 - gy0);
      ctx.setLineDash([]);
    }
    ctx.fillStyle = '#3a4654';
    for (const polygon of obstacles) {
      ctx.beginPath();
      polygon.forEach(([x, y], k) => {
        const [sx, sy] = this.toScreen(x, y);
        if (k === 0) ctx.moveTo(sx, sy); else ctx.lineTo(sx, sy);
      });
      ctx.closePath();
      ctx.fill();
    }
    ctx.strokeStyle = '#aab6c4';
    ctx.lineWidth = 2;
    ctx.beginPath();
    line(bounds[0], bounds[1], bounds[2], bounds[1]);
    line(bounds[2], bounds[1], bounds[2], bounds[3]);
    line(bounds[2], bounds[3], bounds[0], bounds[3]);
    line(bounds[0], bounds[3], bounds[0], bounds[1]);
    for (const [x1, y1, x2, y2] of walls) line(x1, y1, x2, y2);
    ctx.stroke();
    if (route.length > 1) {
      ctx.strokeStyle = 'rgba(140, 200, 255, 0.45)';
      ctx.lineWidth = 1;
      ctx.setLineDash([3, 5]);
      ctx.beginPath();
      route.forEach(([x, y], k) => {
        const [sx, sy] = this.toScreen(x, y);
        if (k === 0) ctx.moveTo(sx, sy); else ctx.lineTo(sx, sy);
      });
      ctx.stroke();
      ctx.setLineDash([]);
    }
  }

  drawRobots(ctx, width, height, size) {
    const f = this.frame;
    const { x, y, heading, mu, flags } = f.robots;
    const paths = Array.from({ length: MU_BUCKETS }, () => new Path2D());
    const undecided = new Path2D();
    const cut = new Path2D();
    const muScale = f.muMax > 0 ? (MU_BUCKETS - 1) / f.muMax : 0;
    const { s, ox, oy } = this.camera.transform();
    for (let i = 0; i < f.count; i += 1) {
      const sx = ox + x[i] * s;
      const sy = oy - y[i] * s;
      if (sx < -size || sy < -size || sx > width + size || sy > height + size) continue;
      const c = Math.cos(heading[i]);
      const n = -Math.sin(heading[i]); // screen y points down
      const path = !frameDecided(f) ? undecided : paths[Math.min(MU_BUCKETS - 1, Math.round(mu[i] * muScale))];
      path.moveTo(sx + c * size, sy + n * size);
      path.lineTo(sx - c * size * 0.7 - n * size * 0.6, sy - n * size * 0.7 + c * size * 0.6);
      path.lineTo(sx - c * size * 0.7 + n * size * 0.6, sy - n * size * 0.7 - c * size * 0.6);
      path.closePath();
      if (flags[i] & FLAG_LINK_DOWN) {
        cut.moveTo(sx + size * 1.5, sy);
        cut.arc(sx, sy, size * 1.5, 0, 2 * Math.PI);
      }
    }
    for (let k = 0; k < MU_BUCKETS; k += 1) {
      ctx.fillStyle = BUCKET_COLOURS[k];
      ctx.fill(paths[k]);
    }
    ctx.fillStyle = UNDECIDED_COLOUR;
    ctx.fill(undecided);
    // The triangle's extent on screen: from the nose to the tail, and across the tail.
    this.markerPx = { along: 1.7 * size, across: 1.2 * size, pixels: false };
    ctx.strokeStyle = '#ff5cf0';
    ctx.lineWidth = 1.5;
    ctx.stroke(cut);
  }

  // The robots a view frame only counts: each cell shaded by how many it holds, outside the view
  // (inside it every robot is drawn; a cell on its edge holds only those beyond it).
  drawDensity(ctx) {
    const { density, rect } = this.frame.view;
    let most = 0;
    for (const c of density) most = Math.max(most, c);
    if (most === 0) return;
    const { width, height } = this.cssSize();
    const [vx0, vy0] = this.toScreen(rect[0], rect[3]);
    const [vx1, vy1] = this.toScreen(rect[2], rect[1]);
    ctx.save();
    const outside = new Path2D();
    outside.rect(0, 0, width, height);
    outside.rect(vx0, vy0, vx1 - vx0, vy1 - vy0);
    ctx.clip(outside, 'evenodd');
    forEachDensityCell(this.frame, (x0, y0, x1, y1, count) => {
      const [sx0, sy0] = this.toScreen(x0, y1);
      const [sx1, sy1] = this.toScreen(x1, y0);
      ctx.fillStyle = `rgba(120, 170, 230, ${(0.12 + 0.6 * (count / most)).toFixed(3)})`;
      ctx.fillRect(sx0, sy0, sx1 - sx0, sy1 - sy0);
    });
    ctx.restore();
  }

  drawSelection(ctx) {
    const f = this.frame;
    const i = frameSlotOf(f, this.selected);
    const [sx, sy] = this.toScreen(f.robots.x[i], f.robots.y[i]);
    if (this.showZones) {
      const zones = this.telemetry?.zones ?? scaleZones(this.world?.zones, f.summary.meanZoneScale);
      const styles = [['zor', 'rgba(255, 110, 110, 0.8)'], ['zoo', 'rgba(255, 210, 120, 0.7)'], ['zoa', 'rgba(120, 200, 255, 0.6)']];
      ctx.lineWidth = 1;
      for (const [key, colour] of styles) {
        if (!zones?.[key]) continue;
        ctx.strokeStyle = colour;
        ctx.beginPath();
        ctx.arc(sx, sy, zones[key] * this.camera.scale, 0, 2 * Math.PI);
        ctx.stroke();
      }
    }
    ctx.strokeStyle = '#ffffff';
    ctx.lineWidth = 2;
    ctx.beginPath();
    ctx.arc(sx, sy, Math.max(8, (this.world?.robotRadius ?? 0.15) * this.camera.scale * 2.5), 0, 2 * Math.PI);
    ctx.stroke();
  }
}

// visit(x0, y0, x1, y1, count) for each non-empty cell of a view frame's density grid (m).
function forEachDensityCell(frame, visit) {
  const { cols, rows, density } = frame.view;
  const [bx0, by0, bx1, by1] = frame.bounds;
  const w = (bx1 - bx0) / cols;
  const h = (by1 - by0) / rows;
  for (let r = 0; r < rows; r += 1) {
    for (let c = 0; c < cols; c += 1) {
      const count = density[r * cols + c];
      if (count > 0) visit(bx0 + c * w, by0 + r * h, bx0 + (c + 1) * w, by0 + (r + 1) * h, count);
    }
  }
}

// An RGBA colour as the little-endian 32-bit word an ImageData's Uint32Array view holds.
function packRgba(r, g, b, a = 255) {
  return ((a << 24) | (b << 16) | (g << 8) | r) >>> 0;
}

function hslToRgb(hue, saturation, lightness) {
  const c = (1 - Math.abs(2 * lightness - 1)) * saturation;
  const h = hue / 60;
  const x = c * (1 - Math.abs((h % 2) - 1));
  const [r, g, b] = h < 1 ? [c, x, 0] : h < 2 ? [x, c, 0] : h < 3 ? [0, c, x] : [0, x, c];
  const m = lightness - c / 2;
  return [r, g, b].map((v) => Math.round((v + m) * 255));
}

function scaleZones(zones, scale) {
  if (!zones) return null;
  return { zor: zones.zor * scale, zoo: zones.zoo * scale, zoa: zones.zoa * scale };
}
