# SPDX-License-Identifier: MIT
"""The safety layer through a real rkgd (issue 14 point 5), on the simulator RKG_ROBOT_SIM names
(kinematic by default; CMake runs it on mujoco too when MuJoCo is built): GET
/robot, the emergency stop (POST /robot/stop: joint speeds under 1e-3 rad/s within 100 ms of
simulated time, the running task Failed with "emergency stop", "estop": true, new tasks refused
until POST /robot/reset), the command watchdog (a test hook stalls the control loop while the
world runs on: the arm stops within the watchdog period) and a driver fault (a simulated
disconnect fails the node and stops the arm; rkgd lives on). Writes need the token."""
import json
import os
import time
import unittest

from rkgd_harness import Rkgd

ROOT = os.environ.get("RKG_SOURCE_DIR",
                      os.path.join(os.path.dirname(__file__), "..", "..", ".."))
TOKEN = "robot-safety-test-token"
SIM = os.environ.get("RKG_ROBOT_SIM", "kinematic")
# MuJoCo renders every camera frame (tens of ms a frame on a loaded machine): real time, and
# longer waits for the tasks.
SPEED = "2" if SIM == "kinematic" else "1"
SLOW = 1 if SIM == "kinematic" else 4
WATCHDOG = 0.25  # s, SafetyLimits::watchdog


class RobotSafety(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.dir = None
        import tempfile
        cls.dir = tempfile.mkdtemp(prefix="rkgd_robot_")
        token_file = os.path.join(cls.dir, "tokens")
        with open(token_file, "w") as f:
            f.write(TOKEN + "\n")
        # Real time x2: slow enough to catch the arm moving, fast enough for a short test.
        cls.server = Rkgd("--sim-speed", SPEED, "--robot-test-hooks", "--token-file", token_file,
                          "--sim", SIM, workdir=cls.dir)

    @classmethod
    def tearDownClass(cls):
        alive = cls.server.proc is not None and cls.server.proc.poll() is None
        log = cls.server.log_text()
        cls.server.close()
        import shutil
        shutil.rmtree(cls.dir, ignore_errors=True)
        assert alive, "rkgd died during the tests:\n" + log

    def post(self, path, body=b"", token=True, content_type="application/json"):
        headers = {"Content-Type": content_type}
        if token:
            headers["Authorization"] = "Bearer " + TOKEN
        return self.server.request("POST", path, body, headers)

    def robot(self):
        r = self.server.request("GET", "/robot")
        self.assertEqual(r.status, 200, r.text)
        return json.loads(r.text)

    def task(self, task_id):
        return json.loads(self.server.request("GET", f"/tasks/{task_id}").text)

    def submit_pen_grasp(self):
        with open(os.path.join(ROOT, "ontology", "tasks", "grasp_marker_pen.json")) as f:
            doc = json.load(f)
        doc.pop("id", None)
        r = self.post("/tasks", json.dumps(doc).encode())
        self.assertEqual(r.status, 201, r.text)
        return json.loads(r.text)["id"]

    def wait_moving(self, task_id, timeout=60):
        deadline = time.time() + timeout * SLOW
        while time.time() < deadline:
            s = self.robot()
            if s["state"] == "moving" and max(abs(v) for v in s["jointVelocities"]) > 1e-3:
                return s
            self.assertNotIn(self.task(task_id)["state"], ("Succeeded", "Failed", "Cancelled"))
            time.sleep(0.02)
        self.fail("the arm never moved")

    def wait_done(self, task_id, timeout=120):
        deadline = time.time() + timeout * SLOW
        while time.time() < deadline:
            s = self.task(task_id)
            if s["state"] in ("Succeeded", "Failed", "Cancelled"):
                return s
            time.sleep(0.1)
        self.fail(f"{task_id} did not finish")

    def at_rest(self, state):
        return max(abs(v) for v in state["jointVelocities"]) < 1e-3

    def test_1_state_before_any_task(self):
        s = self.robot()
        for key in ("driver", "state", "estop", "jointPositions", "jointVelocities"):
            self.assertIn(key, s)
        self.assertEqual(s["driver"], SIM)
        self.assertFalse(s["estop"])
        self.assertEqual(self.server.request("GET", "/robot/camera.jpg").status, 404)

    def test_2_writes_need_the_token(self):
        self.assertEqual(self.post("/robot/stop", token=False).status, 401)
        self.assertFalse(self.robot()["estop"])
        self.assertEqual(self.post("/robot/test/stall?seconds=1", token=False).status, 401)

    def test_3_emergency_stop(self):
        task_id = self.submit_pen_grasp()
        moving = self.wait_moving(task_id)
        self.assertEqual(len(moving["jointPositions"]), 7)
        camera = self.server.request("GET", "/robot/camera.jpg")
        self.assertEqual(camera.status, 200)
        self.assertEqual(camera.header("Content-Type"), "image/jpeg")
        self.assertEqual(camera.body[:2], b"\xff\xd8")
        servo = json.loads(self.server.request("GET", "/robot/servo").text)
        self.assertIn("constraints", servo)

        r = self.post("/robot/stop")
        self.assertEqual(r.status, 200, r.text)
        self.assertTrue(json.loads(r.text)["estop"])
        done = self.wait_done(task_id)
        self.assertEqual(done["state"], "Failed", done)
        self.assertIn("emergency stop", done.get("message", ""), done)
        s = self.robot()
        self.assertTrue(s["estop"])
        self.assertEqual(s["state"], "estop")
        self.assertTrue(self.at_rest(s), s["jointVelocities"])
        self.assertGreaterEqual(s["estopAt"], 0, s)
        self.assertGreaterEqual(s["stoppedAt"], s["estopAt"], s)
        self.assertLessEqual(s["stoppedAt"] - s["estopAt"], 0.1, s)
        print(f"{SIM} e-stop: at rest {1000 * (s['stoppedAt'] - s['estopAt']):.1f} ms (simulated) "
              f"after the stop was applied")

        # Latched: a new task fails at once until the reset.
        refused = self.submit_pen_grasp()
        done = self.wait_done(refused, 30)
        self.assertEqual(done["state"], "Failed", done)
        self.assertIn("emergency stop", done.get("message", ""), done)
        r = self.post("/robot/reset")
        self.assertEqual(r.status, 200, r.text)
        self.assertFalse(self.robot()["estop"])

    def wait_servoing(self, task_id, timeout=60):
        """Until the controller sends velocity commands (past its blocking exploration)."""
        deadline = time.time() + timeout * SLOW
        while time.time() < deadline:
            servo = json.loads(self.server.request("GET", "/robot/servo").text)
            s = self.robot()
            if servo["phase"] == "servo" and max(abs(v) for v in s["jointVelocities"]) > 1e-3:
                return s
            self.assertNotIn(self.task(task_id)["state"], ("Succeeded", "Failed", "Cancelled"))
            time.sleep(0.02)
        self.fail("the controller never servoed")

    def test_4_watchdog_stops_a_stalled_executor(self):
        task_id = self.submit_pen_grasp()
        self.wait_servoing(task_id)
        r = self.post("/robot/test/stall?seconds=2")
        self.assertEqual(r.status, 200, r.text)
        deadline = time.time() + 10 * SLOW
        stalled = None
        while time.time() < deadline:
            s = self.robot()
            if s.get("stalledAt", -1) >= 0 and s["watchdogTrips"] > 0 and self.at_rest(s):
                stalled = s
                break
            time.sleep(0.01)
        self.assertIsNotNone(stalled, "the arm did not stop while the control loop stalled")
        # The last command was sent at most one control period (1/15 s) before the stall; it
        # expires WATCHDOG after it was sent.
        self.assertLessEqual(stalled["watchdogAt"] - stalled["stalledAt"], WATCHDOG + 1e-3,
                             stalled)
        self.assertLessEqual(stalled["restAt"] - stalled["watchdogAt"], 0.1, stalled)
        print(f"{SIM} watchdog: command expired {1000 * (stalled['watchdogAt'] - stalled['stalledAt']):.0f}"
              f" ms after the stall, arm at rest {1000 * (stalled['restAt'] - stalled['watchdogAt']):.0f}"
              " ms later (simulated)")
        done = self.wait_done(task_id)
        self.assertIn(done["state"], ("Succeeded", "Failed"), done)

    def test_5_driver_fault_fails_the_node_and_stops_the_arm(self):
        task_id = self.submit_pen_grasp()
        self.wait_moving(task_id)
        r = self.post("/robot/test/fault?kind=communication")
        self.assertEqual(r.status, 200, r.text)
        done = self.wait_done(task_id)
        self.assertEqual(done["state"], "Failed", done)
        s = self.robot()
        self.assertTrue(self.at_rest(s), s)
        self.assertEqual(s["fault"], "communication", s)
        self.assertEqual(s["state"], "fault", s)
        self.assertIn("simulated disconnect", s["faultReason"], s)
        self.assertEqual(self.server.request("GET", "/health").status, 200)


if __name__ == "__main__":
    unittest.main()
