// The swarmpilot wire protocol for browsers and node (proto/PROTOCOL.md): decodes binary state
// frames and builds client messages. An ES module with no dependencies; the console and the
// node tests share it.

export const PROTOCOL_VERSION = 1;
export const FRAME_MAGIC = 0x46505753; // "SWPF"
export const FRAME_HEADER_BYTES = 88;
export const FRAME_VERSION = 2;
export const ROBOT_RECORD_BYTES = 8;
export const FRAME_FLAG_PAUSED = 1;
export const FRAME_FLAG_VIEW = 2;
export const VIEW_SECTION_BYTES = 24;
export const VIEW_RECORD_BYTES = 12;
export const FLAG_LINK_DOWN = 1;
export const FLAG_OBSTACLE_IN_ZOR = 2;
export const FLAG_IN_CONTACT = 4;
// With a link model (the scenario's control.link): out of the radio's reach; the hops in bits 4-7.
export const FLAG_OUT_OF_REACH = 8;
export const hopsOf = (flags) => flags >> 4;

export class FrameError extends Error {}

const LITTLE_ENDIAN = new Uint8Array(new Uint16Array([1]).buffer)[0] === 1;

// Decodes a state frame from an ArrayBuffer (or a typed array / node Buffer view of one).
// Returns the header, the summary and per-robot typed arrays, already dequantised.
export function decodeFrame(data) {
  const view = data instanceof ArrayBuffer
    ? new DataView(data)
    : new DataView(data.buffer, data.byteOffset, data.byteLength);
  if (view.byteLength < FRAME_HEADER_BYTES) {
    throw new FrameError(`frame: ${view.byteLength} bytes, shorter than the ${FRAME_HEADER_BYTES}-byte header`);
  }
  if (view.getUint32(0, true) !== FRAME_MAGIC) throw new FrameError('frame: wrong magic');
  const version = view.getUint8(4);
  if (version !== FRAME_VERSION) throw new FrameError(`frame: version ${version} is not ${FRAME_VERSION}`);
  const kind = view.getUint8(5);
  if (kind !== 1 && kind !== 2) throw new FrameError(`frame: kind ${kind} is not 1 or 2`);
  const f32 = (offset) => view.getFloat32(offset, true);
  const bounds = [f32(28), f32(32), f32(36), f32(40)];
  const muMax = f32(44);
  const frameFlags = view.getUint16(6, true);
  const header = {
    kind,
    flags: frameFlags,
    paused: (frameFlags & FRAME_FLAG_PAUSED) !== 0,
    tick: Number(view.getBigUint64(8, true)),
    time: view.getFloat64(16, true),
    sentAt: view.getFloat64(80, true),
    bounds,
    muMax,
    summary: {
      centroidX: f32(48), centroidY: f32(52), meanHeading: f32(56), meanMu: f32(60),
      minMu: f32(64), meanSpeed: f32(68), meanZoneScale: f32(72), polarization: f32(76),
    },
  };
  if (frameFlags & FRAME_FLAG_VIEW) return decodeViewFrame(view, header);
  const count = view.getUint32(24, true);
  if (view.byteLength !== FRAME_HEADER_BYTES + ROBOT_RECORD_BYTES * count) {
    throw new FrameError(`frame: ${view.byteLength} bytes do not hold ${count} robots`);
  }
  const x = new Float32Array(count);
  const y = new Float32Array(count);
  const heading = new Float32Array(count);
  const mu = new Float32Array(count);
  const flags = new Uint8Array(count);
  const sx = (bounds[2] - bounds[0]) / 65535;
  const sy = (bounds[3] - bounds[1]) / 65535;
  const sh = (2 * Math.PI) / 65536;
  const base = view.byteOffset + FRAME_HEADER_BYTES;
  if (LITTLE_ENDIAN && base % 2 === 0) {
    // Typed views straight over the records: several times faster than DataView calls.
    const u16 = new Uint16Array(view.buffer, base, count * 4);
    const u8 = new Uint8Array(view.buffer, base, count * 8);
    for (let i = 0; i < count; i += 1) {
      x[i] = bounds[0] + u16[4 * i] * sx;
      y[i] = bounds[1] + u16[4 * i + 1] * sy;
      heading[i] = u16[4 * i + 2] * sh - Math.PI;
      mu[i] = (u8[8 * i + 6] / 255) * muMax;
      flags[i] = u8[8 * i + 7];
    }
  } else {
    for (let i = 0, at = FRAME_HEADER_BYTES; i < count; i += 1, at += ROBOT_RECORD_BYTES) {
      x[i] = bounds[0] + view.getUint16(at, true) * sx;
      y[i] = bounds[1] + view.getUint16(at + 2, true) * sy;
      heading[i] = view.getUint16(at + 4, true) * sh - Math.PI;
      mu[i] = (view.getUint8(at + 6) / 255) * muMax;
      flags[i] = view.getUint8(at + 7);
    }
  }
  return { ...header, count, robots: { x, y, heading, mu, flags } };
}

// A view frame (PROTOCOL.md "Views"): `count` and `robots` are the robots inside the view, and
// `view` adds which robot each is, the swarm's size and the density grid of the others.
function decodeViewFrame(view, header) {
  const at = FRAME_HEADER_BYTES;
  if (view.byteLength < at + VIEW_SECTION_BYTES) {
    throw new FrameError('frame: a view frame shorter than its 112-byte header');
  }
  const swarmCount = view.getUint32(24, true);
  const rect = [0, 4, 8, 12].map((k) => view.getFloat32(at + k, true));
  const count = view.getUint32(at + 16, true);
  const cols = view.getUint16(at + 20, true);
  const rows = view.getUint16(at + 22, true);
  const cells = cols * rows;
  if (view.byteLength !== at + VIEW_SECTION_BYTES + VIEW_RECORD_BYTES * count + 2 * cells) {
    throw new FrameError(`frame: ${view.byteLength} bytes do not hold ${count} robots and ${cells} cells`);
  }
  if (count > swarmCount) throw new FrameError('frame: more robots in the view than in the swarm');
  const [bx0, by0, bx1, by1] = header.bounds;
  const sx = (bx1 - bx0) / 65535;
  const sy = (by1 - by0) / 65535;
  const sh = (2 * Math.PI) / 65536;
  const index = new Uint32Array(count);
  const x = new Float32Array(count);
  const y = new Float32Array(count);
  const heading = new Float32Array(count);
  const mu = new Float32Array(count);
  const flags = new Uint8Array(count);
  let r = at + VIEW_SECTION_BYTES;
  for (let i = 0; i < count; i += 1, r += VIEW_RECORD_BYTES) {
    index[i] = view.getUint32(r, true);
    if (index[i] >= swarmCount || (i > 0 && index[i] <= index[i - 1])) {
      throw new FrameError('frame: view robot indices must ascend within the swarm');
    }
    x[i] = bx0 + view.getUint16(r + 4, true) * sx;
    y[i] = by0 + view.getUint16(r + 6, true) * sy;
    heading[i] = view.getUint16(r + 8, true) * sh - Math.PI;
    mu[i] = (view.getUint8(r + 10) / 255) * header.muMax;
    flags[i] = view.getUint8(r + 11);
  }
  const density = new Uint16Array(cells);
  for (let c = 0; c < cells; c += 1, r += 2) density[c] = view.getUint16(r, true);
  return {
    ...header,
    count,
    robots: { x, y, heading, mu, flags },
    view: { rect, swarmCount, index, cols, rows, density },
  };
}

// Robot `robot`'s place in a decoded frame's arrays, -1 when the frame does not hold it (a view
// frame holds only the robots inside the view).
export function frameSlotOf(frame, robot) {
  if (!frame.view) return robot >= 0 && robot < frame.count ? robot : -1;
  const index = frame.view.index;
  let lo = 0;
  let hi = index.length - 1;
  while (lo <= hi) {
    const mid = (lo + hi) >> 1;
    if (index[mid] === robot) return mid;
    if (index[mid] < robot) lo = mid + 1; else hi = mid - 1;
  }
  return -1;
}

// The robot index at a place in a decoded frame's arrays.
export const frameRobotAt = (frame, slot) => (frame.view ? frame.view.index[slot] : slot);

// Robots in the swarm, also when a view frame holds only some of them.
export const frameSwarmCount = (frame) => (frame.view ? frame.view.swarmCount : frame.count);

// Client messages, with keys in the canonical (alphabetical) order the server writes too, in
// nested objects as well; undefined fields are left out.
function sorted(value) {
  if (value === null || typeof value !== 'object' || Array.isArray(value)) return value;
  const out = {};
  for (const key of Object.keys(value).sort()) {
    if (value[key] !== undefined) out[key] = sorted(value[key]);
  }
  return out;
}

function canonical(fields) {
  return JSON.stringify(sorted(fields));
}

export function buildHello({ role = 'observer', token, name, mission, replay, node } = {}) {
  if (replay !== undefined) return canonical({ type: 'hello', name, node, replay, token });
  return canonical({ type: 'hello', role, token, name, node, mission });
}

export function buildCommand(seq, { dSpeed = 0, dZones = 0, dAngleDeg = 0 } = {}) {
  return canonical({ type: 'command', seq, d_speed: dSpeed, d_zones: dZones, d_angle_deg: dAngleDeg });
}

export const buildTakeControl = () => canonical({ type: 'take_control' });
export const buildReleaseControl = () => canonical({ type: 'release_control' });
export const buildSetLinks = (robots, up) => canonical({ type: 'set_links', robots, up });
// The link panel (PROTOCOL.md set_link_conditions): loss {model, ...}, uplink/downlink {latency_ms, jitter_ms}.
export const buildSetLinkConditions = ({ loss, uplink, downlink }) => canonical({ type: 'set_link_conditions', loss, uplink, downlink });
// Before the first step no robot's mu has been decided: it is unknown, not 0 (fully suppressed).
export const frameDecided = (frame) => frame.tick > 0;
// Click-to-go's target [x, y] in m, or null when it ended ("arrived" or "cancelled").
export const buildGoTo = (target, reason) => canonical({ type: 'go_to', target, reason: reason ?? undefined });
export const buildMission = (action) => canonical({ type: 'mission', action });
export const buildReplay = (action, { tick, speed, ticks } = {}) => canonical({ type: 'replay', action, tick, speed, ticks });
export const buildPing = (t) => canonical({ type: 'ping', t });
export const buildFocus = (robot) => canonical({ type: 'focus', robot: robot ?? null });
// rect: [x0, y0, x1, y1] in m, pixels: [width, height]; no rect: whole frames again.
export const buildView = (rect, pixels) => canonical(rect ? { type: 'view', rect, pixels } : { type: 'view', rect: null });
