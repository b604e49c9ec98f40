#!/usr/bin/env python3
"""Opens a `campaign report` page in headless Chromium, as a person would, and checks it.

Run it with networking disabled (`unshare -n python3 check_report.py ...`: a fresh network
namespace holds only a loopback interface, which is down); it refuses to run otherwise.

1. `chromium --headless --dump-dom`: the DOM after the page's script ran has the tables
   asked for, the expected number of rows in the table of runs, exactly one inline <svg>
   in each figure and the expected number of figures, and refers to no URL.
2. Over the DevTools protocol (--remote-debugging-pipe; no port): loading it requests no
   URL but its own file, and logs no console error or exception; a real mouse click on
   the header of a numeric column of the runs table reorders the rows ascending by that
   column (missing values last) and a second click reverses them. With --screenshot it
   saves a PNG of the page's top.

Prints one line per check and exits 0 when all pass, 1 when any fails, 2 on bad use.
"""
import argparse
import base64
import html.parser
import os
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import cdp  # noqa: E402


VOID = {"area", "base", "br", "col", "embed", "hr", "img", "input", "link", "meta", "source", "track", "wbr"}


class Dom(html.parser.HTMLParser):
    """What the checks need of a dumped DOM."""

    def __init__(self):
        super().__init__(convert_charrefs=True)
        self.tables = []        # ids of table.data
        self.run_rows = 0       # rows of table#runs's body
        self.figures = []       # [figure id, number of <svg> directly inside]
        self.urls = []          # src/href/url(...) values that leave the page
        self._stack = []        # open tags
        self._in_runs_body = False
        self._table_ids = []    # the ids of the open tables

    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        if tag == "table":
            self._table_ids.append(a.get("id", ""))
            if "data" in a.get("class", "").split():
                self.tables.append(a.get("id", ""))
        if tag == "tbody" and self._table_ids and self._table_ids[-1] == "runs":
            self._in_runs_body = True
        if tag == "tr" and self._in_runs_body:
            self.run_rows += 1
        if tag == "figure" and "plot" in a.get("class", "").split():
            self.figures.append([a.get("id", ""), 0])
        if tag == "svg" and self._stack and self._stack[-1] == "figure" and self.figures:
            self.figures[-1][1] += 1
        for name in ("src", "href", "xlink:href", "action", "srcset", "poster", "data"):
            value = a.get(name)
            if value is not None and not value.startswith("#"):
                self.urls.append(f"<{tag} {name}={value}>")
        if tag in ("link", "iframe", "object", "embed", "img", "image", "audio", "video", "source"):
            self.urls.append(f"<{tag}>")
        if tag == "script" and "src" in a:
            self.urls.append("<script src>")
        if tag not in VOID:
            self._stack.append(tag)

    def handle_endtag(self, tag):
        if tag == "tbody":
            self._in_runs_body = False
        if tag == "table" and self._table_ids:
            self._table_ids.pop()
        while self._stack:
            if self._stack.pop() == tag:
                break

    def handle_data(self, data):
        if self._stack and self._stack[-1] == "style":
            for marker in ("url(", "@import"):
                if marker in data:
                    self.urls.append(f"style with {marker}")


class Checks:
    def __init__(self):
        self.failed = 0

    def check(self, ok, what):
        print(("ok    " if ok else "FAIL  ") + what, flush=True)
        self.failed += 0 if ok else 1


def network_is_off():
    """Only a loopback interface in this network namespace."""
    with open("/proc/net/dev") as f:
        names = [line.split(":")[0].strip() for line in f.readlines()[2:]]
    return [n for n in names if n != "lo"]


def dump_dom(chromium, url):
    with tempfile.TemporaryDirectory(prefix="dump-dom-profile-") as profile:
        done = subprocess.run(cdp.headless_command(chromium, profile, ["--dump-dom", url]),
                              capture_output=True, text=True, timeout=120)
    if done.returncode != 0:
        raise RuntimeError(f"chromium --dump-dom exited {done.returncode}: {done.stderr[-800:]}")
    return done.stdout


def check_dom(dom_text, args, checks):
    dom = Dom()
    dom.feed(dom_text)
    for table in args.tables:
        checks.check(table in dom.tables, f"dump-dom: table #{table} is there")
    checks.check(dom.run_rows == args.runs, f"dump-dom: {dom.run_rows} rows in the table of runs (expected {args.runs})")
    checks.check(len(dom.figures) == args.figures,
                 f"dump-dom: {len(dom.figures)} figures (expected {args.figures})")
    without = [f"{i} ({n} <svg>)" for i, n in dom.figures if n != 1]
    checks.check(not without, "dump-dom: one inline <svg> in each figure" + (f"; not in {without[:5]}" if without else ""))
    checks.check(not dom.urls, "dump-dom: no reference to any URL" + (f"; found {dom.urls[:5]}" if dom.urls else ""))


class Page:
    """The report in a browser tab, through the DevTools protocol."""

    def __init__(self, browser, url):
        self.b = browser
        self.url = url
        self.s = browser.open_page()
        for domain in ("Page", "Runtime", "Log", "Network"):
            browser.send(domain + ".enable", session=self.s)
        browser.send("Emulation.setDeviceMetricsOverride",
                     {"width": 1280, "height": 1600, "deviceScaleFactor": 1, "mobile": False}, session=self.s)
        browser.send("Page.navigate", {"url": url}, session=self.s)
        browser.wait_for("Page.loadEventFired", self.s)

    def eval(self, expression):
        reply = self.b.send("Runtime.evaluate", {"expression": expression, "returnByValue": True}, session=self.s)
        if "exceptionDetails" in reply:
            raise cdp.CdpError(f"{expression}: {reply['exceptionDetails'].get('text')}")
        return reply["result"].get("value")

    def click(self, selector):
        """A left click through the browser's input pipeline at the element's centre."""
        x, y = self.eval(f"""(() => {{ const e = document.querySelector({selector!r}); e.scrollIntoView({{block: "center"}});
            const r = e.getBoundingClientRect(); return [r.x + r.width / 2, r.y + r.height / 2]; }})()""")
        for kind in ("mousePressed", "mouseReleased"):
            self.b.send("Input.dispatchMouseEvent",
                        {"type": kind, "x": x, "y": y, "button": "left", "clickCount": 1}, session=self.s)

    def problems(self):
        """Requests for anything but the page itself, console errors and exceptions."""
        requests, errors = [], []
        for session, method, p in self.b.events:
            if session != self.s:
                continue
            if method == "Network.requestWillBeSent" and p["request"]["url"] != self.url:
                requests.append(p["request"]["url"])
            elif method == "Runtime.consoleAPICalled" and p.get("type") in ("error", "assert"):
                errors.append("console." + p["type"] + ": " + " ".join(str(a.get("value", a.get("description")))
                                                                      for a in p.get("args", [])))
            elif method == "Runtime.exceptionThrown":
                d = p["exceptionDetails"]
                errors.append("exception: " + d.get("exception", {}).get("description", d.get("text", "")))
            elif method == "Log.entryAdded" and p["entry"]["level"] == "error":
                errors.append("log: " + p["entry"]["text"])
        return requests, errors

    def screenshot(self, file):
        self.eval("window.scrollTo(0, 0)")
        data = self.b.send("Page.captureScreenshot", {"format": "png"}, session=self.s)["data"]
        with open(file, "wb") as f:
            f.write(base64.b64decode(data))


def column_values(page, column):
    """The sort keys of one column of the runs table, in the rows' order (None: missing)."""
    return page.eval(f"""Array.from(document.querySelectorAll("#runs tbody tr")).map(r => {{
        const c = r.cells[{column}]; const v = parseFloat(c.hasAttribute("data-value") ? c.getAttribute("data-value") : "");
        return isNaN(v) ? null : v; }})""")


def sorted_as(values, descending):
    present = [v for v in values if v is not None]
    missing_last = all(v is None for v in values[len(present):])
    return missing_last and present == sorted(present, reverse=descending)


def check_sorting(page, args, checks):
    header = page.eval(f"""Array.from(document.querySelectorAll("#runs thead th")).findIndex(
        th => th.textContent.trim() === {args.sort_column!r})""")
    checks.check(header >= 0, f"the runs table has a column {args.sort_column!r}")
    if header < 0:
        return
    ids = 'Array.from(document.querySelectorAll("#runs tbody tr")).map(r => r.getAttribute("data-key"))'
    before, values_before = page.eval(ids), column_values(page, header)
    selector = f"#runs thead th:nth-child({header + 1})"
    page.click(selector)
    after, values = page.eval(ids), column_values(page, header)
    checks.check(after != before, "a click on the header changed the order of the rows")
    checks.check(sorted(after) == sorted(before), "the same rows are there after sorting")
    checks.check(sorted_as(values, descending=False) and not sorted_as(values_before, descending=False),
                 f"the rows are in ascending order of {args.sort_column!r} (missing values last)")
    page.click(selector)
    checks.check(sorted_as(column_values(page, header), descending=True),
                 f"a second click puts them in descending order of {args.sort_column!r}")


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("report", help="the HTML file")
    p.add_argument("--chromium", default="/usr/bin/chromium")
    p.add_argument("--runs", type=int, required=True, help="rows expected in the table of runs")
    p.add_argument("--figures", type=int, required=True, help="figures expected (each one inline <svg>)")
    p.add_argument("--tables", nargs="*", default=["runs"], help="ids of tables that must be there")
    p.add_argument("--sort-column", default="drawbar pull (N)", help="header of a numeric column of the runs table")
    p.add_argument("--screenshot", help="save a PNG of the page's top here")
    args = p.parse_args()
    if not os.path.isfile(args.report) or not os.access(args.chromium, os.X_OK):
        print(f"check_report: no file {args.report} or no chromium at {args.chromium} "
              "(WHEELSOIL_WITH_BROWSER=1 scripts/install-deps.sh installs it)", file=sys.stderr)
        return 2
    if (others := network_is_off()):
        print(f"check_report: networking is on (interfaces {others}); run it as `unshare -n python3 {sys.argv[0]} ...`",
              file=sys.stderr)
        return 2
    url = "file://" + os.path.abspath(args.report)
    checks = Checks()
    check_dom(dump_dom(args.chromium, url), args, checks)
    browser = cdp.Browser(args.chromium)
    try:
        page = Page(browser, url)
        requests, errors = page.problems()
        checks.check(not requests, "loading requested no URL but the page" + (f"; requested {requests[:5]}" if requests else ""))
        checks.check(not errors, "no console error or exception" + (f"; {errors[:5]}" if errors else ""))
        check_sorting(page, args, checks)
        _, errors = page.problems()
        checks.check(not errors, "still no console error after the clicks" + (f"; {errors[:5]}" if errors else ""))
        if args.screenshot:
            page.screenshot(args.screenshot)
            print(f"saved {args.screenshot}")
    except cdp.CdpError as e:
        checks.check(False, f"DevTools protocol: {e}")
    finally:
        browser.close()
    print(f"{checks.failed} check(s) failed" if checks.failed else "all checks passed")
    return 1 if checks.failed else 0


if __name__ == "__main__":
    sys.exit(main())
