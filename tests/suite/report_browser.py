"""report.html as a person sees it, in a real browser (issue 42): Debian's chromium, headless,
driven over the DevTools protocol (Debian's python3-websocket) with real input events: the
pointer moved by the browser's input pipeline, text typed into the name filter, a count
clicked. Each check prints "ok: ..." or "FAIL: ..."; the exit status is the number of failures.

Usage: report_browser.py CHECK REPORT.html [ARGS...]
  failing REPORT RESULTS.csv [RUN]  counts, filters, the three images of the first failing
                               case loaded, and the magnifier following the pointer (the
                               pictures in RUN, the results' folder without it)
  missing REPORT               the negative control: a failing case whose result image was
                               removed is seen as not loaded
  hostile REPORT               a stranger's markup in a case's detail is shown as text, not run
  large REPORT RESULTS.csv     a 1,000-case report opens: counts and rows, and how long it took
"""
import base64
import csv
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time
import urllib.request

import websocket

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "support"))
from png import read_png  # noqa: E402 (tests/support/png.py)

failures = 0


def check(ok, what):
    global failures
    print(("ok: " if ok else "FAIL: ") + what, flush=True)
    failures += 0 if ok else 1
    return ok


class Browser:
    """One headless chromium with one page, spoken to over the DevTools protocol."""

    def __init__(self, width=1280, height=1000):
        self.profile = tempfile.mkdtemp(prefix="shadelab-chromium-")
        # --no-sandbox: the tests run as root in CI, where chromium's sandbox refuses to start.
        self.process = subprocess.Popen(
            ["chromium", "--headless", "--no-sandbox", "--disable-gpu", "--no-first-run",
             "--no-default-browser-check", "--disable-extensions", "--hide-scrollbars",
             "--force-device-scale-factor=1", "--force-color-profile=srgb",
             f"--window-size={width},{height}", f"--user-data-dir={self.profile}",
             # Chromium refuses a DevTools socket from an origin it was not told to allow
             # (403 on the handshake, seen in a fresh Debian root); the client sends none.
             "--remote-debugging-port=0", "--remote-allow-origins=*", "about:blank"],
            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        port_file = os.path.join(self.profile, "DevToolsActivePort")
        deadline = time.time() + 30
        while not os.path.exists(port_file) or os.path.getsize(port_file) == 0:
            if time.time() > deadline or self.process.poll() is not None:
                raise RuntimeError("chromium did not start (no DevToolsActivePort)")
            time.sleep(0.05)
        port = open(port_file).read().split()[0]
        targets = json.load(urllib.request.urlopen(f"http://127.0.0.1:{port}/json/list"))
        page = next(t for t in targets if t["type"] == "page")
        self.socket = websocket.create_connection(page["webSocketDebuggerUrl"], timeout=60,
                                                  suppress_origin=True)
        self.next_id = 0
        self.events = []
        self.call("Page.enable")
        self.call("Runtime.enable")

    def call(self, method, **params):
        self.next_id += 1
        self.socket.send(json.dumps({"id": self.next_id, "method": method, "params": params}))
        while True:
            message = json.loads(self.socket.recv())
            if message.get("id") == self.next_id:
                if "error" in message:
                    raise RuntimeError(f"{method}: {message['error']}")
                return message["result"]
            self.events.append(message)

    def wait_event(self, method, seconds=30):
        deadline = time.time() + seconds
        while time.time() < deadline:
            for i, event in enumerate(self.events):
                if event.get("method") == method:
                    return self.events.pop(i)
            self.socket.settimeout(max(0.1, deadline - time.time()))
            self.events.append(json.loads(self.socket.recv()))
        raise RuntimeError(f"no {method} in {seconds} s")

    def open(self, path):
        """Loads the file; the seconds from the navigation to the load event."""
        self.events.clear()
        start = time.time()
        self.call("Page.navigate", url="file://" + os.path.abspath(path))
        self.wait_event("Page.loadEventFired")
        return time.time() - start

    def js(self, expression):
        result = self.call("Runtime.evaluate", expression=expression, returnByValue=True,
                           awaitPromise=True)
        if "exceptionDetails" in result:
            raise RuntimeError(f"{expression}: {result['exceptionDetails']}")
        return result["result"].get("value")

    def mouse(self, kind, x, y, **extra):
        self.call("Input.dispatchMouseEvent", type=kind, x=x, y=y, **extra)

    def click(self, x, y):
        self.mouse("mouseMoved", x, y)
        self.mouse("mousePressed", x, y, button="left", clickCount=1)
        self.mouse("mouseReleased", x, y, button="left", clickCount=1)

    def screen_pixel(self, x, y):
        """The colour the page shows at viewport pixel (x, y)."""
        # The clip is in the document's coordinates, the point in the viewport's.
        left, top = self.js("[window.scrollX, window.scrollY]")
        shot = self.call("Page.captureScreenshot", format="png",
                         clip={"x": x + left, "y": y + top, "width": 1, "height": 1, "scale": 1})
        return read_png(base64.b64decode(shot["data"]))[2][0][0][:3]

    def close(self):
        try:
            self.socket.close()
        finally:
            self.process.kill()
            self.process.wait()
            shutil.rmtree(self.profile, ignore_errors=True)


def visible(browser, selector):
    return browser.js(f"Array.from(document.querySelectorAll({json.dumps(selector)}))"
                      ".filter(e => e.getClientRects().length > 0).length")


def centre(browser, selector):
    box = browser.js(f"(() => {{ const r = document.querySelector({json.dumps(selector)})"
                     ".getBoundingClientRect(); return [r.left, r.top, r.width, r.height]; })()")
    return box[0] + box[2] / 2, box[1] + box[3] / 2


def images_loaded(browser, article, seconds=10):
    """The natural sizes of the article's three images, once each has loaded or failed."""
    browser.js(f"document.querySelector({json.dumps(article)}).scrollIntoView()")
    expression = (f"Array.from(document.querySelectorAll({json.dumps(article + ' img')}))"
                  ".map(i => [i.complete, i.naturalWidth, i.naturalHeight])")
    deadline = time.time() + seconds
    while True:
        sizes = browser.js(expression)
        if (sizes and all(done for done, _, _ in sizes)) or time.time() > deadline:
            return [(w, h) for _, w, h in sizes]
        time.sleep(0.05)


def check_filters(browser, rows):
    statuses = {}
    for row in rows:
        statuses[row["status"]] = statuses.get(row["status"], 0) + 1
    total = len(rows)
    shown = browser.js("document.getElementById('shown').textContent")
    check(shown == f"{total} of {total} cases shown", f"all {total} cases shown: '{shown}'")
    for status, count in statuses.items():
        seen = browser.js(f"document.querySelector('#counts li[data-status=\"{status}\"] .count')"
                          ".textContent")
        check(seen == str(count), f"the count of {status} is {count}: page says {seen}")
    check(visible(browser, "#cases tbody tr") == total, f"{total} table rows visible")
    # A count clicked with the pointer filters by its status.
    x, y = centre(browser, '#counts li[data-status="pass"]')
    browser.click(x, y)
    passing = statuses.get("pass", 0)
    check(visible(browser, "#cases tbody tr") == passing,
          f"clicking the pass count leaves its {passing} rows: {visible(browser, '#cases tbody tr')}")
    check(visible(browser, "#failures .failure") == 0, "and hides every failing case's section")
    # Back to all, then a model's name typed into the name filter.
    x, y = centre(browser, '#counts li[data-status=""]')
    browser.click(x, y)
    model = rows[-1]["case"].split("/")[0]
    x, y = centre(browser, "#name-filter")
    browser.click(x, y)
    browser.call("Input.insertText", text=model + "/")
    expected = sum(1 for r in rows if (model + "/") in r["case"].lower())
    check(visible(browser, "#cases tbody tr") == expected,
          f"typing '{model}/' leaves its {expected} rows: {visible(browser, '#cases tbody tr')}")
    browser.js("document.getElementById('name-filter').value = ''; "
               "document.getElementById('name-filter').dispatchEvent(new Event('input'))")
    # The status menu's 'failing the run'.
    browser.js("const s = document.getElementById('status-filter'); s.value = 'failing'; "
               "s.dispatchEvent(new Event('change'))")
    failing = sum(statuses.get(s, 0) for s in ("fail", "crash", "timeout", "unexpected-pass"))
    check(visible(browser, "#cases tbody tr") == failing, f"'failing the run' leaves {failing} rows")
    browser.js("const t = document.getElementById('status-filter'); t.value = ''; "
               "t.dispatchEvent(new Event('change'))")


def check_magnifier(browser, article, folder, case):
    """The pointer over the heat map at pixel (x, y) shows that pixel of all three images."""
    images = [read_png(open(os.path.join(folder, part, case + ".png"), "rb").read())[2]
              for part in ("actual", "expected", "heatmaps")]
    pixels = images[2]
    width, height = len(pixels[0]), len(pixels)
    # The heat map's brightest pixel and its darkest, so following the pointer shows.
    everywhere = [(x, y) for y in range(height) for x in range(width)]
    points = [max(everywhere, key=lambda p: sum(pixels[p[1]][p[0]][:3])),
              min(everywhere, key=lambda p: sum(pixels[p[1]][p[0]][:3]))]
    box = browser.js(f"(() => {{ const r = document.querySelector('{article} img[alt=\"heat map\"]')"
                     ".getBoundingClientRect(); return [r.left, r.top, r.width, r.height]; })()")
    for px, py in points:
        x = box[0] + (px + 0.5) * box[2] / width
        y = box[1] + (py + 0.5) * box[3] / height
        browser.mouse("mouseMoved", x, y)
        lenses = browser.js(f"Array.from(document.querySelectorAll('{article} .lens')).map(l => "
                            "[l.classList.contains('shown'), +l.dataset.x, +l.dataset.y, "
                            "l.getBoundingClientRect().left + l.offsetWidth / 2 - "
                            "l.parentElement.querySelector('img').getBoundingClientRect().left, "
                            "l.getBoundingClientRect().top + l.offsetHeight / 2 - "
                            "l.parentElement.querySelector('img').getBoundingClientRect().top])")
        check(len(lenses) == 3 and all(shown for shown, *_ in lenses),
              f"the pointer at ({px}, {py}) shows three lenses: {lenses}")
        check(all((lx, ly) == (px, py) for _, lx, ly, _, _ in lenses),
              f"each lens is at pixel ({px}, {py}): {[(l[1], l[2]) for l in lenses]}")
        spots = {(round(cx), round(cy)) for *_, cx, cy in lenses}
        check(len(spots) == 1, f"the lenses sit at the same spot of each image: {spots}")
        text = browser.js(f"document.querySelector('{article} .pointer').textContent")
        check(text == f"pixel ({px}, {py})", f"the pointer's pixel is named: '{text}'")
        # What each lens shows at its centre is that pixel of its picture.
        for index, (part, picture) in enumerate(zip(["result", "expected image", "heat map"],
                                                    images)):
            lens = browser.js(f"(() => {{ const r = document.querySelectorAll('{article} .lens')"
                              f"[{index}].getBoundingClientRect(); return [r.left + r.width / 2, "
                              "r.top + r.height / 2]; })()")
            shown = browser.screen_pixel(int(lens[0]), int(lens[1]))
            want = picture[py][px][:3]
            check(all(abs(a - b) <= 2 for a, b in zip(shown, want)),
                  f"the {part}'s lens shows pixel ({px}, {py}): {shown}, the file's {want}")
    browser.mouse("mouseMoved", 2, 2)
    hidden = browser.js(f"Array.from(document.querySelectorAll('{article} .lens'))"
                        ".every(l => !l.classList.contains('shown'))")
    check(hidden, "the lenses go when the pointer leaves")


def main():
    check_name, report = sys.argv[1], sys.argv[2]
    browser = Browser()
    try:
        seconds = browser.open(report)
        if check_name in ("failing", "large"):
            rows = list(csv.DictReader(open(sys.argv[3], newline="")))
            check_filters(browser, rows)
            if check_name == "large":
                print(f"opened {len(rows)} cases ({os.path.getsize(report)} bytes) in "
                      f"{seconds:.3f} s", flush=True)
                return
            failing = [r for r in rows if r["status"] == "fail" and r["heatmap"]]
            index = rows.index(failing[0])
            article = f"#case-{index}"
            width, height = map(int, failing[0]["case"].split("/")[3].split("x"))
            sizes = images_loaded(browser, article)
            check(sizes == [(width, height)] * 3,
                  f"the result, expected image and heat map load at {width}x{height}: {sizes}")
            folder = sys.argv[4] if len(sys.argv) > 4 else os.path.dirname(sys.argv[3])
            check_magnifier(browser, article, folder, failing[0]["case"])
        elif check_name == "missing":
            sizes = images_loaded(browser, "#failures .failure")
            check(any(w == 0 for w, _ in sizes) or len(sizes) < 3,
                  f"a removed image is seen as not loaded: {sizes}")
        elif check_name == "hostile":
            scripts = browser.js("document.scripts.length")
            check(scripts == 1, f"only the page's own script is in the page: {scripts}")
            injected = browser.js("document.querySelectorAll('[data-injected], img[src=\"x\"]')"
                                  ".length")
            check(injected == 0, f"no element from a stranger's detail: {injected}")
            text = browser.js("document.body.textContent")
            check("<img src=x data-injected" in text, "the detail's markup is shown as text")
            ran = browser.js("typeof window.shadelabInjected")
            check(ran == "undefined", f"no stranger's script ran: {ran}")
    finally:
        browser.close()


if __name__ == "__main__":
    try:
        main()
    except Exception as error:  # the check's own failure is a failure, not a traceback
        check(False, f"{sys.argv[1]}: {type(error).__name__}: {error}")
    sys.exit(failures)
