# SPDX-License-Identifier: MIT
"""Issue 17 point 3, the history lifecycle through rkgd and rkg: online backups (POST
/admin/backup and `rkg backup`) taken while a writer commits, restored and compared with the
source as of the backup; the retention policy (POST /admin/prune, `rkg prune`) dropping raw
tick history and nothing else."""
import json
import os
import subprocess
import threading
import time
import unittest
import urllib.parse

from rkgd_harness import Rkgd, RkgdTest

WG = "http://example.org/backup/writes"
STATIC = "http://example.org/backup/static"
GRAPHS = "https://w3id.org/rkg/graph/"


def rkg(*args, check=True):
    r = subprocess.run([os.environ["RKG"], *args], capture_output=True, text=True, timeout=120)
    if check and r.returncode != 0:
        raise AssertionError(f"rkg {' '.join(args)}: {r.returncode}\n{r.stderr}")
    return r


def dump_lines(db):
    return {l for l in rkg("dump", "--db", db).stdout.splitlines() if l.strip()}


def write_number(line):
    """n of a writer triple <http://example.org/w/n> ... in the writer graph, else None."""
    if f"<{WG}>" not in line:
        return None
    return int(line.split(">", 1)[0].rsplit("/", 1)[1])


class Backup(RkgdTest):
    flags = ("--no-robot", "--no-kb")

    def test_backups_under_a_writer_restore_the_store_as_of_the_backup(self):
        s = self.server
        static = "\n".join(f"<http://example.org/s/{i}> <http://example.org/p> \"v{i}\" ." for i in range(300))
        self.assertIn(s.request("PUT", "/data?graph=" + urllib.parse.quote(STATIC, safe=""), static,
                                {"Content-Type": "application/n-triples"}).status, (201, 204))
        acked, stop, failures = [], threading.Event(), []

        def writer():
            n = 0
            while not stop.is_set():
                triples = " ".join(f"<http://example.org/w/{n}> <http://example.org/p{j}> {j} ." for j in range(12))
                r = s.update(f"INSERT DATA {{ GRAPH <{WG}> {{ {triples} }} }}")
                if r.status != 200:
                    failures.append(r.text)
                    return
                acked.append(n)
                n += 1

        t = threading.Thread(target=writer)
        t.start()
        try:
            while len(acked) < 50:
                time.sleep(0.05)
            before_http = len(acked)
            r = s.request("POST", "/admin/backup?name=http.db")
            after_http = len(acked)
            self.assertStatus(r, 200)
            http_backup = json.loads(r.text)
            self.assertTrue(http_backup["file"].endswith("/backups/http.db"), r.text)
            self.assertGreater(http_backup["bytes"], 0)
            self.assertError(s.request("POST", "/admin/backup?name=http.db"), 409)
            self.assertError(s.request("POST", "/admin/backup?name=../x.db"), 400)
            time.sleep(0.3)
            before_cli = len(acked)
            cli_file = os.path.join(s.dir, "cli.db")
            out = rkg("backup", "--db", s.db, "--out", cli_file).stdout
            after_cli = len(acked)
            self.assertEqual(json.loads(out)["file"], cli_file)
            self.assertNotEqual(rkg("backup", "--db", s.db, "--out", cli_file, check=False).returncode, 0)
            time.sleep(0.3)
        finally:
            stop.set()
            t.join()
        self.assertEqual(failures, [])
        self.server.stop()
        source = dump_lines(s.db)
        for file, lo, hi in ((http_backup["file"], before_http, after_http), (cli_file, before_cli, after_cli)):
            self.assertFalse(os.path.exists(file + "-wal") and os.path.getsize(file + "-wal") > 0)
            copy = dump_lines(file)
            numbers = sorted({write_number(l) for l in copy if write_number(l) is not None})
            k = len(numbers)
            # A prefix of the acknowledged writes, each whole: what was committed at the backup.
            self.assertEqual(numbers, list(range(k)), file)
            self.assertGreaterEqual(k, lo, file)
            self.assertLessEqual(k, hi + 1, file)  # the write in flight may have committed
            # The copy is the source without what was written after it.
            expected = {l for l in source if write_number(l) is None or write_number(l) < k}
            self.assertEqual(copy, expected, file)
            self.assertEqual(rkg("stats", "--db", file, "--check").returncode, 0)
        self.assertGreater(len(acked), after_cli)
        # Restored: rkgd serves the backup file and takes writes.
        restored = Rkgd("--no-robot", "--no-kb", db=http_backup["file"], workdir=s.dir)
        try:
            q = f"SELECT (COUNT(*) AS ?n) WHERE {{ GRAPH <{WG}> {{ ?s ?p ?o }} }}"
            r = restored.query(q, "text/csv")
            self.assertStatus(r, 200)
            n_copy = len({write_number(l) for l in dump_lines(http_backup["file"])} - {None})
            self.assertEqual(int(r.text.split()[-1]), 12 * n_copy)
            self.assertEqual(restored.update(f"INSERT DATA {{ GRAPH <{WG}> {{ <http://example.org/w/x> <http://example.org/p> 1 }} }}").status, 200)
        finally:
            restored.stop()
        self.server.start()  # the source store still opens and serves (tearDown checks it)


class Retention(RkgdTest):
    flags = ("--no-robot", "--no-kb")

    def run_task(self, tid):
        leaves = [{"type": "Sleep", "name": f"n{i}", "params": {"sleepMs": 20}} for i in range(4)]
        task = {"id": tid, "actor": "robot_1", "place": "table", "tickRate": 200,
                "tree": {"type": "Sequence", "name": "root", "children": leaves}}
        r = self.server.request("POST", "/tasks", json.dumps(task), {"Content-Type": "application/json"})
        self.assertStatus(r, 201)
        deadline = time.time() + 60
        while time.time() < deadline:
            state = json.loads(self.server.request("GET", f"/tasks/{tid}").text)["state"]
            if state not in ("Queued", "Executing"):
                self.assertEqual(state, "Succeeded")
                return
            time.sleep(0.1)
        self.fail(f"task {tid} did not end")

    def has(self, graph):
        r = self.server.query(f"ASK {{ GRAPH <{graph}> {{ ?s ?p ?o }} }}", "application/sparql-results+json")
        self.assertStatus(r, 200)
        return json.loads(r.text)["boolean"]

    def test_prune_drops_raw_history_only(self):
        for tid in ("r1", "r2", "r3"):
            self.run_task(tid)
            time.sleep(1.1)  # submission times a second apart (dateTime ordering)
        for tid in ("r1", "r2", "r3"):
            self.assertTrue(self.has(GRAPHS + "history/" + tid))
        # A dry run lists, deletes nothing; a bad policy is a 400.
        r = self.server.request("POST", "/admin/prune?retention=tasks:1&dry-run=true")
        self.assertStatus(r, 200)
        self.assertEqual(sorted(json.loads(r.text)["graphs"]), [GRAPHS + "history/r1", GRAPHS + "history/r2"])
        self.assertTrue(self.has(GRAPHS + "history/r1"))
        self.assertError(self.server.request("POST", "/admin/prune?retention=weeks:2"), 400)
        r = self.server.request("POST", "/admin/prune?retention=tasks:1")
        self.assertStatus(r, 200)
        report = json.loads(r.text)
        self.assertEqual(len(report["graphs"]), 2)
        self.assertGreater(report["quads"], 0)
        self.assertFalse(self.has(GRAPHS + "history/r1"))
        self.assertFalse(self.has(GRAPHS + "history/r2"))
        self.assertTrue(self.has(GRAPHS + "history/r3"))
        for tid in ("r1", "r2", "r3"):  # the task graphs and the abstracted experience stay
            self.assertTrue(self.has(GRAPHS + "task/" + tid))
            self.assertTrue(self.has(GRAPHS + "kb/" + tid))
        self.assertStatus(self.server.request("GET", "/tasks/r1"), 200)
        # rkg prune on the stopped server's store: days:0 drops the last history too.
        self.server.stop()
        dry = json.loads(rkg("prune", "--db", self.server.db, "--retention", "days:0", "--dry-run").stdout)
        self.assertEqual(dry["graphs"], [GRAPHS + "history/r3"])
        done = json.loads(rkg("prune", "--db", self.server.db, "--retention", "days:0").stdout)
        self.assertEqual(done["graphs"], [GRAPHS + "history/r3"])
        self.assertEqual(json.loads(rkg("prune", "--db", self.server.db, "--retention", "days:0").stdout)["graphs"], [])
        self.assertNotEqual(rkg("prune", "--db", self.server.db, "--retention", "ever", check=False).returncode, 0)
        self.assertEqual(rkg("stats", "--db", self.server.db, "--check").returncode, 0)
        self.server.start()
        self.assertFalse(self.has(GRAPHS + "history/r3"))
        self.assertTrue(self.has(GRAPHS + "kb/r3"))


if __name__ == "__main__":
    unittest.main()
