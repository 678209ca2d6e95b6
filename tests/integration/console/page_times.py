# SPDX-License-Identifier: MIT
"""Page weight and time to first render of each console page on loopback (a measurement):

    RKGD=build/server/rkgd PYTHONPATH=tests/integration/http /usr/bin/python3 \\
        tests/integration/console/page_times.py [RUNS]

For every page: the bytes on the wire (gzipped, from the browser's resource timing), the first
contentful paint and the load event, as medians of RUNS cold loads (default 5; the browser's
cache is off) in headless Chromium.
"""
import json
import os
import shutil
import statistics
import sys
import tempfile

from rkgd_harness import Rkgd
from selenium import webdriver
from selenium.webdriver.chrome.options import Options
from selenium.webdriver.chrome.service import Service
from selenium.webdriver.support.ui import WebDriverWait

runs = int(sys.argv[1]) if len(sys.argv) > 1 else 5
work = tempfile.mkdtemp(prefix="rkg_console_times_")
server = Rkgd("--no-robot", workdir=work)
r = server.request("POST", "/tasks", json.dumps({"id": "t", "tree": {"type": "AlwaysSuccess", "name": "done"}}),
                   {"Content-Type": "application/json"})
assert r.status == 201, r.text
options = Options()
options.binary_location = shutil.which("chromium") or "/usr/bin/chromium"
for arg in ("--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage",
            "--window-size=1400,1000", f"--user-data-dir={os.path.join(work, 'chromium')}"):
    options.add_argument(arg)
driver = webdriver.Chrome(service=Service(shutil.which("chromedriver") or "/usr/bin/chromedriver"), options=options)
driver.execute_cdp_cmd("Network.enable", {})
driver.execute_cdp_cmd("Network.setCacheDisabled", {"cacheDisabled": True})
PROBE = """
const n = performance.getEntriesByType('navigation')[0];
const p = performance.getEntriesByName('first-contentful-paint')[0];
const bytes = [n, ...performance.getEntriesByType('resource')].reduce((s, e) => s + (e.transferSize || 0), 0);
return {fcp: p ? p.startTime : null, load: n.loadEventEnd, bytes};
"""
try:
    print(f"{'page':<16} {'bytes':>8} {'FCP ms':>8} {'load ms':>8}  (medians of {runs} cold loads)")
    for page in ("/", "/ui/tasks", "/ui/tasks/t", "/ui/kb"):
        samples = []
        for _ in range(runs):
            driver.get(server.url(page))
            WebDriverWait(driver, 60).until(lambda d: d.execute_script(
                "return performance.getEntriesByType('navigation')[0].loadEventEnd > 0 && "
                "performance.getEntriesByName('first-contentful-paint').length > 0"))
            samples.append(driver.execute_script(PROBE))
        print(f"{page:<16} {int(statistics.median(s['bytes'] for s in samples)):>8} "
              f"{statistics.median(s['fcp'] for s in samples):>8.0f} {statistics.median(s['load'] for s in samples):>8.0f}")
finally:
    driver.quit()
    server.close()
    shutil.rmtree(work, ignore_errors=True)
