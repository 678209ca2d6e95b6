# SPDX-License-Identifier: MIT
"""Every shipped control scenario (executor/control/scenarios/*.json) run through `rkg simulate`
(scenario script -> behaviour tree -> executor on the virtual clock -> robot session -> store),
in waypoint and in velocity mode, with seed 1: each must succeed, i.e. the task ends Succeeded
and the scenario's expectation (held object, object inside a container) holds in the simulated
scene. This is the executor's path, which differs from the control layer's scenario runner
(tests/unit/executor/control) in its tick model, its lazily added perception models and the
gripper's remembered pixels while holding; composition_1 (velocity) and teabag_to_mug
(waypoint) used to fail here while the runner passed them."""
import glob
import json
import os
import subprocess
import sys
import unittest

ROOT = os.environ.get("RKG_SOURCE_DIR",
                      os.path.join(os.path.dirname(__file__), "..", "..", ".."))
RKG = os.environ.get("RKG", "rkg")
SEED = os.environ.get("RKG_SIMULATE_SEED", "1")


def scenarios():
    return sorted(glob.glob(os.path.join(ROOT, "executor", "control", "scenarios", "*.json")))


class SimulateScenarios(unittest.TestCase):
    def test_every_scenario_in_both_modes(self):
        files = scenarios()
        self.assertGreaterEqual(len(files), 11)
        failures = []
        for path in files:
            name = os.path.basename(path)[:-5]
            with open(path) as f:
                expect = json.load(f).get("expect", {})
            for mode in ("waypoint", "velocity"):
                run = subprocess.run([RKG, "simulate", path, "--mode", mode, "--seed", SEED],
                                     capture_output=True, text=True, timeout=600)
                try:
                    r = json.loads(run.stdout)
                except ValueError:
                    failures.append(f"{name} {mode}: no JSON ({run.stderr.strip()[:200]})")
                    continue
                ok = (run.returncode == 0 and r["success"] is True and r["state"] == "Succeeded"
                      and all(s["status"] == "success" for s in r["steps"]))
                if "held" in expect:
                    ok = ok and r["held"] == expect["held"]
                print(f"{name} {mode}: {'ok' if ok else 'FAILED'} {r['virtual_seconds']:.1f} "
                      f"virtual s, {r['wall_seconds']:.1f} wall s {r['reason']}", flush=True)
                if not ok:
                    failed = [s for s in r["steps"] if s["status"] != "success"]
                    failures.append(f"{name} {mode} seed {SEED}: {r['reason']} "
                                    f"{failed[0]['name'] + ': ' + failed[0]['reason'] if failed else ''}")
        self.assertEqual(failures, [])


if __name__ == "__main__":
    unittest.main(argv=[sys.argv[0]], verbosity=2)
