# SPDX-License-Identifier: MIT
"""The web console in headless Chromium, against a real rkgd on a loopback port.

Checks: every console reply has the same-origin CSP and every asset is rkgd's own; each page
loads with no error in the browser's console; a query typed into YASGUI's editor fills the
result table; a task submitted from the tasks page (with the token typed into the header) is
shown in its live view with every node of its tree, each going Running -> Success; the
replay and the event graph read its history; a context-only task shows the specification's
explanation and is cancelled from the list; the knowledge base page draws an experience's
tree. Screenshots go to $RKG_ARTIFACTS_DIR (exit 77 when Chromium or Selenium is missing).
"""
import gzip
import json
import os
import re
import shutil
import sys
import tempfile
import time
import unittest

from rkgd_harness import Rkgd

try:
    from selenium import webdriver
    from selenium.webdriver.chrome.options import Options
    from selenium.webdriver.chrome.service import Service
    from selenium.webdriver.common.by import By
    from selenium.webdriver.common.keys import Keys
    from selenium.common.exceptions import StaleElementReferenceException
    from selenium.webdriver.support.ui import WebDriverWait
except ImportError:
    webdriver = None

CHROMEDRIVER = shutil.which("chromedriver") or "/usr/bin/chromedriver"
CHROMIUM = shutil.which("chromium") or "/usr/bin/chromium"
ARTIFACTS = os.environ.get("RKG_ARTIFACTS_DIR", os.path.join(tempfile.gettempdir(), "rkg-console"))
TOKEN = "console-test-token"
CSP = ("default-src 'self'; script-src 'self'; style-src 'self' 'unsafe-inline'; "
       "img-src 'self' data: blob:; font-src 'self' data:; connect-src 'self'; object-src 'none'; "
       "base-uri 'none'; form-action 'self'; frame-ancestors 'none'")
TREE_NODES = ["root", "first", "second", "third"]
ONTOLOGY_TASKS = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "..", "ontology", "tasks")

# Records every node's data-status as it changes (installed before the task starts).
OBSERVER = """
window.rkgSeen = {};
const note = (el) => {
  const n = el.getAttribute('data-node'), s = el.getAttribute('data-status');
  const seen = (window.rkgSeen[n] = window.rkgSeen[n] || []);
  if (seen[seen.length - 1] !== s) seen.push(s);
};
document.querySelectorAll('#tree [data-node]').forEach(note);
new MutationObserver((ms) => ms.forEach((m) => note(m.target)))
  .observe(document.getElementById('tree'), {subtree: true, attributes: true, attributeFilter: ['data-status']});
"""


def wait(driver, predicate, timeout=60, what="condition"):
    try:
        # The task list is redrawn every 2 s: an element found may be gone when it is read.
        return WebDriverWait(driver, timeout, poll_frequency=0.05,
                             ignored_exceptions=[StaleElementReferenceException]).until(lambda d: predicate(d))
    except Exception as e:  # TimeoutException: say what was awaited
        raise AssertionError(f"timed out after {timeout} s waiting for {what}") from e


@unittest.skipIf(webdriver is None, "python3-selenium is missing")
class ConsoleTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        os.makedirs(ARTIFACTS, exist_ok=True)
        cls.dir = tempfile.mkdtemp(prefix="rkg_console_")
        token_file = os.path.join(cls.dir, "tokens")
        with open(token_file, "w") as f:
            f.write(TOKEN + "\n")
        cls.server = Rkgd("--token-file", token_file, workdir=cls.dir)
        if cls.server.request("GET", "/").status == 404:
            cls.server.close()
            raise unittest.SkipTest("rkgd was built without the console (RKG_WITH_CONSOLE=OFF)")
        options = Options()
        options.binary_location = CHROMIUM
        for arg in ("--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage",
                    "--window-size=1400,1000", "--no-first-run", "--disable-extensions",
                    "--disable-background-networking", "--disable-component-update",
                    "--disable-sync", "--metrics-recording-only", "--no-default-browser-check",
                    f"--user-data-dir={os.path.join(cls.dir, 'chromium')}"):
            options.add_argument(arg)
        options.set_capability("goog:loggingPrefs", {"browser": "ALL"})
        cls.driver = webdriver.Chrome(service=Service(CHROMEDRIVER), options=options)
        cls.driver.set_page_load_timeout(60)

    @classmethod
    def tearDownClass(cls):
        cls.driver.quit()
        log = cls.server.log_text()
        alive = cls.server.proc is not None and cls.server.proc.poll() is None
        cls.server.close()
        shutil.rmtree(cls.dir, ignore_errors=True)
        if not alive:
            raise AssertionError("rkgd died during the test:\n" + log)

    # ------------------------------------------------------------------ helpers

    def open(self, path):
        self.driver.get(self.server.url(path))

    def browser_errors(self):
        """The SEVERE entries of the browser's console since the last call (CSP violations,
        failed requests and uncaught exceptions all land there)."""
        return [e["message"] for e in self.driver.get_log("browser") if e["level"] == "SEVERE"]

    def assertNoBrowserErrors(self, page):
        errors = self.browser_errors()
        self.assertEqual(errors, [], f"{page}: the browser's console has errors")

    def screenshot(self, name):
        path = os.path.join(ARTIFACTS, name)
        self.driver.save_screenshot(path)
        print(f"screenshot: {path}")

    def post_task(self, body):
        r = self.server.request("POST", "/tasks", json.dumps(body),
                                {"Content-Type": "application/json", "Authorization": f"Bearer {TOKEN}"})
        self.assertEqual(r.status, 201, r.text)
        return json.loads(r.text)

    def type_token(self):
        box = self.driver.find_element(By.ID, "token")
        box.clear()
        box.send_keys(TOKEN)

    # ------------------------------------------------------------------ tests

    def test_1_replies_are_same_origin_with_csp(self):
        assets = set()
        for path in ("/", "/ui/tasks", "/ui/tasks/anything", "/ui/kb"):
            r = self.server.request("GET", path, headers={"Accept-Encoding": "gzip"})
            self.assertEqual(r.status, 200, path)
            self.assertEqual(r.header("Content-Security-Policy"), CSP, path)
            self.assertEqual(r.header("Content-Encoding"), "gzip", path)
            html = gzip.decompress(r.body).decode()
            refs = re.findall(r'(?:src|href)="([^"]*)"', html)
            self.assertTrue(refs, path)
            for ref in refs:
                self.assertTrue(ref.startswith("/") and not ref.startswith("//") or ref.startswith("data:"),
                                f"{path} loads {ref} from another origin")
                if ref.startswith("/ui/assets/"):
                    assets.add(ref)
        total = 0
        for ref in sorted(assets):
            gz = self.server.request("GET", ref, headers={"Accept-Encoding": "gzip, deflate"})
            self.assertEqual(gz.status, 200, ref)
            self.assertEqual(gz.header("Content-Security-Policy"), CSP, ref)
            plain = self.server.request("GET", ref)  # no Accept-Encoding: rkgd inflates it
            self.assertIsNone(plain.header("Content-Encoding"), ref)
            self.assertEqual(gzip.decompress(gz.body), plain.body, ref)
            if ref.endswith(".css"):  # nothing imported or fetched from elsewhere
                self.assertNotRegex(plain.text, r"@import|url\(\s*[\"']?(?:https?:)?//", ref)
            same = self.server.request("GET", ref, headers={"If-None-Match": gz.header("ETag")})
            self.assertEqual(same.status, 304, ref)
            total += len(gz.body)
        print(f"page weight: {len(assets)} assets, {total} bytes gzipped")
        missing = self.server.request("GET", "/ui/assets/nothing.js")
        self.assertEqual(missing.status, 404)
        self.assertEqual(missing.header("Content-Security-Policy"), CSP)

    def test_2_query_page(self):
        r = self.server.update(
            'INSERT DATA { <urn:rkg:console:a> <urn:rkg:console:weight> 3 . '
            '<urn:rkg:console:b> <urn:rkg:console:weight> 5 . <urn:rkg:console:c> <urn:rkg:console:weight> 8 }',
            headers={"Authorization": f"Bearer {TOKEN}"})
        self.assertIn(r.status, (200, 204), r.text)
        t0 = time.monotonic()
        self.open("/")
        wait(self.driver, lambda d: d.find_elements(By.CSS_SELECTOR, ".CodeMirror"), what="the editor")
        paint = self.driver.execute_script(
            "const p = performance.getEntriesByName('first-contentful-paint')[0];"
            "const n = performance.getEntriesByType('navigation')[0];"
            "return {fcp: p ? p.startTime : null, load: n ? n.loadEventEnd : null};")
        print(f"query page: first contentful paint {paint['fcp']} ms, load {paint['load']} ms, "
              f"editor after {1000 * (time.monotonic() - t0):.0f} ms (loopback)")
        tabs = [t.text for t in self.driver.find_elements(By.CSS_SELECTOR, ".tabsList .tab")]
        self.assertTrue(any("Latest node statuses" in t for t in tabs), tabs)
        self.assertNoBrowserErrors("/")
        # Type a query into the editor (CodeMirror reads keys from its hidden textarea).
        self.driver.find_element(By.CSS_SELECTOR, ".CodeMirror").click()
        area = self.driver.find_element(By.CSS_SELECTOR, ".CodeMirror textarea")
        area.send_keys(Keys.CONTROL, "a")
        area.send_keys(Keys.DELETE)
        area.send_keys("SELECT ?thing ?weight WHERE { ?thing <urn:rkg:console:weight> ?weight } ORDER BY ?weight")
        self.driver.find_element(By.CSS_SELECTOR, ".yasqe_queryButton").click()
        rows = wait(self.driver, lambda d: [r.text for r in d.find_elements(By.CSS_SELECTOR, ".yasr_results table tbody tr")
                                            if "urn:rkg:console" in r.text] or None,
                    what="result rows in the table")
        self.assertEqual(len(rows), 3, rows)
        self.assertIn("urn:rkg:console:a", rows[0])
        self.screenshot("query.png")
        # The chart plugin draws the numeric column.
        chart = self.driver.find_elements(By.CSS_SELECTOR, ".select_chart")
        self.assertTrue(chart, "no chart plugin button")
        chart[0].click()
        bars = wait(self.driver, lambda d: d.find_elements(By.CSS_SELECTOR, ".chart svg rect.bar"), what="chart bars")
        self.assertEqual(len(bars), 3)
        self.screenshot("query_chart.png")
        self.assertNoBrowserErrors("/ (after the query)")

    def test_3_task_view(self):
        # A blocker holds the executor so that the task under test is still queued when its view
        # opens: the view then sees every transition.
        blocker = self.post_task({"id": "blocker", "tree": {"type": "Sleep", "name": "hold", "params": {"sleepMs": 60000}}})
        self.open("/ui/tasks")
        wait(self.driver, lambda d: d.find_elements(By.CSS_SELECTOR, "#tasks tr[data-task='blocker']"), what="the task list")
        self.type_token()
        task = {"id": "console_t1", "tickRate": 20, "tree": {"type": "Sequence", "name": "root", "children": [
            {"type": "Sleep", "name": n, "params": {"sleepMs": 1200}} for n in TREE_NODES[1:]]}}
        box = self.driver.find_element(By.ID, "task-json")
        self.driver.execute_script("arguments[0].value = arguments[1];", box, json.dumps(task, indent=2))
        self.driver.find_element(By.ID, "submit-json").click()
        link = wait(self.driver, lambda d: d.find_elements(By.ID, "submitted-link"), what="the submission's reply")[0]
        self.assertEqual(link.text, "console_t1")
        wait(self.driver, lambda d: d.find_elements(By.CSS_SELECTOR, "#tasks tr[data-task='console_t1']"), what="the new task in the list")
        self.screenshot("tasks.png")
        self.assertNoBrowserErrors("/ui/tasks")

        link.click()
        wait(self.driver, lambda d: len(d.find_elements(By.CSS_SELECTOR, "#tree [data-node]")) == len(TREE_NODES),
             what="every node of the tree")
        self.driver.execute_script(OBSERVER)
        names = sorted(e.get_attribute("data-node") for e in self.driver.find_elements(By.CSS_SELECTOR, "#tree [data-node]"))
        self.assertEqual(names, sorted(TREE_NODES))
        r = self.server.request("POST", "/tasks/blocker/cancel", headers={"Authorization": f"Bearer {TOKEN}"})
        self.assertEqual(r.status, 200, r.text)
        wait(self.driver, lambda d: d.find_element(By.ID, "state").text == "Succeeded", timeout=60, what="Succeeded")
        wait(self.driver, lambda d: all(e.get_attribute("data-status") == "Success"
                                        for e in d.find_elements(By.CSS_SELECTOR, "#tree [data-node]")),
             what="every node Success")
        seen = self.driver.execute_script("return window.rkgSeen;")
        print(f"task view: {self.driver.execute_script('return window.rkgStats;')}, statuses seen {seen}")
        for name in TREE_NODES:
            statuses = seen.get(name, [])
            self.assertIn("Running", statuses, f"{name}: {statuses}")
            self.assertEqual(statuses[-1], "Success", f"{name}: {statuses}")
            self.assertLess(statuses.index("Running"), len(statuses) - 1, f"{name}: {statuses}")
        # Fig. 3: the event graph of the last ticks.
        wait(self.driver, lambda d: d.find_elements(By.CSS_SELECTOR, "#events svg [data-node]"), what="the event graph")
        self.assertTrue(self.driver.find_elements(By.CSS_SELECTOR, "#events svg path[data-edge='sub']"))
        # By default it shows the first hand-over between the sequence's children: a nextEvent.
        wait(self.driver, lambda d: d.find_elements(By.CSS_SELECTOR, "#events svg path[data-edge='next']"), what="a nextEvent")
        self.screenshot("task.png")
        self.driver.execute_script("document.getElementById('events').scrollIntoView();")
        self.screenshot("task_events.png")
        # Replay tick 1 from the store: the first leaf was running then, the last idle.
        self.driver.execute_script(
            "const s = document.getElementById('scrub'); s.value = 1; s.dispatchEvent(new Event('input'));")
        status = lambda n: self.driver.find_element(By.CSS_SELECTOR, f"#tree [data-node='{n}']").get_attribute("data-status")
        wait(self.driver, lambda d: status("first") == "Running" and status("third") == "Idle", what="the replay of tick 1")
        self.screenshot("task_replay.png")
        self.driver.find_element(By.ID, "from").clear()
        self.driver.find_element(By.ID, "from").send_keys("0")
        self.driver.find_element(By.ID, "to").clear()
        self.driver.find_element(By.ID, "to").send_keys("3")
        self.driver.find_element(By.ID, "draw-events").click()
        wait(self.driver, lambda d: d.find_elements(By.CSS_SELECTOR, "#events svg path[data-edge='next']")
             or d.find_elements(By.CSS_SELECTOR, "#events svg [data-node]"), what="the event graph of ticks 0..3")
        self.assertNoBrowserErrors("/ui/tasks/console_t1")
        self.assertEqual(blocker["id"], "blocker")

    def test_4_context_and_knowledge_base(self):
        self.open("/ui/tasks")
        self.type_token()
        self.driver.find_element(By.ID, "task-context").send_keys("move the lemon to the bowl")
        self.driver.find_element(By.ID, "submit-context").click()
        experience = wait(self.driver, lambda d: d.find_elements(By.ID, "spec-experience"), timeout=300,
                          what="the specification")[0]
        self.assertRegex(experience.text, r"\w")
        self.assertTrue(self.driver.find_elements(By.CSS_SELECTOR, "#spec-concepts li"))
        self.screenshot("tasks_context.png")
        task_id = self.driver.find_element(By.ID, "submitted-link").text
        row = f"#tasks tr[data-task='{task_id}']"
        wait(self.driver, lambda d: d.find_elements(By.CSS_SELECTOR, f"{row} button"), what="its cancel button")
        # Found and clicked in one script: the list may be redrawn between two WebDriver calls.
        self.driver.execute_script("document.querySelector(arguments[0]).click();", f"{row} button")
        wait(self.driver, lambda d: d.find_element(By.CSS_SELECTOR, f"{row} td.state").text == "Cancelled"
             or d.find_element(By.CSS_SELECTOR, f"{row} td.state").text in ("Failed", "Succeeded"),
             timeout=60, what="the cancelled task")
        self.assertEqual(self.driver.find_element(By.CSS_SELECTOR, f"{row} td.state").text, "Cancelled")
        self.assertNoBrowserErrors("/ui/tasks (context)")

        self.open("/ui/kb")
        # ontology/kb's experiences (the tasks that succeeded above are experiences too, without objects)
        items = wait(self.driver, lambda d: d.find_elements(By.CSS_SELECTOR, "#experiences li[data-experience^='exp_']"),
                     what="the experiences")
        items[0].click()
        wait(self.driver, lambda d: d.find_elements(By.CSS_SELECTOR, "#kb-tree [data-node]"), what="an experience's tree")
        self.screenshot("kb.png")
        wait(self.driver, lambda d: d.find_elements(By.CSS_SELECTOR, "#kb-objects tr td"), what="its objects")
        self.assertNoBrowserErrors("/ui/kb")

    def test_6_camera(self):
        # A robot task (the simulated Gen3): its view streams the camera with the servo overlay.
        # A blocker holds the executor until the view is open, so that it sees the servo's
        # exploratory motions (the Broyden Jacobian's first columns) from their start.
        self.post_task({"id": "camera_blocker", "tree": {"type": "Sleep", "name": "hold", "params": {"sleepMs": 60000}}})
        with open(os.path.join(ONTOLOGY_TASKS, "grasp_marker_pen.json")) as f:
            task = json.load(f)
        task["id"] = "console_pen"
        self.post_task(task)
        self.open("/ui/tasks/console_pen")
        wait(self.driver, lambda d: d.find_elements(By.CSS_SELECTOR, "#tree [data-node]"), what="the tree")
        # Every caption the panel shows, recorded in the page as it changes.
        self.driver.execute_script("""
          window.rkgCaptions = [];
          const seen = () => { const c = document.getElementById('camera-caption');
            if (c && c.textContent !== window.rkgCaptions[window.rkgCaptions.length - 1]) window.rkgCaptions.push(c.textContent); };
          new MutationObserver(seen).observe(document.body, {subtree: true, childList: true, characterData: true});""")
        r = self.server.request("POST", "/tasks/camera_blocker/cancel", headers={"Authorization": f"Bearer {TOKEN}"})
        self.assertEqual(r.status, 200, r.text)
        wait(self.driver, lambda d: d.find_elements(By.ID, "camera-panel"), what="the camera panel")
        caption = lambda: self.driver.find_element(By.ID, "camera-caption").text
        wait(self.driver, lambda d: re.match(r"frame ([2-9]|\d\d)", caption()), timeout=90, what=f"camera frames")
        wait(self.driver, lambda d: d.find_elements(By.CSS_SELECTOR, "#error-legend span"), timeout=90,
             what="a constraint's error in the plot")
        # While the controller explores, the shown error is the frame's, not 0 (it was 0.0
        # until the controller reported its error during exploration too).
        explore = lambda: [c for c in self.driver.execute_script("return window.rkgCaptions;") if "(explore)" in c]
        wait(self.driver, lambda d: any(re.search(r"\|e\| = \d+\.\d px", c) for c in explore()), timeout=90,
             what="an error norm shown while exploring")
        shown = [float(m.group(1)) for c in explore() for m in [re.search(r"\|e\| = (\d+\.\d) px", c)] if m]
        print(f"camera while exploring: {len(explore())} captions, |e| shown {shown[:8]}")
        self.assertTrue(shown and all(v > 0 for v in shown), explore())
        self.driver.execute_script("document.getElementById('camera-panel').scrollIntoView();")
        self.screenshot("task_camera.png")
        print(f"camera: {caption()}")
        self.assertNoBrowserErrors("/ui/tasks/console_pen")
        r = self.server.request("POST", "/tasks/console_pen/cancel", headers={"Authorization": f"Bearer {TOKEN}"})
        self.assertIn(r.status, (200, 409), r.text)  # 409: it ended already

    def test_4b_statuses_route(self):
        # The live view's store read (GET /ui/api/statuses) over console_t1's history (test 3).
        graph = "https://w3id.org/rkg/graph/history/console_t1"
        def statuses(**params):
            from urllib.parse import urlencode
            r = self.server.request("GET", "/ui/api/statuses?" + urlencode({"graph": graph, **params}))
            return r.status, json.loads(r.text)
        status, all_ = statuses(after=-1)
        self.assertEqual(status, 200, all_)
        self.assertFalse(all_["more"])
        latest = {s["node"].rsplit("_", 1)[-1] if s["node"].endswith(tuple(TREE_NODES)) else s["node"]: s
                  for s in all_["statuses"]}
        self.assertEqual(sorted(latest), sorted(TREE_NODES), all_)
        self.assertTrue(all(s["status"] == "Success" for s in all_["statuses"]), all_)
        last = all_["upTo"]
        self.assertEqual(max(s["tick"] for s in all_["statuses"]), last)
        # Incremental: nothing after the last tick; a cut reply says where to go on from.
        status, none = statuses(after=last)
        self.assertEqual((status, none["statuses"], none["upTo"], none["more"]), (200, [], last, False))
        status, cut = statuses(after=-1, limit=1)
        self.assertTrue(cut["more"], cut)
        self.assertLess(cut["upTo"], last)
        status, again = statuses(after=cut["upTo"])
        self.assertEqual(again["upTo"], last)
        # At tick 1 (to=1) the first leaf ran, the third had not started.
        status, early = statuses(after=-1, to=1)
        names = {s["node"].rsplit("_", 1)[-1]: s["status"] for s in early["statuses"]}
        self.assertEqual(names.get("first"), "Running", early)
        self.assertNotIn("third", names, early)
        # Limits and bad parameters are 400s naming the parameter.
        status, bad = statuses(after="x")
        self.assertEqual(status, 400)
        self.assertIn("after", bad["error"])
        status, bad = statuses(after=-1, limit=10**9)
        self.assertEqual(status, 400)
        self.assertIn("limit", bad["error"])
        status, unknown = statuses(graph="urn:nothing", after=-1)
        self.assertEqual((status, unknown["statuses"]), (200, []))

    def test_5_writes_need_the_token(self):
        r = self.server.request("POST", "/tasks", json.dumps({"tree": {"type": "AlwaysSuccess", "name": "x"}}),
                                {"Content-Type": "application/json"})
        self.assertIn(r.status, (401, 403), r.text)


if __name__ == "__main__":
    if webdriver is None or not os.path.exists(CHROMEDRIVER) or not os.path.exists(CHROMIUM):
        print("SKIP: the console test needs chromium, chromium-driver and python3-selenium", file=sys.stderr)
        sys.exit(77)
    unittest.main(verbosity=2)
