// The map's camera: which world point is at the canvas centre and how many CSS pixels a metre
// spans. World coordinates are metres with y up, screen coordinates CSS pixels with y down; every
// drawing path takes its numbers from transform(), so the mapping is written once.

const MIN_SCALE = 0.05; // CSS px per metre: a 20 km wide world still fits a screen
const MAX_SCALE = 5000;

export class Camera {
  // size(): the canvas's CSS size, {width, height}.
  constructor(size) {
    this.size = size;
    this.scale = 10; // CSS px per metre
    this.centre = [0, 0]; // the world point at the canvas centre
    this.userMoved = false; // panned, zoomed or fitted to the swarm since the last fitMap
  }

  // screen = (world * s + o) per axis, with y mirrored: x_px = ox + x * s, y_px = oy - y * s.
  // `pixelsPerCss` > 1 gives the mapping in device pixels.
  transform(pixelsPerCss = 1) {
    const { width, height } = this.size();
    const s = this.scale * pixelsPerCss;
    return { s, ox: (width / 2) * pixelsPerCss - this.centre[0] * s, oy: (height / 2) * pixelsPerCss + this.centre[1] * s };
  }

  toScreen(x, y) {
    const { s, ox, oy } = this.transform();
    return [ox + x * s, oy - y * s];
  }

  toWorld(px, py) {
    const { s, ox, oy } = this.transform();
    return [(px - ox) / s, (oy - py) / s];
  }

  // Shows the box [x0, x1] x [y0, y1] (m) whole, with a margin in CSS px.
  fitBox(x0, y0, x1, y1, marginPx = 24) {
    const { width, height } = this.size();
    const w = Math.max(x1 - x0, 1e-3);
    const h = Math.max(y1 - y0, 1e-3);
    this.scale = clampScale(Math.min((width - 2 * marginPx) / w, (height - 2 * marginPx) / h));
    this.centre = [(x0 + x1) / 2, (y0 + y1) / 2];
  }

  // Zooms by `factor` keeping the world point under (px, py) where it is.
  zoomAt(px, py, factor) {
    const [wx, wy] = this.toWorld(px, py);
    this.scale = clampScale(this.scale * factor);
    const [ax, ay] = this.toWorld(px, py);
    this.centre = [this.centre[0] + wx - ax, this.centre[1] + wy - ay];
    this.userMoved = true;
  }

  // Moves the picture by (dx, dy) CSS px.
  panBy(dx, dy) {
    this.centre = [this.centre[0] - dx / this.scale, this.centre[1] + dy / this.scale];
    this.userMoved = true;
  }
}

function clampScale(scale) {
  return Math.min(MAX_SCALE, Math.max(MIN_SCALE, scale));
}
