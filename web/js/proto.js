// The swarmpilot wire protocol for browsers and node (proto/PROTOCOL.md): decodes binary state
// frames and builds client messages. An ES module with no dependencies; the console and the
// node tests share it.

export const PROTOCOL_VERSION = 1;
export const FRAME_MAGIC = 0x46505753; // "SWPF"
export const FRAME_HEADER_BYTES = 88;
export const FRAME_VERSION = 2;
export const ROBOT_RECORD_BYTES = 8;
export const FLAG_LINK_DOWN = 1;
export const FLAG_OBSTACLE_IN_ZOR = 2;
export const FLAG_IN_CONTACT = 4;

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
  const count = view.getUint32(24, true);
  if (view.byteLength !== FRAME_HEADER_BYTES + ROBOT_RECORD_BYTES * count) {
    throw new FrameError(`frame: ${view.byteLength} bytes do not hold ${count} robots`);
  }
  const f32 = (offset) => view.getFloat32(offset, true);
  const bounds = [f32(28), f32(32), f32(36), f32(40)];
  const muMax = f32(44);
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
  return {
    kind,
    flags: view.getUint16(6, true),
    paused: (view.getUint16(6, true) & 1) === 1,
    tick: Number(view.getBigUint64(8, true)),
    time: view.getFloat64(16, true),
    sentAt: view.getFloat64(80, true),
    count,
    bounds,
    muMax,
    summary: {
      centroidX: f32(48), centroidY: f32(52), meanHeading: f32(56), meanMu: f32(60),
      minMu: f32(64), meanSpeed: f32(68), meanZoneScale: f32(72), polarization: f32(76),
    },
    robots: { x, y, heading, mu, flags },
  };
}

// Client messages, with keys in the canonical (alphabetical) order the server writes too.
function canonical(fields) {
  const out = {};
  for (const key of Object.keys(fields).sort()) {
    if (fields[key] !== undefined) out[key] = fields[key];
  }
  return JSON.stringify(out);
}

export function buildHello({ role = 'observer', token, name, mission, replay } = {}) {
  if (replay !== undefined) return canonical({ type: 'hello', name, replay });
  return canonical({ type: 'hello', role, token, name, mission });
}

export function buildCommand(seq, { dSpeed = 0, dZones = 0, dAngleDeg = 0 } = {}) {
  return canonical({ type: 'command', seq, d_speed: dSpeed, d_zones: dZones, d_angle_deg: dAngleDeg });
}

export const buildTakeControl = () => canonical({ type: 'take_control' });
export const buildReleaseControl = () => canonical({ type: 'release_control' });
export const buildSetLinks = (robots, up) => canonical({ type: 'set_links', robots, up });
export const buildMission = (action) => canonical({ type: 'mission', action });
export const buildReplay = (action, { tick, speed, ticks } = {}) => canonical({ type: 'replay', action, tick, speed, ticks });
export const buildPing = (t) => canonical({ type: 'ping', t });
export const buildFocus = (robot) => canonical({ type: 'focus', robot: robot ?? null });
