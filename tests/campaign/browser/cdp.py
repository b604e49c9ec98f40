"""A minimal Chrome DevTools Protocol client over --remote-debugging-pipe (Python's
standard library only): chromium reads commands from its fd 3 and writes replies and
events to its fd 4, each message JSON ending in a NUL byte. No port is opened."""
import fcntl
import json
import os
import queue
import subprocess
import tempfile
import threading
import time

# The flags that work headless as root on this project's machines (no sandbox, no GPU,
# and none of Chromium's own background connections).
HEADLESS_FLAGS = [
    "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
    "--disable-background-networking", "--disable-component-update", "--disable-sync",
    "--disable-dev-shm-usage", "--hide-scrollbars", "--mute-audio",
]


class CdpError(RuntimeError):
    pass


def headless_command(chromium, user_data_dir, extra):
    return [chromium, *HEADLESS_FLAGS, f"--user-data-dir={user_data_dir}", *extra]


class Browser:
    """Chromium with a fresh profile, driven through the pipe; events are kept in order."""

    def __init__(self, chromium, timeout=30.0):
        self.timeout = timeout
        self.profile = tempfile.TemporaryDirectory(prefix="cdp-profile-")
        to_browser_r, self._to_browser = os.pipe()
        self._from_browser, from_browser_w = os.pipe()

        def child_fds():  # the child's fd 3 reads our commands, its fd 4 writes to us
            a = fcntl.fcntl(to_browser_r, fcntl.F_DUPFD, 10)
            b = fcntl.fcntl(from_browser_w, fcntl.F_DUPFD, 10)
            os.dup2(a, 3)
            os.dup2(b, 4)

        self.stderr = tempfile.TemporaryFile()
        self.proc = subprocess.Popen(
            headless_command(chromium, self.profile.name, ["--remote-debugging-pipe", "about:blank"]),
            stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL, stderr=self.stderr,
            preexec_fn=child_fds, pass_fds=(3, 4))
        os.close(to_browser_r)
        os.close(from_browser_w)
        self._next_id = 0
        self._replies = {}
        self._messages = queue.Queue()
        self.events = []  # (session id, method, params), in arrival order
        threading.Thread(target=self._read, daemon=True).start()

    def _read(self):
        buffer = b""
        while True:
            chunk = os.read(self._from_browser, 1 << 16)
            if not chunk:
                self._messages.put(None)
                return
            buffer += chunk
            while b"\0" in buffer:
                message, buffer = buffer.split(b"\0", 1)
                self._messages.put(json.loads(message))

    def _take(self, deadline):
        left = deadline - time.monotonic()
        if left <= 0:
            raise CdpError("chromium did not answer in time")
        try:
            message = self._messages.get(timeout=left)
        except queue.Empty:
            raise CdpError("chromium did not answer in time") from None
        if message is None:
            raise CdpError("chromium closed its pipe (it exited: " + self.stderr_tail() + ")")
        if "id" in message:
            self._replies[message["id"]] = message
        else:
            self.events.append((message.get("sessionId"), message["method"], message.get("params", {})))

    def send(self, method, params=None, session=None):
        self._next_id += 1
        request = {"id": self._next_id, "method": method, "params": params or {}}
        if session:
            request["sessionId"] = session
        os.write(self._to_browser, json.dumps(request).encode() + b"\0")
        deadline = time.monotonic() + self.timeout
        while self._next_id not in self._replies:
            self._take(deadline)
        reply = self._replies.pop(self._next_id)
        if "error" in reply:
            raise CdpError(f"{method}: {reply['error'].get('message')}")
        return reply.get("result", {})

    def wait_for(self, method, session=None):
        deadline = time.monotonic() + self.timeout
        seen = 0
        while True:
            for s, m, p in self.events[seen:]:
                if m == method and (session is None or s == session):
                    return p
            seen = len(self.events)
            self._take(deadline)

    def open_page(self):
        """Attaches to the first page; returns its session id."""
        pages = [t for t in self.send("Target.getTargets")["targetInfos"] if t["type"] == "page"]
        target = pages[0]["targetId"] if pages else self.send("Target.createTarget", {"url": "about:blank"})["targetId"]
        return self.send("Target.attachToTarget", {"targetId": target, "flatten": True})["sessionId"]

    def stderr_tail(self):
        self.stderr.seek(0)
        return self.stderr.read().decode(errors="replace")[-800:]

    def close(self):
        try:
            self.send("Browser.close")
        except CdpError:
            pass
        try:
            self.proc.wait(timeout=10)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            self.proc.wait()
        os.close(self._to_browser)
        self.profile.cleanup()
