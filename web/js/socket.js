// The console's WebSocket to /ws: sends `hello` on every (re)connect, reconnects after a server
// restart or a lost link with a growing delay (0.5 s doubling to 5 s), after the time a full
// server names in its close 1013 ("retry after 5 s"), each with up to a second at random so that
// a crowd refused at once does not come back at once, and after a hello refused for what may come
// (`not_found`: the mission, or on an edge every node, is not there yet); on an edge of a cluster
// through the next edge of its ring; measures the round trip with a `ping` every 2 s, and hands
// JSON messages and binary state frames to its owner.

import { buildPing, PROTOCOL_VERSION } from './proto.js';
import { EdgeRing } from './cluster.js';

const PING_EVERY_MS = 2000;
const FIRST_RETRY_MS = 500;
const LAST_RETRY_MS = 5000;
const RETRY_JITTER_MS = 1000;

// The wait a close asks for: a full server's reason says it ("... retry after 5 s").
function toldRetryMs(event) {
  const told = event.code === 1013 && /retry after (\d+(?:\.\d+)?) s/.exec(event.reason);
  return told ? Number(told[1]) * 1000 : null;
}

export class SwarmSocket {
  // hello(): the hello text to send; onMessage(json); onFrame(ArrayBuffer); onState(state, detail)
  // with state one of connecting, joined, reconnecting, closed.
  constructor({ hello, onMessage, onFrame, onState }) {
    Object.assign(this, { hello, onMessage, onFrame, onState });
    this.ws = null;
    this.retryMs = FIRST_RETRY_MS;
    this.stopped = false;
    this.rttMs = null;
    this.pingTimer = null;
    this.retryTimer = null;
    this.edges = new EdgeRing();
  }

  start() {
    this.stopped = false;
    this.edges.start();
    this.connect();
  }

  stop() {
    this.stopped = true;
    this.edges.stop();
    clearTimeout(this.retryTimer);
    clearInterval(this.pingTimer);
    if (this.ws) this.ws.close(1000);
    this.ws = null;
  }

  // Sends a text message; false when there is no open connection.
  send(text) {
    if (!this.ws || this.ws.readyState !== WebSocket.OPEN) return false;
    this.ws.send(text);
    return true;
  }

  connect() {
    this.onState('connecting', this.edges.name() ? `via ${this.edges.name()}` : undefined);
    const ws = new WebSocket(this.edges.socketUrl());
    ws.binaryType = 'arraybuffer';
    this.ws = ws;
    let joined = false;
    let refused = null; // why the hello was refused, when it was
    ws.onopen = () => {
      ws.send(this.hello());
      this.pingTimer = setInterval(() => this.send(buildPing(performance.now())), PING_EVERY_MS);
    };
    ws.onmessage = (event) => {
      if (typeof event.data !== 'string') {
        this.onFrame(event.data);
        return;
      }
      let message;
      try {
        message = JSON.parse(event.data);
      } catch {
        return; // the server sends only JSON; ignore anything else
      }
      if (message.type === 'error' && !joined && message.code === 'not_found') {
        refused = message.message; // a node down, a mission not started: ask again later
        ws.close(1000);
      }
      if (message.type === 'welcome') {
        joined = true;
        this.retryMs = FIRST_RETRY_MS;
        const notes = [
          message.protocol > PROTOCOL_VERSION ? 'the server speaks a newer protocol' : '',
          this.edges.name() ? `via ${this.edges.name()}` : '',
        ].filter(Boolean);
        this.onState('joined', notes.join('; '));
      }
      if (message.type === 'pong') this.rttMs = performance.now() - message.t;
      this.onMessage(message);
    };
    ws.onclose = (event) => {
      clearInterval(this.pingTimer);
      if (this.ws !== ws || this.stopped) return;
      const why = refused ?? (event.code === 1013 ? 'the server is full' : event.code === 1001 ? 'the server shut down' : `closed (${event.code})`);
      const via = this.edges.advance() ? ` via ${this.edges.name() || 'this page\'s edge'}` : '';
      const waitMs = (toldRetryMs(event) ?? this.retryMs) + Math.random() * RETRY_JITTER_MS;
      this.onState('reconnecting', `${why}; retrying${via} in ${(waitMs / 1000).toFixed(1)} s`);
      this.retryTimer = setTimeout(() => this.connect(), waitMs);
      this.retryMs = Math.min(LAST_RETRY_MS, this.retryMs * 2);
    };
  }
}
