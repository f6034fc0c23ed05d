// Time plots with uPlot (npm `uplot`, served from /node_modules): the swarm's mean mu, largest
// group fraction and polarization, and the selected robot's mu with d_N and d_O as in the paper's
// Fig. 7. Without uPlot (npm packages not installed) the plots say so and everything else works.

let uPlotPromise = null;
function loadUPlot() {
  uPlotPromise ??= import('/node_modules/uplot/dist/uPlot.esm.js').then((m) => m.default).catch(() => null);
  return uPlotPromise;
}

export class TimePlot {
  // series: [{label, stroke, scale?}], scales: uPlot scales besides x; window: points kept when
  // pushing (0: all).
  constructor(container, { title, series, scales = {}, axes = [], window = 0 }) {
    this.container = container;
    this.window = window;
    this.data = [[], ...series.map(() => [])];
    this.marker = null;
    this.plot = null;
    this.container.replaceChildren();
    this.container.dataset.points = '0';
    loadUPlot().then((uPlot) => {
      if (!uPlot) {
        container.textContent = `${title}: uPlot is not installed (run make run or npm ci --prefix web)`;
        return;
      }
      const options = {
        title,
        width: Math.max(200, container.clientWidth),
        height: 180,
        scales: { x: { time: false }, ...scales },
        legend: { live: false },
        series: [{ label: 'time (s)' }, ...series.map((s) => ({ width: 1.5, points: { show: false }, ...s }))],
        axes: [{ stroke: '#9aa7b4', grid: { stroke: '#26303a' } }, ...axes.map((a) => ({ stroke: '#9aa7b4', grid: { stroke: '#26303a' }, ...a }))],
        hooks: { draw: [(u) => this.drawMarker(u)] },
      };
      this.plot = new uPlot(options, this.data, container);
      new ResizeObserver(() => this.plot?.setSize({ width: Math.max(200, container.clientWidth), height: 180 })).observe(container);
    });
  }

  // Replaces everything: xs and one array per series.
  set(xs, ...ys) {
    this.data = [xs, ...ys];
    this.refresh();
  }

  push(x, ...values) {
    const last = this.data[0].length - 1;
    if (last >= 0 && x < this.data[0][last]) this.clear(); // a replay jumped back
    this.data[0].push(x);
    values.forEach((v, k) => this.data[k + 1].push(v));
    if (this.window && this.data[0].length > this.window) for (const column of this.data) column.shift();
    this.refresh();
  }

  clear() {
    this.data = this.data.map(() => []);
    this.refresh();
  }

  // A vertical line at x (the replay cursor); null hides it.
  setMarker(x) {
    this.marker = x;
    this.plot?.redraw(false, false);
  }

  refresh() {
    this.container.dataset.points = String(this.data[0].length);
    this.plot?.setData(this.data);
  }

  drawMarker(u) {
    if (this.marker === null) return;
    const left = u.valToPos(this.marker, 'x', true);
    const { ctx } = u;
    ctx.save();
    ctx.strokeStyle = '#ffd27a';
    ctx.lineWidth = 1;
    ctx.beginPath();
    ctx.moveTo(left, u.bbox.top);
    ctx.lineTo(left, u.bbox.top + u.bbox.height);
    ctx.stroke();
    ctx.restore();
  }
}

// The two plots every mission view shows.
export function swarmPlot(container, window = 0) {
  return new TimePlot(container, {
    title: 'Swarm',
    window,
    scales: { unit: { range: [0, 1] } },
    axes: [{ scale: 'unit' }],
    series: [
      { label: 'mean μ', stroke: '#8de0a0', scale: 'unit' },
      { label: 'largest group', stroke: '#8cc8ff', scale: 'unit' },
      { label: 'polarization', stroke: '#ffd27a', scale: 'unit' },
    ],
  });
}

export function robotPlot(container, window = 0) {
  return new TimePlot(container, {
    title: 'Selected robot (Fig. 7)',
    window,
    scales: { unit: { range: [0, 1] }, m: { auto: true } },
    axes: [{ scale: 'm', label: 'm' }, { scale: 'unit', side: 1, grid: { show: false } }],
    series: [
      { label: 'μ', stroke: '#8de0a0', scale: 'unit' },
      { label: 'd_N (m)', stroke: '#8cc8ff', scale: 'm' },
      { label: 'd_O (m)', stroke: '#ff9a9a', scale: 'm' },
    ],
  });
}
