#!/usr/bin/env python3
"""Smoke test of `faisceau inspect` in headless Chromium (run by ctest).

    inspector_smoke.py FAISCEAU_BINARY

Writes a tiny scene whose regions are known (face 1 on the left half of the
screen, face 2 in a square on the right half, face 0 around it), maps it,
writes the inspector page, and drives Chromium through the DevTools protocol
over --remote-debugging-pipe (standard library only, no port to pick): real
input events move the pointer over known regions (the panel must show their
face index; an object name full of HTML metacharacters must come out
literally), the wheel must zoom about the pointer, a drag must pan, and the
key 0 must reset the view. The page must request nothing but itself. Every
wait has a deadline, and Chromium's whole process group is ended at the end
(were this script killed, Chromium would still exit: it quits when its
DevTools pipe closes). Chromium gets the issue's four flags plus the two the
pipe needs (--remote-debugging-pipe, a scratch --user-data-dir).
"""
import fcntl
import json
import os
import re
import select
import shutil
import signal
import subprocess
import sys
import tempfile
import time

CHROMIUM_FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking"]
DEADLINE = time.monotonic() + 45  # seconds for the whole test; a normal run takes about 2
ODD_NAME = '</script><b title="x">&amp; <!--'

# Orthographic, 200 x 100 px over x in [-2, 2], y in [-1, 1]: scene x = -2 + x_px / 50.
SCENE = {
    "camera": {"eye": [0, 0, 5], "look_at": [0, 0, 0], "projection": "orthographic",
               "view_height": 2, "width": 200, "height": 100},
    "materials": {"grey": {"color": [0.5, 0.5, 0.5]}, "red": {"color": [0.8, 0.1, 0.1]}},
    "objects": [
        {"name": "back", "material": "grey",  # face 0, behind everything
         "polygons": [[[-3, -2, -1], [3, -2, -1], [3, 2, -1], [-3, 2, -1]]]},
        {"name": "left", "material": "red",  # face 1: screen x in [0, 100]
         "polygons": [[[-3, -2, 0], [0, -2, 0], [0, 2, 0], [-3, 2, 0]]]},
        {"name": ODD_NAME, "material": "grey",  # face 2: screen [125, 175] x [25, 75]
         "polygons": [[[0.5, -0.5, 0], [1.5, -0.5, 0], [1.5, 0.5, 0], [0.5, 0.5, 0]]]},
    ],
}


class Failure(Exception):
    pass


def remaining():
    left = DEADLINE - time.monotonic()
    if left <= 0:
        raise Failure("timed out")
    return left


class DevTools:
    """The DevTools protocol over Chromium's pipe: JSON messages ended by NUL."""

    def __init__(self, to_browser, from_browser):
        self.to_browser, self.from_browser = to_browser, from_browser
        self.buffer, self.next_id, self.events = b"", 0, []

    def call(self, method, session=None, **params):
        self.next_id += 1
        message = {"id": self.next_id, "method": method, "params": params}
        if session:
            message["sessionId"] = session
        data = json.dumps(message).encode() + b"\0"
        while data:
            _, writable, _ = select.select([], [self.to_browser], [], remaining())
            if writable:
                data = data[os.write(self.to_browser, data):]
        while True:
            reply = self._receive()
            if reply.get("id") == self.next_id:
                if "error" in reply:
                    raise Failure(f"{method}: {reply['error']}")
                return reply["result"]
            if "method" in reply:
                self.events.append(reply)

    def _receive(self):
        while b"\0" not in self.buffer:
            readable, _, _ = select.select([self.from_browser], [], [], remaining())
            if readable:
                chunk = os.read(self.from_browser, 1 << 16)
                if not chunk:
                    raise Failure("Chromium closed the DevTools pipe (it crashed or exited)")
                self.buffer += chunk
        message, self.buffer = self.buffer.split(b"\0", 1)
        return json.loads(message)


def start_chromium(chromium, profile, log):
    """Chromium reads commands on fd 3 and writes replies on fd 4."""
    commands_read, commands_write = os.pipe()
    replies_read, replies_write = os.pipe()

    def child_fds():
        # Through fds >= 100 first, so that dup2 never meets its own target.
        high = [fcntl.fcntl(fd, fcntl.F_DUPFD, 100) for fd in (commands_read, replies_write)]
        os.dup2(high[0], 3)
        os.dup2(high[1], 4)

    process = subprocess.Popen(
        [chromium, *CHROMIUM_FLAGS, "--remote-debugging-pipe", "--user-data-dir=" + profile,
         "about:blank"],
        stdin=subprocess.DEVNULL, stdout=log, stderr=log, preexec_fn=child_fds,
        pass_fds=(3, 4),  # kept open after child_fds has set them
        start_new_session=True)  # its own process group, ended as a whole below
    os.close(commands_read)
    os.close(replies_write)
    return process, DevTools(commands_write, replies_read)


def stop_chromium(process, devtools):
    if process.poll() is None:
        try:
            devtools.call("Browser.close")
        except (Failure, OSError):
            pass
        try:
            process.wait(timeout=5)
        except subprocess.TimeoutExpired:
            pass
    try:  # renderers and helpers left in the group
        os.killpg(process.pid, signal.SIGKILL)
    except ProcessLookupError:
        pass
    process.wait()
    for _ in range(100):  # until init has reaped them
        try:
            os.killpg(process.pid, 0)
        except ProcessLookupError:
            return
        time.sleep(0.05)
    raise Failure(f"Chromium processes of group {process.pid} survived SIGKILL")


def run(args, what):
    result = subprocess.run(args, capture_output=True, text=True, timeout=remaining())
    if result.returncode != 0:
        raise Failure(f"{what} exited with {result.returncode}: {result.stderr.strip()}")


class Page:
    def __init__(self, devtools, session):
        self.devtools, self.session = devtools, session

    def call(self, method, **params):
        return self.devtools.call(method, self.session, **params)

    def evaluate(self, expression):
        result = self.call("Runtime.evaluate", expression=expression, returnByValue=True)
        if "exceptionDetails" in result:
            raise Failure(f"page script failed: {result['exceptionDetails']}")
        return result["result"].get("value")

    def wait_for(self, expression, what):
        """Polls until `expression` is truthy, for at most 10 s; `what()` describes
        the wait on failure."""
        give_up = min(DEADLINE, time.monotonic() + 10)
        while True:
            value = self.evaluate(expression)
            if value:
                return value
            if give_up - time.monotonic() < 0.1:
                raise Failure(f"timed out waiting for {what()}")
            time.sleep(0.05)

    def client_point(self, x, y):
        """Where the map point (x, y) is on the page, by the browser's own transform."""
        return self.evaluate(
            "(() => { const m = document.querySelector('#stage > svg').getScreenCTM();"
            f" const p = new DOMPoint({x}, {y}).matrixTransform(m); return [p.x, p.y]; }})()")

    def map_point(self, cx, cy):
        return self.evaluate(
            "(() => { const m = document.querySelector('#stage > svg').getScreenCTM().inverse();"
            f" const p = new DOMPoint({cx}, {cy}).matrixTransform(m); return [p.x, p.y]; }})()")

    def view_box(self):
        return [float(v) for v in
                self.evaluate("document.querySelector('#stage > svg').getAttribute('viewBox')").split()]

    def panel(self):
        return self.evaluate("document.getElementById('region').textContent")

    def mouse(self, kind, cx, cy, **extra):
        self.call("Input.dispatchMouseEvent", type=kind, x=cx, y=cy, **extra)


def check_hover(page, x, y, face, object_name):
    cx, cy = page.client_point(x, y)
    page.mouse("mouseMoved", cx, cy)
    panel = page.wait_for(
        f"(() => {{ const t = document.getElementById('region').textContent;"
        f" return /\\bface {face}\\b/.test(t) ? t : ''; }})()",
        lambda: f"the panel to show face {face} at map point ({x}, {y}); it shows {page.panel()!r}")
    if f"object {json.dumps(object_name)}" not in panel:
        raise Failure(f"the panel at ({x}, {y}) does not name object {object_name!r}: {panel!r}")
    outline = page.evaluate("document.getElementById('outline').getAttribute('d')")
    hovered = page.evaluate(f"document.elementFromPoint({cx}, {cy}).getAttribute('d')")
    if not outline or outline != hovered:
        raise Failure(f"the hovered region at ({x}, {y}) is not outlined")
    print(f"hover ({x}, {y}): {panel}")


def smoke_test(faisceau, chromium, work):
    scene, map_file, page_file = (os.path.join(work, n) for n in ("scene.json", "map.json", "view.html"))
    with open(scene, "w") as f:
        json.dump(SCENE, f)
    run([faisceau, "map", scene, "-o", map_file], "faisceau map")
    run([faisceau, "inspect", map_file, "-o", page_file, "--edges"], "faisceau inspect")
    url = "file://" + page_file

    with open(os.path.join(work, "chromium.log"), "w") as log:
        process, devtools = start_chromium(chromium, os.path.join(work, "profile"), log)
        try:
            targets = devtools.call("Target.getTargets")["targetInfos"]
            target = next(t["targetId"] for t in targets if t["type"] == "page")
            session = devtools.call("Target.attachToTarget", targetId=target, flatten=True)["sessionId"]
            page = Page(devtools, session)
            page.call("Network.enable")
            page.call("Page.navigate", url=url)
            page.wait_for("document.readyState === 'complete' && "
                          "document.getElementById('zoom').textContent !== ''", lambda: "the page to load")

            check_hover(page, 50, 50, 1, "left")
            check_hover(page, 150, 50, 2, ODD_NAME)
            check_hover(page, 110, 90, 0, "back")
            title = page.evaluate("document.querySelector('h1').textContent")
            if title != map_file:
                raise Failure(f"the heading is {title!r}, expected the map's path")

            # The wheel zooms in about the pointer: the viewBox shrinks, the map
            # point under the pointer stays (to float precision: Chromium's
            # transforms are single precision, ~1e-7 relative; 1e-4 px on a
            # 200 px map is far above that and far below a wrong zoom centre).
            # Whole client pixels: mouse events round their coordinates.
            view_box = "document.querySelector('#stage > svg').getAttribute('viewBox')"
            before_text = page.evaluate(view_box)
            before = page.view_box()
            cx, cy = (round(v) for v in page.client_point(150, 50))
            pointed = page.map_point(cx, cy)
            page.mouse("mouseWheel", cx, cy, deltaX=0, deltaY=-300)
            page.wait_for(f"{view_box} !== {json.dumps(before_text)}", lambda: "the wheel to change the view")
            after = page.view_box()
            if not after[2] < before[2]:
                raise Failure(f"a wheel up did not zoom in: viewBox {before} -> {after}")
            fixed = page.map_point(cx, cy)
            if abs(fixed[0] - pointed[0]) > 1e-4 or abs(fixed[1] - pointed[1]) > 1e-4:
                raise Failure(f"the wheel did not zoom about the pointer: {pointed} moved to {fixed}")
            print(f"wheel: viewBox {before} -> {after}")

            # A drag pans: the map point under the pointer follows it.
            grabbed = page.map_point(cx, cy)
            page.mouse("mousePressed", cx, cy, button="left", clickCount=1)
            page.mouse("mouseMoved", cx - 40, cy + 10, button="left", buttons=1)
            page.mouse("mouseReleased", cx - 40, cy + 10, button="left", clickCount=1)
            dragged = page.map_point(cx - 40, cy + 10)
            if abs(dragged[0] - grabbed[0]) > 1e-4 or abs(dragged[1] - grabbed[1]) > 1e-4:
                raise Failure(f"a drag did not pan with the pointer: {grabbed} -> {dragged}")
            print(f"drag: viewBox {after} -> {page.view_box()}")

            # The key 0 resets the view.
            for kind in ("keyDown", "keyUp"):
                page.call("Input.dispatchKeyEvent", type=kind, key="0", code="Digit0", text="0",
                          windowsVirtualKeyCode=48)
            page.wait_for(f"{view_box} === '0 0 200 100'",
                          lambda: f"the key 0 to reset the view (viewBox {page.view_box()})")

            coords = page.evaluate("document.getElementById('cursor').textContent")
            if not re.fullmatch(r"x -?\d+\.\d+ px, y -?\d+\.\d+ px", coords):
                raise Failure(f"the cursor's coordinates read {coords!r}")

            requested = {e["params"]["request"]["url"] for e in devtools.events
                         if e["method"] == "Network.requestWillBeSent"}
            if requested != {url}:
                raise Failure(f"the page requested more than itself: {sorted(requested)}")
        finally:
            stop_chromium(process, devtools)


def main():
    if len(sys.argv) != 2:
        sys.exit("usage: inspector_smoke.py FAISCEAU_BINARY")
    chromium = shutil.which("chromium")
    if chromium is None:
        sys.exit("inspector smoke test: FAILED: chromium not found on PATH "
                 "(Debian package chromium; scripts/setup.sh --tests installs it)")
    with tempfile.TemporaryDirectory(prefix="faisceau-inspect-") as work:
        try:
            smoke_test(os.path.abspath(sys.argv[1]), chromium, work)
        except (Failure, subprocess.TimeoutExpired, OSError) as e:
            log = os.path.join(work, "chromium.log")
            if os.path.exists(log):
                with open(log) as f:
                    sys.stderr.write("chromium's output (last lines):\n" + "".join(f.readlines()[-20:]))
            sys.exit(f"inspector smoke test: FAILED: {e}")
    print("inspector smoke test: passed")


if __name__ == "__main__":
    main()
