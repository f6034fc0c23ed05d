// The share of robots in the largest group (robots linked when within r_ZOA of each other;
// connected components by union-find over a grid of r_ZOA cells), from a decoded frame's
// positions. The server computes the same measure for recorded sessions with each robot's own
// zone scale; live frames carry only the mean zone scale, which is what this uses.

export function largestGroupFraction(frame, zoa) {
  const n = frame.count;
  if (n === 0 || !(zoa > 0)) return 0;
  const { x, y } = frame.robots;
  const [x0, y0, x1, y1] = frame.bounds;
  const cols = Math.max(1, Math.ceil((x1 - x0) / zoa));
  const rows = Math.max(1, Math.ceil((y1 - y0) / zoa));
  const cellOf = (i) => Math.min(rows - 1, Math.floor((y[i] - y0) / zoa)) * cols + Math.min(cols - 1, Math.floor((x[i] - x0) / zoa));
  // Counting sort of robots by cell.
  const start = new Int32Array(cols * rows + 1);
  const cell = new Int32Array(n);
  for (let i = 0; i < n; i += 1) { cell[i] = cellOf(i); start[cell[i] + 1] += 1; }
  for (let c = 0; c < cols * rows; c += 1) start[c + 1] += start[c];
  const order = new Int32Array(n);
  const fill = start.slice(0, cols * rows);
  for (let i = 0; i < n; i += 1) order[fill[cell[i]]++] = i;

  const parent = new Int32Array(n);
  for (let i = 0; i < n; i += 1) parent[i] = i;
  const find = (i) => {
    while (parent[i] !== i) { parent[i] = parent[parent[i]]; i = parent[i]; }
    return i;
  };
  const zoa2 = zoa * zoa;
  for (let i = 0; i < n; i += 1) {
    const cx = cell[i] % cols;
    const cy = Math.floor(cell[i] / cols);
    for (let dy = -1; dy <= 1; dy += 1) {
      for (let dx = -1; dx <= 1; dx += 1) {
        const nx = cx + dx; const ny = cy + dy;
        if (nx < 0 || ny < 0 || nx >= cols || ny >= rows) continue;
        const c = ny * cols + nx;
        for (let k = start[c]; k < start[c + 1]; k += 1) {
          const j = order[k];
          if (j <= i || (x[i] - x[j]) ** 2 + (y[i] - y[j]) ** 2 > zoa2) continue;
          const a = find(i); const b = find(j);
          if (a !== b) parent[a] = b;
        }
      }
    }
  }
  const size = new Int32Array(n);
  let largest = 0;
  for (let i = 0; i < n; i += 1) largest = Math.max(largest, ++size[find(i)]);
  return largest / n;
}
