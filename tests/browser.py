"""A small dependency-free driver of headless Chromium over the DevTools protocol (CDP), for tests
of the HTML pages (animation, report): console errors, screenshots, clicks and page state.

``find_chromium()`` returns the browser, installing Debian's ``chromium`` package once when it is
missing and the tests run as root with apt-get (a lock file keeps parallel workers from installing
twice); ``None`` with the reason in ``MISSING_REASON`` where it cannot be had.

    with Browser(path) as page:
        page.open(html_file)                  # waits for the load event
        png = page.screenshot()
        page.evaluate("document.getElementById('play').click()")
        assert not page.errors
"""

from __future__ import annotations

import base64
import fcntl
import json
import os
import re
import shutil
import socket
import struct
import subprocess
import tempfile
import time
import urllib.request
from pathlib import Path

FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
         "--disable-background-networking", "--disable-component-update", "--disable-sync",
         "--disable-default-apps", "--mute-audio", "--hide-scrollbars"]
MISSING_REASON = ""
_LOCK = Path(tempfile.gettempdir()) / "rotorlab-chromium-install.lock"


def _which() -> str | None:
    return shutil.which("chromium") or shutil.which("chromium-browser")


def find_chromium(install: bool = True) -> str | None:
    """Path of Chromium; installs Debian's package when missing (root with apt-get), else None."""
    global MISSING_REASON
    found = _which()
    if found or not install:
        MISSING_REASON = "" if found else "chromium is not installed"
        return found
    if os.name != "posix" or os.geteuid() != 0 or shutil.which("apt-get") is None:
        MISSING_REASON = "chromium is not installed and cannot be installed here (needs root and apt-get: " \
                         "apt-get install -y chromium)"
        return None
    with open(_LOCK, "w") as lock:          # one installer; the other workers wait for it
        fcntl.flock(lock, fcntl.LOCK_EX)
        found = _which()
        if found is None:
            env = {**os.environ, "DEBIAN_FRONTEND": "noninteractive"}
            command = ["apt-get", "-o", "DPkg::Lock::Timeout=600", "install", "-y", "--no-install-recommends",
                       "chromium"]
            run = subprocess.run(command, capture_output=True, text=True, env=env, timeout=900)
            if run.returncode != 0:          # a stale package list: update once and retry
                subprocess.run(["apt-get", "update"], capture_output=True, env=env, timeout=600)
                run = subprocess.run(command, capture_output=True, text=True, env=env, timeout=900)
            found = _which()
            if found is None:
                tail = (run.stderr or run.stdout).strip().splitlines()[-1:] or ["?"]
                MISSING_REASON = f"apt-get install chromium failed: {tail[0]}"
    return found


class _Socket:
    """A minimal WebSocket client (RFC 6455): text frames, client masking, no extensions."""

    def __init__(self, url: str, timeout: float):
        m = re.match(r"ws://([^:/]+):(\d+)(/.*)", url)
        host, port, path = m.group(1), int(m.group(2)), m.group(3)
        self.sock = socket.create_connection((host, port), timeout=timeout)
        key = base64.b64encode(os.urandom(16)).decode()
        self.sock.sendall((f"GET {path} HTTP/1.1\r\nHost: {host}:{port}\r\nUpgrade: websocket\r\n"
                           f"Connection: Upgrade\r\nSec-WebSocket-Key: {key}\r\nSec-WebSocket-Version: 13\r\n\r\n")
                          .encode())
        head = b""
        while b"\r\n\r\n" not in head:
            chunk = self.sock.recv(4096)
            if not chunk:
                raise ConnectionError("DevTools closed the connection during the handshake")
            head += chunk
        if b" 101 " not in head.split(b"\r\n", 1)[0]:
            raise ConnectionError(head.split(b"\r\n", 1)[0].decode(errors="replace"))
        self.buffer = head.split(b"\r\n\r\n", 1)[1]

    def _read(self, n: int) -> bytes:
        while len(self.buffer) < n:
            chunk = self.sock.recv(1 << 16)
            if not chunk:
                raise ConnectionError("DevTools closed the connection")
            self.buffer += chunk
        out, self.buffer = self.buffer[:n], self.buffer[n:]
        return out

    def send(self, text: str) -> None:
        data = text.encode()
        n = len(data)
        head = bytes([0x81]) + (bytes([0x80 | n]) if n < 126 else bytes([0x80 | 126]) + struct.pack(">H", n)
                                if n < 1 << 16 else bytes([0x80 | 127]) + struct.pack(">Q", n))
        mask = os.urandom(4)
        self.sock.sendall(head + mask + bytes(b ^ mask[i % 4] for i, b in enumerate(data)))

    def receive(self) -> str:
        message = b""
        while True:
            b0, b1 = self._read(2)
            n = b1 & 0x7F
            if n == 126:
                n = struct.unpack(">H", self._read(2))[0]
            elif n == 127:
                n = struct.unpack(">Q", self._read(8))[0]
            payload = self._read(n)
            opcode = b0 & 0x0F
            if opcode == 0x8:
                raise ConnectionError("DevTools closed the connection")
            if opcode in (0x9, 0xA):         # ping/pong: nothing to do for a short test session
                continue
            message += payload
            if b0 & 0x80:
                return message.decode()

    def close(self) -> None:
        self.sock.close()


class Browser:
    """Headless Chromium with one page, driven over CDP; ``errors`` collects console errors and
    uncaught exceptions of the page."""

    def __init__(self, executable: str, width: int = 800, height: int = 600, timeout: float = 120.0):
        self.executable, self.size, self.timeout = executable, (width, height), timeout
        self.errors: list[str] = []
        self._id = 0
        self._events: list[dict] = []

    def __enter__(self) -> Browser:
        self._profile = tempfile.mkdtemp(prefix="rotorlab-chromium-")
        self.proc = subprocess.Popen(
            [self.executable, *FLAGS, f"--user-data-dir={self._profile}", "--remote-debugging-port=0",
             f"--window-size={self.size[0]},{self.size[1]}", "about:blank"],
            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
        port_file = Path(self._profile) / "DevToolsActivePort"
        deadline = time.monotonic() + self.timeout
        while not port_file.exists() or not port_file.read_text().strip():
            if self.proc.poll() is not None or time.monotonic() > deadline:
                self.__exit__(None, None, None)
                raise RuntimeError(f"chromium did not start (exit {self.proc.poll()})")
            time.sleep(0.05)
        port = int(port_file.read_text().split()[0])
        with urllib.request.urlopen(f"http://127.0.0.1:{port}/json/list", timeout=self.timeout) as r:
            pages = [t for t in json.load(r) if t.get("type") == "page"]
        self.ws = _Socket(pages[0]["webSocketDebuggerUrl"], self.timeout)
        for domain in ("Page", "Runtime", "Log"):
            self.call(f"{domain}.enable")
        self.call("Emulation.setDeviceMetricsOverride", width=self.size[0], height=self.size[1],
                  deviceScaleFactor=1, mobile=False)
        return self

    def __exit__(self, *exc) -> None:
        try:
            if hasattr(self, "ws"):
                self.ws.close()
        finally:
            if self.proc.poll() is None:
                self.proc.terminate()
                try:
                    self.proc.wait(10)
                except subprocess.TimeoutExpired:
                    self.proc.kill()
                    self.proc.wait(10)
            shutil.rmtree(self._profile, ignore_errors=True)

    def _event(self, msg: dict) -> None:
        method, params = msg.get("method"), msg.get("params", {})
        if method == "Runtime.exceptionThrown":
            d = params.get("exceptionDetails", {})
            self.errors.append(d.get("exception", {}).get("description") or d.get("text", "exception"))
        elif method == "Runtime.consoleAPICalled" and params.get("type") in ("error", "assert"):
            self.errors.append(" ".join(str(a.get("value", a.get("description", ""))) for a in params.get("args", [])))
        elif method == "Log.entryAdded" and params.get("entry", {}).get("level") == "error":
            self.errors.append(params["entry"].get("text", ""))
        self._events.append(msg)

    def call(self, method: str, **params) -> dict:
        """Send one CDP command and wait for its reply (events meanwhile are recorded)."""
        self._id += 1
        self.ws.send(json.dumps({"id": self._id, "method": method, "params": params}))
        while True:
            msg = json.loads(self.ws.receive())
            if msg.get("id") == self._id:
                if "error" in msg:
                    raise RuntimeError(f"{method}: {msg['error'].get('message')}")
                return msg.get("result", {})
            self._event(msg)

    def wait_event(self, method: str) -> dict:
        for k, msg in enumerate(self._events):
            if msg.get("method") == method:
                return self._events.pop(k)
        while True:
            msg = json.loads(self.ws.receive())
            self._event(msg)
            if msg.get("method") == method:
                self._events.remove(msg)
                return msg

    def open(self, path: Path | str, fragment: str = "") -> None:
        """Load a local file and wait for its load event."""
        self._events.clear()
        self.call("Page.navigate", url=Path(path).resolve().as_uri() + fragment)
        self.wait_event("Page.loadEventFired")

    def evaluate(self, expression: str):
        """The value of a JavaScript expression in the page (promises awaited)."""
        out = self.call("Runtime.evaluate", expression=expression, returnByValue=True, awaitPromise=True)
        if "exceptionDetails" in out:
            raise RuntimeError(out["exceptionDetails"].get("exception", {}).get("description", "exception"))
        return out.get("result", {}).get("value")

    def screenshot(self):
        """The page as an RGB array (height, width, 3) of ints."""
        import io

        import numpy as np
        from PIL import Image
        data = base64.b64decode(self.call("Page.captureScreenshot", format="png")["data"])
        return np.asarray(Image.open(io.BytesIO(data)).convert("RGB"), dtype=int)


if __name__ == "__main__":          # `python3 tests/browser.py --install`: .ci/run and `make browser`
    import sys
    if sys.argv[1:] != ["--install"]:
        sys.exit("usage: python3 tests/browser.py --install")
    start = time.monotonic()
    path = find_chromium()
    print(f"chromium: {path or MISSING_REASON} ({time.monotonic() - start:.0f} s)")
