// What the console needs to know of a cluster (`swarmpilot edge`): which node owns a mission or a
// session when several nodes run one with the same id, and which other edges it may reconnect to
// when its own edge goes away.

// The query that sends an API request to `node` (nothing when the route names none).
export const nodeQuery = (node) => (node ? `?node=${encodeURIComponent(node)}` : '');

// A route's suffix naming its node: #/live/3@node-b.
export const nodeSuffix = (node) => (node ? `@${node}` : '');

const REFRESH_EDGES_MS = 15000;

// The edges a console may reach its mission through: the page's own edge first, then the others
// its /api/edges lists (a node lists itself alone: the ring is the page's server). After a
// lost connection the socket moves one step round the ring, so that when an edge goes away the
// console reconnects through the next; the list is refreshed while the page's edge answers.
export class EdgeRing {
  constructor() {
    this.others = []; // [{ edge, url }], the page's own edge left out
    this.index = 0; // 0: the page's own edge; i: others[i - 1]
  }

  start() {
    this.refresh();
    this.timer = setInterval(() => this.refresh(), REFRESH_EDGES_MS);
  }

  stop() {
    clearInterval(this.timer);
  }

  async refresh() {
    try {
      const response = await fetch('/api/edges');
      if (!response.ok) return;
      const current = this.index === 0 ? null : this.others[this.index - 1].url;
      this.others = (await response.json()).filter((e) => !e.self);
      const kept = this.others.findIndex((e) => e.url === current);
      this.index = current === null || kept < 0 ? 0 : kept + 1;
    } catch {
      // the page's edge is away: keep the list as it was
    }
  }

  // The WebSocket URL of the current edge.
  socketUrl() {
    const base = this.index === 0 ? `${location.origin}/` : this.others[this.index - 1].url;
    return `${base.replace(/^http/, 'ws')}ws`;
  }

  // The current edge's name for the status line ("" for the page's own).
  name() {
    return this.index === 0 ? '' : this.others[this.index - 1].edge;
  }

  // Moves to the next edge; false when there is no other.
  advance() {
    if (this.others.length === 0) return false;
    this.index = (this.index + 1) % (this.others.length + 1);
    return true;
  }
}
