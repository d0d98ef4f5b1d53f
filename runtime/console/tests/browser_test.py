#!/usr/bin/env python3
"""The map console in a real headless Chromium (issue 12): console-demo-server (the console over
a scripted fake robot) is started, chromium-headless-shell loads its page, and the test drives
the page as an operator does -- mouse events through the DevTools protocol -- and checks what the
page shows (its JS state and DOM, read with Runtime.evaluate) and what the robot received (the
demo server's request log). Screenshots go to --out. Python 3 standard library only: the
DevTools protocol runs over a minimal WebSocket client (RFC 6455) written here.

Exit codes: 0 pass, 1 fail, 77 skipped (no chromium-headless-shell; ctest's SKIP_RETURN_CODE).
"""
import argparse
import base64
import hashlib
import json
import math
import os
import queue
import shutil
import signal
import socket
import struct
import subprocess
import sys
import tempfile
import threading
import time
import urllib.request

SKIP = 77


class WebSocket:
    """A client WebSocket (RFC 6455): text frames out (masked, as a client must), text frames
    in (fragmented or not), pings answered. Enough for the DevTools protocol."""

    def __init__(self, url, timeout=30.0):
        assert url.startswith("ws://"), url
        hostport, _, path = url[5:].partition("/")
        host, _, port = hostport.partition(":")
        self.sock = socket.create_connection((host, int(port)), timeout=timeout)
        key = base64.b64encode(os.urandom(16)).decode()
        self.sock.sendall((f"GET /{path} HTTP/1.1\r\nHost: {hostport}\r\nUpgrade: websocket\r\n"
                           f"Connection: Upgrade\r\nSec-WebSocket-Key: {key}\r\n"
                           "Sec-WebSocket-Version: 13\r\n\r\n").encode())
        head = b""
        while b"\r\n\r\n" not in head:
            chunk = self.sock.recv(4096)
            if not chunk:
                raise RuntimeError("WebSocket: connection closed during the handshake")
            head += chunk
        head, _, self.buf = head.partition(b"\r\n\r\n")
        lines = head.decode("latin-1").split("\r\n")
        if " 101 " not in lines[0]:
            raise RuntimeError(f"WebSocket: handshake refused: {lines[0]}")
        accept = base64.b64encode(hashlib.sha1(
            (key + "258EAFA5-E914-47DA-95CA-C5AB0DC85B11").encode()).digest()).decode()
        if not any(l.lower().startswith("sec-websocket-accept:") and l.split(":", 1)[1].strip() ==
                   accept for l in lines[1:]):
            raise RuntimeError("WebSocket: wrong Sec-WebSocket-Accept")

    def _read(self, n):
        while len(self.buf) < n:
            chunk = self.sock.recv(65536)
            if not chunk:
                raise RuntimeError("WebSocket: connection closed")
            self.buf += chunk
        out, self.buf = self.buf[:n], self.buf[n:]
        return out

    def _send(self, opcode, payload):
        mask = os.urandom(4)
        n = len(payload)
        if n < 126:
            header = struct.pack("!BB", 0x80 | opcode, 0x80 | n)
        elif n < 65536:
            header = struct.pack("!BBH", 0x80 | opcode, 0x80 | 126, n)
        else:
            header = struct.pack("!BBQ", 0x80 | opcode, 0x80 | 127, n)
        masked = bytes(b ^ mask[i % 4] for i, b in enumerate(payload))
        self.sock.sendall(header + mask + masked)

    def send_text(self, text):
        self._send(0x1, text.encode())

    def recv_text(self):
        message = b""
        while True:
            b0, b1 = self._read(2)
            opcode, n = b0 & 0x0F, b1 & 0x7F
            if n == 126:
                n = struct.unpack("!H", self._read(2))[0]
            elif n == 127:
                n = struct.unpack("!Q", self._read(8))[0]
            mask = self._read(4) if b1 & 0x80 else None
            payload = self._read(n)
            if mask:
                payload = bytes(b ^ mask[i % 4] for i, b in enumerate(payload))
            if opcode == 0x9:  # ping
                self._send(0xA, payload)
                continue
            if opcode == 0x8:
                raise RuntimeError("WebSocket: closed by the browser")
            if opcode in (0x0, 0x1):
                message += payload
                if b0 & 0x80:
                    return message.decode()

    def close(self):
        try:
            self._send(0x8, b"")
        except OSError:
            pass
        self.sock.close()


class DevTools:
    """Commands of the Chrome DevTools protocol over one target's WebSocket; events kept."""

    def __init__(self, ws_url):
        self.ws = WebSocket(ws_url)
        self.next_id = 0
        self.events = []

    def call(self, method, **params):
        self.next_id += 1
        my_id = self.next_id
        self.ws.send_text(json.dumps({"id": my_id, "method": method, "params": params}))
        while True:
            msg = json.loads(self.ws.recv_text())
            if msg.get("id") == my_id:
                if "error" in msg:
                    raise RuntimeError(f"{method}: {msg['error']}")
                return msg.get("result", {})
            if "method" in msg:
                self.events.append(msg)

    def evaluate(self, expression):
        r = self.call("Runtime.evaluate", expression=expression, returnByValue=True,
                      awaitPromise=True)
        if "exceptionDetails" in r:
            raise RuntimeError(f"page: {expression}: {r['exceptionDetails']}")
        return r["result"].get("value")

    def mouse(self, kind, x, y, buttons=0):
        self.call("Input.dispatchMouseEvent", type=kind, x=x, y=y, button="left",
                  buttons=buttons, clickCount=1)

    def click(self, x, y):
        self.mouse("mouseMoved", x, y)
        self.mouse("mousePressed", x, y, 1)
        self.mouse("mouseReleased", x, y, 0)

    def drag(self, p0, p1, steps=5):
        self.mouse("mouseMoved", *p0)
        self.mouse("mousePressed", *p0, 1)
        for i in range(1, steps + 1):
            t = i / steps
            self.mouse("mouseMoved", p0[0] + t * (p1[0] - p0[0]), p0[1] + t * (p1[1] - p0[1]), 1)
        self.mouse("mouseReleased", *p1, 0)

    def screenshot(self, path):
        data = base64.b64decode(self.call("Page.captureScreenshot", format="png")["data"])
        if not data.startswith(b"\x89PNG\r\n\x1a\n"):
            raise RuntimeError("Page.captureScreenshot did not return a PNG")
        with open(path, "wb") as f:
            f.write(data)
        return len(data)


class Lines:
    """A process's output lines, read on a thread so the test can wait with a timeout."""

    def __init__(self, stream):
        self.q = queue.Queue()
        self.all = []
        threading.Thread(target=self._pump, args=(stream,), daemon=True).start()

    def _pump(self, stream):
        for line in stream:
            self.q.put(line.rstrip("\n"))

    def wait_for(self, predicate, timeout, what):
        end = time.monotonic() + timeout
        for line in self.all:
            if predicate(line):
                return line
        while time.monotonic() < end:
            try:
                line = self.q.get(timeout=max(0.01, end - time.monotonic()))
            except queue.Empty:
                break
            self.all.append(line)
            if predicate(line):
                return line
        raise AssertionError(f"timed out after {timeout} s waiting for {what}; saw: {self.all}")


def wait_until(dt, expression, timeout, what):
    end = time.monotonic() + timeout
    value = None
    while time.monotonic() < end:
        value = dt.evaluate(expression)
        if value:
            return value
        time.sleep(0.05)
    raise AssertionError(f"timed out after {timeout} s waiting for {what} ({expression} -> {value})")


def check(condition, message):
    if not condition:
        raise AssertionError(message)
    print(f"ok: {message}")


def run(args, work):
    server = subprocess.Popen([args.server, "--dir", os.path.join(work, "site")],
                              stdout=subprocess.PIPE, text=True)
    browser = None
    try:
        out = Lines(server.stdout)
        url = out.wait_for(lambda l: l.startswith("url="), 10, "the demo server's url")[4:]
        print(f"demo server at {url}")

        browser = subprocess.Popen(
            [args.chromium, "--headless", "--no-sandbox", "--disable-gpu", "--no-first-run",
             "--remote-debugging-port=0", f"--user-data-dir={os.path.join(work, 'profile')}",
             "--window-size=1280,800", "about:blank"],
            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
        err = Lines(browser.stderr)
        ws = err.wait_for(lambda l: "DevTools listening on ws://" in l, 30, "DevTools")
        devtools_port = int(ws.split("ws://", 1)[1].split("/", 1)[0].split(":")[1])
        with urllib.request.urlopen(f"http://127.0.0.1:{devtools_port}/json/list") as r:
            pages = [t for t in json.load(r) if t["type"] == "page"]
        dt = DevTools(pages[0]["webSocketDebuggerUrl"])
        dt.call("Page.enable")
        dt.call("Runtime.enable")
        dt.call("Network.enable")
        dt.call("Page.navigate", url=url)

        wait_until(dt, "document.readyState === 'complete' && !!window.floorcastConsole && "
                   "floorcastConsole.events > 0 && floorcastConsole.link", 15,
                   "the page to load and its event stream to deliver a status")
        wait_until(dt, "floorcastConsole.images[0] && floorcastConsole.images[0].complete && "
                   "floorcastConsole.images[0].naturalWidth === 200", 10, "module 0's map")
        check(dt.evaluate("document.getElementById('module').options.length") == 2,
              "the module picker lists the site's two modules")
        check(dt.evaluate("document.getElementById('state').textContent") == "ready",
              "the status panel shows the robot ready")
        check(dt.evaluate("floorcastConsole.status.recent_total_ms.length") > 0,
              "the cycle-time plot has cycles")

        def client(x, y):
            return dt.evaluate(f"floorcastConsole.toClient({x}, {y})")

        def button(name):
            r = dt.evaluate(f"(() => {{ const r = document.getElementById('{name}')"
                            ".getBoundingClientRect(); return [r.x + r.width / 2, r.y + r.height / 2]; })()")
            dt.click(*r)

        # The start pose: press at (2, 1.5) m and drag towards +y: heading 90 degrees.
        button("mode-start")
        check(dt.evaluate("floorcastConsole.mode") == "set_start", "'set start' mode chosen")
        dt.drag(client(2.0, 1.5), client(2.0, 2.5))
        line = out.wait_for(lambda l: l.startswith("request set_start"), 5, "the set_start request")
        fields = dict(kv.split("=") for kv in line.split()[2:])
        check(fields["module"] == "0" and abs(float(fields["x"]) - 2.0) < 0.05 and
              abs(float(fields["y"]) - 1.5) < 0.05 and abs(float(fields["theta"]) - math.pi / 2) < 0.05,
              f"the robot received the dragged start pose ({line})")
        wait_until(dt, "Math.abs(floorcastConsole.status.pose.theta - Math.PI / 2) < 0.05 && "
                   "Math.abs(floorcastConsole.status.pose.x - 2) < 0.05", 5,
                   "the page to show the new start pose")
        dt.screenshot(os.path.join(args.out, "console-start.png"))

        # The goal: one click at (8.5, 4.5) m.
        button("mode-goal")
        dt.click(*client(8.5, 4.5))
        line = out.wait_for(lambda l: l.startswith("request set_goal"), 5, "the set_goal request")
        fields = dict(kv.split("=") for kv in line.split()[2:])
        check(abs(float(fields["x"]) - 8.5) < 0.05 and abs(float(fields["y"]) - 4.5) < 0.05,
              f"the robot received the clicked goal ({line})")
        wait_until(dt, "floorcastConsole.status.has_goal && floorcastConsole.status.path.length >= 4",
                   5, "the route to appear")
        check(dt.evaluate("floorcastConsole.status.state") == "driving", "the robot is driving")
        moved = wait_until(dt, "(() => { const d = Math.hypot(floorcastConsole.status.pose.x - 2, "
                           "floorcastConsole.status.pose.y - 1.5); return d > 0.3 ? d : 0; })()",
                           10, "the robot to start along the route")
        check(moved > 0.3, f"the robot moved {moved:.2f} m along the route")
        check(dt.evaluate("document.getElementById('progress').value") > 0,
              "the progress bar advanced")
        # The route is drawn: route-blue pixels on the canvas between the robot and the goal.
        blue = dt.evaluate("""(() => {
            const a = floorcastConsole, st = a.status, c = document.getElementById('map');
            const r = c.getBoundingClientRect();
            const k = st.path.length;  // the middle of the route's last leg, ahead of the robot
            const x = (st.path[k - 4] + st.path[k - 2]) / 2, y = (st.path[k - 3] + st.path[k - 1]) / 2;
            const [cx, cy] = a.toClient(x, y);
            const px = (cx - r.left) * c.width / r.width, py = (cy - r.top) * c.height / r.height;
            const d = c.getContext('2d').getImageData(Math.round(px) - 3, Math.round(py) - 3, 7, 7).data;
            let n = 0;
            for (let i = 0; i < d.length; i += 4)
              if (Math.abs(d[i] - 25) < 10 && Math.abs(d[i + 1] - 113) < 10 && Math.abs(d[i + 2] - 194) < 10) n++;
            return n; })()""")
        check(blue > 0, f"the route is drawn on the map ({blue} route pixels in the middle of its last leg)")
        # A quarter of the way: the announcement shows, and the picture has the robot under way.
        wait_until(dt, "document.getElementById('message').textContent === '25 percent'", 15,
                   "the 25 percent announcement")
        print("ok: the page shows the 25 percent announcement")
        size = dt.screenshot(os.path.join(args.out, "console-driving.png"))
        check(size > 10000, f"screenshot saved ({size} bytes)")

        # Stop and Resume.
        button("stop")
        out.wait_for(lambda l: l.startswith("request stop"), 5, "the stop request")
        wait_until(dt, "floorcastConsole.status.state === 'stopped'", 5, "the robot to stop")
        print("ok: Stop stopped the robot")
        button("resume")
        out.wait_for(lambda l: l.startswith("request resume"), 5, "the resume request")
        wait_until(dt, "floorcastConsole.status.state === 'driving'", 5, "the robot to resume")
        print("ok: Resume resumed it")

        # The server refuses what the page would never send, naming the member.
        reply = dt.evaluate("fetch('/api/request', {method: 'POST', headers: {'Content-Type': "
                            "'application/json'}, body: '{\"kind\":\"fly\"}'})"
                            ".then(async r => [r.status, await r.text()])")
        check(reply[0] == 400 and 'member "kind"' in reply[1], f"a bad request is refused ({reply})")
        check(all(e["status"] == 200 for e in dt.evaluate("floorcastConsole.requests")),
              "every request the page sent was accepted")

        # Global localization in the module chosen, then another module in the picker.
        button("mode-global")
        out.wait_for(lambda l: l.startswith("request global module=0"), 5, "the global request")
        wait_until(dt, "floorcastConsole.status.state === 'localizing' && "
                   "floorcastConsole.status.particles.length === 3000", 5,
                   "the page to show global localization")
        print("ok: 'global' started a global localization (1000 particles shown)")
        dt.evaluate("(() => { const s = document.getElementById('module'); s.value = '1'; "
                    "s.dispatchEvent(new Event('change')); })()")
        wait_until(dt, "floorcastConsole.view === 1 && floorcastConsole.images[1].complete && "
                   "floorcastConsole.images[1].naturalWidth === 120", 5, "module 1's map")
        check(not dt.evaluate("floorcastConsole.follow"), "choosing a module stops following the robot")

        exceptions = [e for e in dt.events if e["method"] == "Runtime.exceptionThrown"]
        check(not exceptions, f"no uncaught exception in the page {exceptions}")
        foreign = [e["params"]["request"]["url"] for e in dt.events
                   if e["method"] == "Network.requestWillBeSent" and
                   not e["params"]["request"]["url"].startswith(url)]
        check(not foreign, f"the page fetched nothing beyond the console itself {foreign}")
        dt.ws.close()
    finally:
        if browser:
            browser.terminate()
            try:
                browser.wait(10)
            except subprocess.TimeoutExpired:
                browser.kill()
        server.send_signal(signal.SIGTERM)
        try:
            code = server.wait(10)
        except subprocess.TimeoutExpired:
            server.kill()
            code = "killed"
    check(code == 0, f"the demo server exited 0 on SIGTERM (got {code})")


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--server", required=True, help="console-demo-server")
    p.add_argument("--out", required=True, help="directory for the screenshots")
    p.add_argument("--chromium", default=shutil.which("chromium-headless-shell"))
    args = p.parse_args()
    if not args.chromium:
        print("SKIP: chromium-headless-shell not found (Debian: apt-get install "
              "chromium-headless-shell)")
        return SKIP
    os.makedirs(args.out, exist_ok=True)
    with tempfile.TemporaryDirectory(prefix="floorcast-console-") as work:
        try:
            run(args, work)
        except (AssertionError, RuntimeError, OSError) as e:
            print(f"FAIL: {e}")
            return 1
    print(f"pass; screenshots in {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
