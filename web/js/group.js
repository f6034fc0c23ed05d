// Groups of robots (linked when within r_ZOA of each other; connected components by
// union-find over a grid of r_ZOA cells) from a decoded frame's positions: the largest group's
// share, and the main group a pilot steers. The server computes the same measure for recorded
// sessions with each robot's own zone scale; live frames carry only the mean zone scale, which
// is what this uses.

// Each robot's group root (robots within `link` metres of each other, chains included) and
// the size of each root's group; null without robots or a link.
function groupsOf(frame, link) {
  const n = frame.count;
  if (n === 0 || !(link > 0)) return null;
  const { x, y } = frame.robots;
  const [x0, y0, x1, y1] = frame.bounds;
  const cols = Math.max(1, Math.ceil((x1 - x0) / link));
  const rows = Math.max(1, Math.ceil((y1 - y0) / link));
  const cellOf = (i) => Math.min(rows - 1, Math.max(0, Math.floor((y[i] - y0) / link))) * cols + Math.min(cols - 1, Math.max(0, Math.floor((x[i] - x0) / link)));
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
  const link2 = link * link;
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
          if (j <= i || (x[i] - x[j]) ** 2 + (y[i] - y[j]) ** 2 >= link2) continue;
          const a = find(i); const b = find(j);
          if (a !== b) parent[a] = b;
        }
      }
    }
  }
  const root = new Int32Array(n);
  const size = new Int32Array(n);
  for (let i = 0; i < n; i += 1) { root[i] = find(i); size[root[i]] += 1; }
  return { root, size };
}

export function largestGroupFraction(frame, zoa) {
  const groups = groupsOf(frame, zoa);
  if (!groups) return 0;
  let largest = 0;
  for (const s of groups.size) largest = Math.max(largest, s);
  return largest / frame.count;
}

// The main group, the one a pilot steers (as the lab's route pilot does): the largest group,
// the one with the lowest robot index of equals; its size, centroid (m) and mean heading (rad).
// Null without robots.
export function mainGroup(frame, link) {
  const groups = groupsOf(frame, link);
  if (!groups) return null;
  const { root, size } = groups;
  let best = root[0];
  for (let i = 0; i < frame.count; i += 1) if (size[root[i]] > size[best]) best = root[i];
  const { x, y, heading } = frame.robots;
  let sx = 0; let sy = 0; let hx = 0; let hy = 0;
  for (let i = 0; i < frame.count; i += 1) {
    if (root[i] !== best) continue;
    sx += x[i]; sy += y[i]; hx += Math.cos(heading[i]); hy += Math.sin(heading[i]);
  }
  const n = size[best];
  return { size: n, centroidX: sx / n, centroidY: sy / n, meanHeading: Math.atan2(hy, hx) };
}
