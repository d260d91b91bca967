"""Headless Chromium driven over the DevTools protocol on a pipe (--remote-debugging-pipe: the browser reads commands
on its fd 3 and writes answers and events on its fd 4, each a JSON text ended by NUL), so that a test can load a report,
see every script error, read the page's state and drag the mouse as a user does. No WebSocket client needed."""
import fcntl
import json
import os
import subprocess
import tempfile


class Browser:
    def __init__(self, width=1300, height=1000):
        commands_read, commands_write = os.pipe()
        answers_read, answers_write = os.pipe()
        # Above 4, so that placing them on 3 and 4 in the child cannot overwrite one with the other.
        high = [fcntl.fcntl(fd, fcntl.F_DUPFD, 10) for fd in (commands_read, answers_write)]
        for fd in (commands_read, answers_write):
            os.close(fd)

        def place_pipes():
            os.dup2(high[0], 3)
            os.dup2(high[1], 4)

        self.profile = tempfile.TemporaryDirectory(prefix="pta-chromium-")
        self.process = subprocess.Popen(
            ["chromium", "--headless", "--no-sandbox", "--disable-gpu", "--remote-debugging-pipe",
             f"--user-data-dir={self.profile.name}", f"--window-size={width},{height}", "about:blank"],
            pass_fds=(3, 4), preexec_fn=place_pipes, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        for fd in high:
            os.close(fd)
        self.to_browser = os.fdopen(commands_write, "wb")
        self.from_browser = os.fdopen(answers_read, "rb")
        self.next_id = 0
        self.events = []
        target = self.call("Target.createTarget", url="about:blank")["targetId"]
        self.session = self.call("Target.attachToTarget", targetId=target, flatten=True)["sessionId"]
        for domain in ("Page", "Runtime", "Log"):
            self.call(f"{domain}.enable", session=self.session)
        self.call("Emulation.setDeviceMetricsOverride", session=self.session, width=width, height=height,
                  deviceScaleFactor=1, mobile=False)

    def _read(self):
        data = b""
        while not data.endswith(b"\0"):
            chunk = self.from_browser.read1(1 << 16)
            if not chunk:
                raise RuntimeError("Chromium closed its DevTools pipe")
            data += chunk
        return [json.loads(part) for part in data[:-1].split(b"\0")]

    def call(self, method, session=None, **params):
        """Sends one command and returns its result, keeping the events that come before it."""
        self.next_id += 1
        message = {"id": self.next_id, "method": method, "params": params}
        if session:
            message["sessionId"] = session
        self.to_browser.write(json.dumps(message).encode() + b"\0")
        self.to_browser.flush()
        while True:
            for answer in self._read():
                if answer.get("id") == self.next_id:
                    if "error" in answer:
                        raise RuntimeError(f"{method}: {answer['error']}")
                    return answer.get("result", {})
                self.events.append(answer)

    def wait_for(self, method):
        while not any(e.get("method") == method for e in self.events):
            self.events += self._read()

    def open(self, path):
        """Loads a file and waits for its load event."""
        self.events.clear()
        self.call("Page.navigate", session=self.session, url="file://" + os.path.abspath(path))
        self.wait_for("Page.loadEventFired")

    def errors(self):
        """Uncaught exceptions, console errors and logged errors since the page was opened."""
        found = []
        for e in self.events:
            method, params = e.get("method"), e.get("params", {})
            if method == "Runtime.exceptionThrown":
                found.append(params["exceptionDetails"].get("exception", {}).get("description")
                             or params["exceptionDetails"].get("text"))
            elif method == "Runtime.consoleAPICalled" and params.get("type") == "error":
                found.append(" ".join(str(a.get("value", a.get("description"))) for a in params.get("args", [])))
            elif method == "Log.entryAdded" and params["entry"].get("level") == "error":
                found.append(params["entry"].get("text"))
        return found

    def evaluate(self, expression):
        """The value of a JavaScript expression in the page (JSON-serialisable)."""
        result = self.call("Runtime.evaluate", session=self.session, expression=expression, returnByValue=True,
                           awaitPromise=True)
        if "exceptionDetails" in result:
            raise RuntimeError(f"{expression}: {result['exceptionDetails']}")
        return result["result"].get("value")

    def drag(self, x0, y0, x1, y1, steps=8):
        """Presses the left button at (x0, y0) of the viewport, moves to (x1, y1) and releases it."""
        mouse = lambda kind, x, y, **extra: self.call("Input.dispatchMouseEvent", session=self.session, type=kind,
                                                      x=x, y=y, button="left", **extra)
        mouse("mouseMoved", x0, y0, buttons=0)
        mouse("mousePressed", x0, y0, buttons=1, clickCount=1)
        for k in range(1, steps + 1):
            mouse("mouseMoved", x0 + (x1 - x0) * k / steps, y0 + (y1 - y0) * k / steps, buttons=1)
        mouse("mouseReleased", x1, y1, buttons=0, clickCount=1)

    def close(self):
        try:
            self.call("Browser.close")
        except RuntimeError:
            pass
        self.process.wait(timeout=30)
        self.to_browser.close()
        self.from_browser.close()
        self.profile.cleanup()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()


def check_figures(browser, page):
    """Opens a report and checks what a user sees of its plots: no script error, every figure drawn (one uPlot chart
    per panel, each canvas with ink on it), and a drag on the first chart zooms its x axis (and every chart sharing it),
    a double-click restoring it. Returns a list of what failed, empty when all holds, and the charts' count."""
    browser.open(page)
    problems = [f"script error: {e}" for e in browser.errors()]
    figures = browser.evaluate("""[...document.querySelectorAll('div.figure')].map(f => ({
        panels: JSON.parse(f.querySelector('script').textContent).panels.length,
        charts: (f.plots || []).length,
        inked: (f.plots || []).filter(u => {
          const c = u.ctx.canvas, d = u.ctx.getImageData(0, 0, c.width, c.height).data;
          for (let k = 3; k < d.length; k += 4) if (d[k] !== 0) return true;
          return false;
        }).length,
        shared: JSON.parse(f.querySelector('script').textContent).shared_x}))""")
    if not figures:
        problems.append("no figure on the page")
    for k, f in enumerate(figures):
        if not (f["panels"] == f["charts"] == f["inked"]):
            problems.append(f"figure {k}: {f['panels']} panels, {f['charts']} charts drawn, {f['inked']} with ink")
    if problems:
        return problems, 0
    scales = "document.querySelector('div.figure').plots.map(u => [u.scales.x.min, u.scales.x.max])"
    before = browser.evaluate(scales)
    browser.evaluate("document.querySelector('div.figure').plots[0].over.scrollIntoView({block: 'center'})")
    box = browser.evaluate("(() => { const r = document.querySelector('div.figure').plots[0].over"
                           ".getBoundingClientRect(); return [r.left, r.top, r.width, r.height]; })()")
    left, top, width, height = box
    browser.drag(left + 0.3 * width, top + 0.5 * height, left + 0.5 * width, top + 0.5 * height)
    after = browser.evaluate(scales)
    span_before, span_after = before[0][1] - before[0][0], after[0][1] - after[0][0]
    if not 0.1 * span_before < span_after < 0.3 * span_before or not after[0][0] > before[0][0]:
        problems.append(f"a drag over a fifth of the first chart did not zoom its x axis: {before[0]} -> {after[0]}")
    if figures[0]["shared"] and any(abs(a[0] - after[0][0]) > 1e-6 * span_before or
                                    abs(a[1] - after[0][1]) > 1e-6 * span_before for a in after):
        problems.append(f"the charts sharing the x axis did not follow the zoom: {after}")
    browser.call("Input.dispatchMouseEvent", session=browser.session, type="mousePressed", x=left + 0.5 * width,
                 y=top + 0.5 * height, button="left", buttons=1, clickCount=2)
    browser.call("Input.dispatchMouseEvent", session=browser.session, type="mouseReleased", x=left + 0.5 * width,
                 y=top + 0.5 * height, button="left", buttons=0, clickCount=2)
    reset = browser.evaluate(scales)
    if abs(reset[0][0] - before[0][0]) > 1e-9 * span_before or abs(reset[0][1] - before[0][1]) > 1e-9 * span_before:
        problems.append(f"a double-click did not restore the x axis: {before[0]} -> {reset[0]}")
    problems += [f"script error: {e}" for e in browser.errors()]
    return problems, sum(f["charts"] for f in figures)
