"""Debian's chromium, headless, driven over the DevTools protocol: one page, screenshots on demand.

Why DevTools rather than `chromium --screenshot`: that flag loads the page anew for every picture and takes it
when a virtual-time budget runs out, which on a page fed by a WebSocket is only loosely tied to what has arrived
(measured: the status panel and the lighting were drawn in one of two runs). Here the test asks the live page
what it shows (its text), waits until it shows the node's state, and photographs the same page twice.
WebGL renders on SwiftShader, Chromium's CPU rasteriser: --use-gl=swiftshader with --enable-unsafe-swiftshader
(needed since Chromium 139 for WebGL on it) and --disable-gpu; --no-sandbox because tests may run as root.
"""
import base64
import itertools
import json
import shutil
import subprocess
import tempfile
import time
from pathlib import Path

from websockets.sync.client import connect

FLAGS = ["--headless=new", "--no-sandbox", "--disable-gpu", "--use-gl=swiftshader", "--enable-unsafe-swiftshader",
         "--no-first-run", "--no-default-browser-check", "--disable-extensions", "--mute-audio",
         "--hide-scrollbars", "--remote-debugging-port=0", "--remote-allow-origins=*"]


def find_chromium():
    return shutil.which("chromium") or shutil.which("chromium-browser")


class HeadlessPage:
    """A chromium process with one page at `url`; close() ends it (the process started here, by its pid)."""

    def __init__(self, url, width=1280, height=800, log_path=None, timeout_s=30):
        self.profile = Path(tempfile.mkdtemp(prefix="cdik-chromium-"))
        self._log = open(log_path, "w") if log_path else subprocess.DEVNULL
        self.process = subprocess.Popen([find_chromium(), *FLAGS, f"--window-size={width},{height}",
                                         f"--user-data-dir={self.profile}", "about:blank"],
                                        stdout=self._log, stderr=subprocess.STDOUT)
        self._ids = itertools.count(1)
        self._socket = connect(self._page_socket(timeout_s), max_size=None, open_timeout=timeout_s)
        self.call("Page.enable")
        self.call("Emulation.setDeviceMetricsOverride", width=width, height=height, deviceScaleFactor=1,
                  mobile=False)
        self.call("Page.navigate", url=url)

    def _page_socket(self, timeout_s):
        """The page target's DevTools WebSocket: DevToolsActivePort gives the port, /json/list the page."""
        import urllib.request
        port_file = self.profile / "DevToolsActivePort"
        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline:
            if self.process.poll() is not None:
                raise RuntimeError(f"chromium exited with {self.process.returncode}")
            if port_file.exists() and port_file.read_text().strip():
                port = port_file.read_text().split()[0]
                try:
                    with urllib.request.urlopen(f"http://127.0.0.1:{port}/json/list", timeout=2) as reply:
                        pages = [t for t in json.load(reply) if t.get("type") == "page"]
                    if pages:
                        return pages[0]["webSocketDebuggerUrl"]
                except OSError:
                    pass
            time.sleep(0.1)
        raise TimeoutError("chromium's DevTools endpoint did not come up")

    def call(self, method, timeout_s=30, **params):
        """One DevTools command; its result (events arriving meanwhile are dropped)."""
        request_id = next(self._ids)
        self._socket.send(json.dumps({"id": request_id, "method": method, "params": params}))
        deadline = time.monotonic() + timeout_s
        while True:
            reply = json.loads(self._socket.recv(timeout=max(0.1, deadline - time.monotonic())))
            if reply.get("id") == request_id:
                if "error" in reply:
                    raise RuntimeError(f"{method}: {reply['error']}")
                return reply.get("result", {})

    def evaluate(self, expression):
        result = self.call("Runtime.evaluate", expression=expression, returnByValue=True)
        return result.get("result", {}).get("value")

    def text(self):
        return self.evaluate("document.body ? document.body.innerText : ''") or ""

    def wait_for_text(self, needle, timeout_s):
        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline:
            if needle in self.text():
                return True
            time.sleep(0.2)
        return False

    def screenshot(self, path):
        data = self.call("Page.captureScreenshot", format="png")["data"]
        Path(path).write_bytes(base64.b64decode(data))
        return Path(path)

    def close(self):
        try:
            self._socket.close()
        except Exception:
            pass
        if self.process.poll() is None:
            self.process.terminate()
            try:
                self.process.wait(timeout=10)
            except subprocess.TimeoutExpired:
                self.process.kill()
                self.process.wait()
        if self._log is not subprocess.DEVNULL:
            self._log.close()
        shutil.rmtree(self.profile, ignore_errors=True)
