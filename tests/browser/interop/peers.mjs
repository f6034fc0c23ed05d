// Shared by the interop tests: the peers' own libraries (Foxglove's ws-protocol client over the
// `ws` package, MCAP's indexed reader with a zstd decompressor) pointed at a real server.
import WebSocket from 'ws';
import foxglove from '@foxglove/ws-protocol';
import { McapIndexedReader } from '@mcap/core';
import { decompress } from 'fzstd';

const { FoxgloveClient } = foxglove;
export { FoxgloveClient, WebSocket };

export function wsUrl(server, query = '') {
  return `${server.url.replace('http://', 'ws://')}ws${query}`;
}

export function waitFor(what, predicate, timeoutMs = 10000) {
  return new Promise((resolve, reject) => {
    const started = Date.now();
    const poll = () => {
      const value = predicate();
      if (value) return resolve(value);
      if (Date.now() - started > timeoutMs) return reject(new Error(`timed out waiting for ${what}`));
      setTimeout(poll, 20);
    };
    poll();
  });
}

export const sleep = (ms) => new Promise((resolve) => setTimeout(resolve, ms));

// The circular mean of headings in radians, in degrees.
export function circularMeanDeg(angles) {
  const s = angles.reduce((a, h) => a + Math.sin(h), 0);
  const c = angles.reduce((a, h) => a + Math.cos(h), 0);
  return (Math.atan2(s, c) * 180) / Math.PI;
}

// Publishes `payload` on a client channel `count` times at 15 Hz, as a pilot's stick would.
export async function publishAt15Hz(client, channel, payload, count) {
  for (let i = 0; i < count; i += 1) {
    client.sendMessage(channel, payload);
    await sleep(66);
  }
}

// An unmodified FoxgloveClient, recording everything it gets: serverInfo, channels by topic,
// statuses, time messages and the decoded JSON messages by topic.
export async function connectFoxglove(url, protocols = [FoxgloveClient.SUPPORTED_SUBPROTOCOL]) {
  const ws = new WebSocket(url, protocols);
  const client = new FoxgloveClient({ ws });
  const seen = { serverInfo: null, channels: new Map(), statuses: [], times: [], messages: new Map(), subscriptions: new Map() };
  client.on('serverInfo', (info) => { seen.serverInfo = info; });
  client.on('status', (status) => seen.statuses.push(status));
  client.on('time', (t) => seen.times.push(t.timestamp));
  client.on('advertise', (channels) => {
    for (const c of channels) seen.channels.set(c.topic, c);
  });
  client.on('message', (m) => {
    const topic = seen.subscriptions.get(m.subscriptionId);
    const text = new TextDecoder().decode(m.data);
    const list = seen.messages.get(topic) ?? [];
    list.push({ timestamp: m.timestamp, json: JSON.parse(text) });
    if (list.length > 2000) list.shift();
    seen.messages.set(topic, list);
  });
  await waitFor('the advertised channels', () => seen.channels.size >= 4);
  return {
    ws,
    client,
    seen,
    subscribe(topic) {
      const channel = seen.channels.get(topic);
      if (!channel) throw new Error(`no channel ${topic}`);
      seen.subscriptions.set(client.subscribe(channel.id), topic);
    },
    messages: (topic) => seen.messages.get(topic) ?? [],
    close: () => client.close(),
  };
}

// The robots of a foxglove.PointCloud message: x, y, heading, mu, link per point.
export function decodeCloud(cloud) {
  const bytes = Buffer.from(cloud.data, 'base64');
  const floats = new Float32Array(bytes.buffer, bytes.byteOffset, bytes.length / 4);
  const robots = [];
  for (let i = 0; i < floats.length; i += 5) {
    robots.push({ x: floats[i], y: floats[i + 1], heading: floats[i + 2], mu: floats[i + 3], link: floats[i + 4] });
  }
  return robots;
}

export function nsOf(time) {
  return BigInt(time.sec) * 1000000000n + BigInt(time.nsec);
}

// McapIndexedReader over bytes in memory or a file handle.
export async function openMcap(source) {
  const readable = source instanceof Uint8Array
    ? {
      size: async () => BigInt(source.length),
      read: async (offset, length) => source.subarray(Number(offset), Number(offset + length)),
    }
    : {
      size: async () => BigInt((await source.stat()).size),
      read: async (offset, length) => {
        const buffer = Buffer.alloc(Number(length));
        await source.read(buffer, 0, Number(length), Number(offset));
        return new Uint8Array(buffer.buffer, buffer.byteOffset, buffer.length);
      },
    };
  return McapIndexedReader.Initialize({
    readable,
    decompressHandlers: { zstd: (data, size) => decompress(data, new Uint8Array(Number(size))) },
  });
}
