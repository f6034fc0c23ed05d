#!/usr/bin/python3
"""WebSocket conformance of `swarmpilot serve` against clients that no one here wrote.

Debian's python3-websockets and python3-autobahn each join as an observer and must read frames
that their own strict parsers accept (masking, UTF-8, framing); then raw frames cover what those
libraries refuse to send: fragments with pings between them, a 125-byte and a 126-byte ping,
unmasked frames, reserved opcodes and RSV bits, invalid close codes, a close with a reason and
text split inside a UTF-8 sequence. A websockets observer stays connected throughout and must go
on receiving frames; the server must answer /healthz after every case.

Run by ctest (interop.websocket_peers) with SWARMPILOT_BIN set; starts and stops its own server
on an ephemeral loopback port.
"""
import asyncio
import json
import os
import re
import socket
import struct
import subprocess
import sys
import tempfile
import unittest
import urllib.request

import txaio
import websockets
from autobahn.asyncio.websocket import WebSocketClientFactory, WebSocketClientProtocol

TOKEN = "peers-operator-token-0123456789"


class Server:
    """`swarmpilot serve --port 0` in a scratch folder, stopped with SIGTERM."""

    def __init__(self):
        self.folder = tempfile.TemporaryDirectory(prefix="swarmpilot-peers-")
        binary = os.environ["SWARMPILOT_BIN"]
        self.process = subprocess.Popen(
            [binary, "serve", "--port", "0", "--db", os.path.join(self.folder.name, "s.db"),
             "--operator-token", TOKEN, "--scenario", "open_field"],
            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        for line in self.process.stdout:
            found = re.search(r"console: http://127\.0\.0\.1:(\d+)/", line)
            if found:
                self.port = int(found.group(1))
                return
        raise RuntimeError("the server did not start")

    def healthy(self):
        with urllib.request.urlopen(f"http://127.0.0.1:{self.port}/healthz", timeout=5) as reply:
            return reply.status == 200

    def stop(self):
        self.process.terminate()
        code = self.process.wait(timeout=15)
        self.folder.cleanup()
        return code


# --- raw frames ---------------------------------------------------------------------------------

def frame(opcode, payload=b"", fin=True, mask=True, rsv=0):
    """One client frame, masked unless told otherwise."""
    head = bytes([(0x80 if fin else 0) | (rsv << 4) | opcode])
    n = len(payload)
    bit = 0x80 if mask else 0
    if n < 126:
        head += bytes([bit | n])
    elif n < 65536:
        head += bytes([bit | 126]) + struct.pack("!H", n)
    else:
        head += bytes([bit | 127]) + struct.pack("!Q", n)
    if not mask:
        return head + payload
    key = os.urandom(4)
    return head + key + bytes(b ^ key[i % 4] for i, b in enumerate(payload))


class RawClient:
    """A WebSocket client on a plain socket: handshake, then frames as given."""

    def __init__(self, port):
        self.sock = socket.create_connection(("127.0.0.1", port), timeout=5)
        self.sock.sendall(
            b"GET /ws HTTP/1.1\r\nHost: 127.0.0.1\r\nUpgrade: websocket\r\n"
            b"Connection: Upgrade\r\nSec-WebSocket-Version: 13\r\n"
            b"Sec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\n\r\n")
        self.buffer = b""
        while b"\r\n\r\n" not in self.buffer:
            self.buffer += self.sock.recv(4096)
        head, self.buffer = self.buffer.split(b"\r\n\r\n", 1)
        assert head.startswith(b"HTTP/1.1 101"), head

    def send(self, data):
        self.sock.sendall(data)

    def _read(self, n):
        while len(self.buffer) < n:
            chunk = self.sock.recv(65536)
            if not chunk:
                raise ConnectionError("closed")
            self.buffer += chunk
        data, self.buffer = self.buffer[:n], self.buffer[n:]
        return data

    def next_frame(self):
        """(opcode, payload) of the server's next frame."""
        b0, b1 = self._read(2)
        assert not b1 & 0x80, "a server frame must not be masked"
        n = b1 & 0x7F
        if n == 126:
            n = struct.unpack("!H", self._read(2))[0]
        elif n == 127:
            n = struct.unpack("!Q", self._read(8))[0]
        return b0 & 0x0F, self._read(n)

    def next_of(self, opcodes):
        """The next frame whose opcode is in `opcodes`, skipping state frames and text."""
        while True:
            opcode, payload = self.next_frame()
            if opcode in opcodes:
                return opcode, payload

    def close_code(self):
        """The code of the server's close frame (skipping everything before it)."""
        _, payload = self.next_of({0x8})
        return struct.unpack("!H", payload[:2])[0] if len(payload) >= 2 else None

    def text_message(self):
        return json.loads(self.next_of({0x1})[1])

    def close(self):
        self.sock.close()


def hello(name):
    return json.dumps({"type": "hello", "role": "observer", "name": name},
                      ensure_ascii=False).encode()


# --- the tests ----------------------------------------------------------------------------------

class Conformance(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.server = Server()
        cls.loop = asyncio.new_event_loop()
        asyncio.set_event_loop(cls.loop)
        txaio.config.loop = cls.loop  # autobahn schedules its callbacks through txaio
        cls.frames_seen = 0
        cls.watcher_task = cls.loop.create_task(cls.watch())
        cls.loop.run_until_complete(asyncio.sleep(0.5))

    @classmethod
    def tearDownClass(cls):
        cls.watcher_task.cancel()
        try:
            cls.loop.run_until_complete(cls.watcher_task)
        except asyncio.CancelledError:
            pass
        cls.loop.close()
        assert cls.server.stop() == 0

    @classmethod
    async def watch(cls):
        """A websockets observer that reads frames for the whole run."""
        async with websockets.connect(f"ws://127.0.0.1:{cls.server.port}/ws",
                                      max_size=2**24) as ws:
            await ws.send(hello("websockets-watcher").decode())
            async for message in ws:
                if isinstance(message, bytes):
                    cls.frames_seen += 1

    def watcher_still_served(self):
        before = self.frames_seen
        self.loop.run_until_complete(asyncio.sleep(0.5))
        self.assertGreater(self.frames_seen, before + 5, "the other client stopped getting frames")
        self.assertTrue(self.server.healthy())

    # -- real peers --

    def test_python_websockets_joins_pings_and_sends_a_fragmented_message(self):
        async def run():
            async with websockets.connect(f"ws://127.0.0.1:{self.server.port}/ws") as ws:
                text = hello("fragmented-é").decode()
                await ws.send([text[:10], text[10:21], text[21:]])  # three fragments
                while True:
                    message = json.loads(await ws.recv())
                    if message["type"] == "welcome":
                        break
                pong = await ws.ping(b"are you there")
                await asyncio.wait_for(pong, 5)
                frames = 0
                while frames < 10:
                    frames += isinstance(await ws.recv(), bytes)
                await ws.close(1000, "done")
                return ws.close_code
        self.assertEqual(self.loop.run_until_complete(run()), 1000)
        self.watcher_still_served()

    def test_autobahn_joins_and_reads_frames_its_strict_parser_accepts(self):
        done = self.loop.create_future()

        class Client(WebSocketClientProtocol):
            binary = 0

            def onOpen(self):
                # A fragmented hello with a ping between the fragments.
                self.beginMessage(isBinary=False)
                text = hello("autobahn")
                self.sendMessageFrame(text[:7])
                self.sendPing(b"between fragments")
                self.sendMessageFrame(text[7:])
                self.endMessage()

            def onMessage(self, payload, isBinary):
                if isBinary:
                    Client.binary += 1
                    if Client.binary == 20:
                        self.sendClose(1000)
                elif json.loads(payload)["type"] == "error":
                    done.set_exception(AssertionError(payload))

            def onClose(self, wasClean, code, reason):
                if not done.done():
                    done.set_result((wasClean, code, Client.binary))

        factory = WebSocketClientFactory(f"ws://127.0.0.1:{self.server.port}/ws")
        factory.protocol = Client
        self.loop.run_until_complete(
            self.loop.create_connection(factory, "127.0.0.1", self.server.port))
        clean, code, frames = self.loop.run_until_complete(asyncio.wait_for(done, 15))
        self.assertTrue(clean, f"closed with {code} after {frames} frames")
        self.assertEqual(code, 1000)
        self.assertEqual(frames, 20)
        self.watcher_still_served()

    # -- raw frames --

    def test_fragments_with_pings_between_them_make_one_message(self):
        c = RawClient(self.server.port)
        text = hello("raw")
        c.send(frame(0x1, text[:5], fin=False))
        c.send(frame(0x9, b"one"))
        c.send(frame(0x0, text[5:12], fin=False))
        c.send(frame(0x9, b"two"))
        c.send(frame(0x0, text[12:]))
        self.assertEqual(c.next_of({0xA}), (0xA, b"one"))
        self.assertEqual(c.next_of({0xA}), (0xA, b"two"))
        self.assertEqual(c.text_message()["type"], "welcome")
        c.close()
        self.watcher_still_served()

    def test_a_125_byte_ping_is_answered_and_a_126_byte_one_is_a_protocol_error(self):
        c = RawClient(self.server.port)
        c.send(frame(0x9, b"p" * 125))
        self.assertEqual(c.next_of({0xA}), (0xA, b"p" * 125))
        c.send(frame(0x9, b"p" * 126))
        self.assertEqual(c.close_code(), 1002)
        c.close()
        self.watcher_still_served()

    def test_an_unmasked_client_frame_is_a_protocol_error(self):
        c = RawClient(self.server.port)
        c.send(frame(0x1, hello("bare"), mask=False))
        self.assertEqual(c.close_code(), 1002)
        c.close()
        self.watcher_still_served()

    def test_reserved_opcodes_and_rsv_bits_are_protocol_errors(self):
        for opcode, rsv in ((0x3, 0), (0xB, 0), (0x1, 1), (0x1, 2), (0x1, 4)):
            with self.subTest(opcode=opcode, rsv=rsv):
                c = RawClient(self.server.port)
                c.send(frame(opcode, hello("reserved"), rsv=rsv))
                self.assertEqual(c.close_code(), 1002)
                c.close()
        self.watcher_still_served()

    def test_close_codes_a_client_may_not_send_are_protocol_errors(self):
        for code in (1005, 1006, 999, 1015, 1004, 2999):
            with self.subTest(code=code):
                c = RawClient(self.server.port)
                c.send(frame(0x8, struct.pack("!H", code)))
                self.assertEqual(c.close_code(), 1002)
                c.close()
        self.watcher_still_served()

    def test_a_close_with_a_reason_is_answered_in_kind(self):
        c = RawClient(self.server.port)
        c.send(frame(0x8, struct.pack("!H", 1000) + "done for today".encode()))
        self.assertEqual(c.close_code(), 1000)
        c.close()
        self.watcher_still_served()

    def test_text_split_inside_a_utf8_sequence_is_valid(self):
        c = RawClient(self.server.port)
        text = hello("café ünd 日本")
        cut = text.index("é".encode()) + 1  # between the two bytes of é
        c.send(frame(0x1, text[:cut], fin=False))
        cut2 = text.index("日".encode()) + 2  # inside a three-byte sequence
        c.send(frame(0x0, text[cut:cut2], fin=False))
        c.send(frame(0x0, text[cut2:]))
        welcome = c.text_message()
        self.assertEqual(welcome["type"], "welcome", welcome)
        c.close()
        self.watcher_still_served()

    def test_invalid_utf8_text_is_refused_with_1007(self):
        c = RawClient(self.server.port)
        c.send(frame(0x1, b'{"type":"hello","name":"\xc3\x28"}'))
        self.assertEqual(c.close_code(), 1007)
        c.close()
        self.watcher_still_served()


if __name__ == "__main__":
    unittest.main(verbosity=2)
