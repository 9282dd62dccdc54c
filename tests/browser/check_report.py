#!/usr/bin/env python3
"""Loads adaptrace compare reports in headless Chromium and reports what each page did.

    check_report.py REPORT.html SCREENSHOT.png [REPORT.html SCREENSHOT.png ...]
                    [--chromium PATH] [--timeout SECONDS]       (SCREENSHOT "-": none)

Chromium is driven over the DevTools protocol on --remote-debugging-pipe (fds 3 and 4,
NUL-terminated JSON), so no port, WebSocket or third-party package is needed: the standard
library only. One browser loads every page, each in a tab of its own, from file://. Prints
one JSON object on stdout:

    {"ok": true, "browser": "Chrome/...", "seconds": S, "pages": [
      {"url": ..., "title": ..., "console_errors": [...],
       "images": N, "images_decoded": N, "broken_images": [src...],
       "result_rows": N, "row_labels": [...], "row_methods": [...],  (#results tbody tr.run)
       "compare_options": N, "compare_images": N, "compare_status": "...", "plots": N,
       "page_width": PX, "page_height": PX, "screenshot": PATH, "screenshot_bytes": N}, ...]}

"ok" is false (with "error" and the end of chromium's stderr) when the browser could not be
started or driven; the checks themselves are left to the caller
(tests/report_browser_test.cpp). console_errors holds console.error calls, uncaught
exceptions and the browser's own error log entries (a resource that failed to load, a blocked
request...), each as "kind: text". Exit status: 0 when "ok", 2 otherwise.
"""

import argparse
import base64
import fcntl
import json
import os
import pathlib
import select
import shutil
import subprocess
import sys
import tempfile
import time

# Headless, as root, without a GPU, and nothing that reaches for the (closed) network.
CHROMIUM_FLAGS = [
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--no-default-browser-check",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--disable-extensions",
    "--disable-default-apps",
    "--disable-dev-shm-usage",  # containers often have a 64 MB /dev/shm
    "--hide-scrollbars",
    "--mute-audio",
    "--remote-debugging-pipe",
]

# Evaluated in the page once it has loaded: waits for every image to finish decoding, then
# describes the page. Kept here, not in the product page.
PAGE_PROBE = r"""
(async () => {
  const images = [...document.images];
  await Promise.all(images.map(i => i.decode().catch(() => null)));
  const decoded = images.filter(i => i.complete && i.naturalWidth > 0 && i.naturalHeight > 0);
  const rows = [...document.querySelectorAll('#results tbody tr.run')];
  const cell = (row, key) => {
    const td = row.querySelector('td[data-key="' + key + '"]');
    return td ? td.getAttribute('data-value') : null;
  };
  let compareImages = null;
  const data = document.getElementById('compare-data');
  if (data) { try { compareImages = JSON.parse(data.textContent).images.length; } catch (e) {} }
  const status = document.getElementById('compare-status');
  const selA = document.getElementById('compare-a');
  return {
    title: document.title,
    images: images.length,
    images_decoded: decoded.length,
    broken_images: images.filter(i => !decoded.includes(i))
        .map(i => i.getAttribute('src') || i.id || '(no src)'),
    result_rows: rows.length,
    row_labels: rows.map(r => r.getAttribute('data-label')),
    row_methods: rows.map(r => cell(r, 'method')),
    compare_options: selA ? selA.options.length : -1,
    compare_images: compareImages,
    compare_status: status ? status.textContent : null,
    plots: document.querySelectorAll('svg.plot').length,
    page_width: document.documentElement.scrollWidth,
    page_height: document.documentElement.scrollHeight,
  };
})()
"""


class Browser:
    """A headless Chromium and a DevTools session over its pipe."""

    def __init__(self, chromium, profile, timeout):
        self.deadline = time.monotonic() + timeout
        self.next_id = 0
        self.events = []
        self.buffer = b""
        # fd 3: commands to the browser, fd 4: its replies and events.
        to_browser_r, self.to_browser = os.pipe()
        self.from_browser, from_browser_w = os.pipe()
        self.stderr = open(os.path.join(profile, "chromium.stderr"), "wb")

        def child_fds():
            # Via fds >= 10 first, so that neither end overwrites the other on its way to 3/4.
            r = fcntl.fcntl(to_browser_r, fcntl.F_DUPFD, 10)
            w = fcntl.fcntl(from_browser_w, fcntl.F_DUPFD, 10)
            os.dup2(r, 3)  # os.dup2 makes 3 and 4 inheritable; everything else Python opened
            os.dup2(w, 4)  # is close-on-exec
            os.close(r)
            os.close(w)

        # close_fds=False, or subprocess would close 3 and 4 after child_fds.
        self.process = subprocess.Popen(
            [chromium, *CHROMIUM_FLAGS, f"--user-data-dir={profile}", "about:blank"],
            stdin=subprocess.DEVNULL, stdout=self.stderr, stderr=self.stderr,
            preexec_fn=child_fds, close_fds=False)
        os.close(to_browser_r)
        os.close(from_browser_w)

    def left(self):
        return self.deadline - time.monotonic()

    def _read_message(self):
        while b"\0" not in self.buffer:
            remaining = self.left()
            if remaining <= 0:
                raise TimeoutError("chromium did not answer in time")
            ready, _, _ = select.select([self.from_browser], [], [], remaining)
            if not ready:
                continue
            chunk = os.read(self.from_browser, 1 << 20)
            if not chunk:
                raise ConnectionError(
                    f"chromium closed the DevTools pipe (exit status {self.process.poll()})")
            self.buffer += chunk
        message, self.buffer = self.buffer.split(b"\0", 1)
        return json.loads(message)

    def send(self, method, params=None, session=None):
        """Sends a command and returns its result, keeping the events that come meanwhile."""
        self.next_id += 1
        message = {"id": self.next_id, "method": method, "params": params or {}}
        if session:
            message["sessionId"] = session
        try:
            os.write(self.to_browser, json.dumps(message).encode() + b"\0")
        except BrokenPipeError:
            time.sleep(0.2)
            raise ConnectionError(
                f"chromium is not running (exit status {self.process.poll()})") from None
        while True:
            reply = self._read_message()
            if reply.get("id") == self.next_id:
                if "error" in reply:
                    raise RuntimeError(f"{method}: {reply['error'].get('message')}")
                return reply.get("result", {})
            if "method" in reply:
                self.events.append(reply)

    def wait_for(self, method, session=None):
        """Returns the first event `method` (of `session`), seen before or now."""
        while True:
            for event in self.events:
                if event["method"] == method and (not session or event.get("sessionId") == session):
                    self.events.remove(event)
                    return event
            event = self._read_message()
            if "method" in event:
                self.events.append(event)

    def close(self):
        try:
            if self.process.poll() is None:
                try:
                    self.deadline = time.monotonic() + 3
                    self.send("Browser.close")
                except Exception:
                    pass
                try:
                    self.process.wait(timeout=3)
                except subprocess.TimeoutExpired:
                    self.process.kill()
                    self.process.wait()
        finally:
            for fd in (self.to_browser, self.from_browser):
                try:
                    os.close(fd)
                except OSError:
                    pass
            self.stderr.close()


def console_errors(events):
    """The errors among the page's console calls, exceptions and log entries."""
    errors = []
    for event in events:
        method, params = event["method"], event.get("params", {})
        if method == "Runtime.consoleAPICalled" and params.get("type") in ("error", "assert"):
            text = " ".join(str(a.get("value", a.get("description", ""))) for a in params.get("args", []))
            errors.append(f"console.{params['type']}: {text}")
        elif method == "Runtime.exceptionThrown":
            details = params.get("exceptionDetails", {})
            description = details.get("exception", {}).get("description") or details.get("text")
            errors.append(f"exception: {description} (line {details.get('lineNumber')})")
        elif method == "Log.entryAdded":
            entry = params.get("entry", {})
            if entry.get("level") == "error":
                where = f" [{entry['url']}]" if entry.get("url") else ""
                errors.append(f"{entry.get('source', 'log')}: {entry.get('text')}{where}")
    return errors


def check_page(browser, report, screenshot):
    """Loads one page in a tab of its own; its probe, console errors and screenshot."""
    url = report.resolve().as_uri()
    # A fresh tab, attached in flat mode so that its events carry its sessionId.
    target = browser.send("Target.createTarget", {"url": "about:blank"})["targetId"]
    session = browser.send("Target.attachToTarget",
                           {"targetId": target, "flatten": True})["sessionId"]
    for domain in ("Page", "Runtime", "Log"):
        browser.send(f"{domain}.enable", session=session)
    browser.send("Emulation.setDeviceMetricsOverride",
                 {"width": 1280, "height": 900, "deviceScaleFactor": 1, "mobile": False},
                 session=session)
    browser.events.clear()  # about:blank's
    navigation = browser.send("Page.navigate", {"url": url}, session=session)
    if navigation.get("errorText"):
        raise RuntimeError(f"navigating to {url}: {navigation['errorText']}")
    browser.wait_for("Page.loadEventFired", session)
    probe = browser.send("Runtime.evaluate",
                         {"expression": PAGE_PROBE, "awaitPromise": True, "returnByValue": True},
                         session=session)
    if "exceptionDetails" in probe:
        raise RuntimeError(f"the page probe failed: {probe['exceptionDetails']}")
    result = probe["result"]["value"]
    png = b""
    if str(screenshot) != "-":
        # The whole page, not only the viewport.
        metrics = browser.send("Page.getLayoutMetrics", session=session)
        size = metrics.get("cssContentSize") or metrics["contentSize"]
        shot = browser.send("Page.captureScreenshot", {
            "format": "png", "captureBeyondViewport": True,
            "clip": {"x": 0, "y": 0, "width": size["width"], "height": size["height"], "scale": 1},
        }, session=session)
        png = base64.b64decode(shot["data"])
        screenshot.parent.mkdir(parents=True, exist_ok=True)
        screenshot.write_bytes(png)
    # A last round trip, so that whatever the page logged until now has arrived.
    browser.send("Runtime.evaluate", {"expression": "0"}, session=session)
    events = [e for e in browser.events if e.get("sessionId") == session]
    browser.send("Target.closeTarget", {"targetId": target})
    browser.events.clear()
    result.update({"url": url, "console_errors": console_errors(events),
                   "screenshot": str(screenshot) if png else None, "screenshot_bytes": len(png)})
    return result


def check(pages, chromium, timeout):
    """Every (report, screenshot) of `pages` in one browser."""
    start = time.monotonic()
    profile = tempfile.mkdtemp(prefix="adaptrace-chromium-")
    browser = None
    result = {"ok": True, "chromium": chromium, "pages": []}
    try:
        browser = Browser(chromium, profile, timeout)
        result["browser"] = browser.send("Browser.getVersion").get("product")
        for report, screenshot in pages:
            result["pages"].append(check_page(browser, report, screenshot))
    except Exception as error:  # reported, not raised: the caller wants JSON either way
        result["ok"] = False
        result["error"] = f"{type(error).__name__}: {error}"
        try:
            text = pathlib.Path(profile, "chromium.stderr").read_text(errors="replace")
            result["chromium_stderr"] = text[-2000:]
        except OSError:
            pass
    finally:
        if browser:
            browser.close()
        shutil.rmtree(profile, ignore_errors=True)
    result["seconds"] = round(time.monotonic() - start, 3)
    return result


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("pages", nargs="+", type=pathlib.Path, metavar="REPORT.html SCREENSHOT.png")
    parser.add_argument("--chromium", default=shutil.which("chromium") or "/usr/bin/chromium")
    parser.add_argument("--timeout", type=float, default=30, help="for everything, in seconds")
    args = parser.parse_args()
    if len(args.pages) % 2:
        parser.error("give each report with its screenshot file")
    pages = list(zip(args.pages[::2], args.pages[1::2]))
    result = check(pages, args.chromium, args.timeout)
    json.dump(result, sys.stdout, indent=1)
    sys.stdout.write("\n")
    return 0 if result["ok"] else 2


if __name__ == "__main__":
    sys.exit(main())
