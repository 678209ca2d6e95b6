// SPDX-License-Identifier: MIT
// The paper's Table II (sequential vs parallel constraints) and Table III (success per task and
// mode) reproduced in the simulator over seeded runs, and the cost of one control step.
//
//   rkg_control_bench                 both tables and the control-step figures (markdown)
//   rkg_control_bench table2 [N]      Table II over N seeds per row (default 20)
//   rkg_control_bench table3 [N]      Table III, N attempts per mode (default 3; 2 of 3 pass)
//   rkg_control_bench step [N] [CSV]  control-step cost over N steps (default 2000); CSV: each
//                                     step's wall and thread-CPU milliseconds, for tail studies
//   rkg_control_bench run NAME [waypoint|velocity] [SEED] [DIR]   one scenario, its JSON
//                                     outcome (DIR: save the camera frames there as PNG)
//   --sim NAME (anywhere)             the simulator of the tables and runs (drivers/factory.h;
//                                     default: mujoco where built, else kinematic)
//   --robot NAME (anywhere)           the same, spelled as rkgd's --robot (a driver name); the
//                                     runs need a simulator's ground truth, so a real arm is
//                                     refused
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <stdexcept>
#include <string>
#include <vector>

#include "drivers/factory.h"
#include "drivers/sim/sim_world.h"
#include "executor/control/scenario.h"
#include "executor/perception/object_description.h"

namespace {

using namespace rkg;
using executor::control::ControlMode;

std::string gDriver;  ///< --sim

executor::control::Scenario loadScenario(const std::string& name) {
  return executor::control::Scenario::load(std::string(RKG_SCENARIOS_DIR) + "/" + name + ".json");
}

executor::control::ScenarioResult runOne(const std::string& name, ControlMode mode, unsigned seed,
                                         const std::string& recordDir = "") {
  executor::control::RunOptions o;
  o.mode = mode;
  o.seed = seed;
  o.recordDir = recordDir;
  o.driver = gDriver;
  return executor::control::runScenario(loadScenario(name), o);
}

struct RowStats {
  int runs = 0, successes = 0;
  double seconds = 0;  ///< sum of virtual seconds over successful runs
  double wall = 0;
  std::vector<std::string> failures;
};

RowStats runRow(const std::string& name, ControlMode mode, unsigned firstSeed, int runs) {
  RowStats s;
  for (int i = 0; i < runs; ++i) {
    const unsigned seed = firstSeed + static_cast<unsigned>(i);
    const executor::control::ScenarioResult r = runOne(name, mode, seed);
    ++s.runs;
    s.wall += r.wallSeconds;
    if (r.success) {
      ++s.successes;
      s.seconds += r.virtualSeconds;
    } else {
      s.failures.push_back("seed " + std::to_string(seed) + ": " + r.reason);
    }
  }
  return s;
}

void table2(int runs) {
  struct Row {
    const char* context;
    const char* scenario;
    const char* paperRate;
    const char* paperTime;
  };
  const Row rows[] = {
      {"Sequence, Grasp Marker Pen", "grasp_pen_sequence", "100%", "24.71s"},
      {"Parallel, Grasp Marker Pen", "grasp_pen_parallel", "100%", "17.37s"},
      {"Sequence, Grasp Bottle (can)", "grasp_can_sequence", "100%", "21.61s"},
      {"Parallel, Grasp Bottle (can)", "grasp_can_parallel", "40%", "23.1s"},
  };
  std::printf(
      "\n### Table II: concurrent vs sequential constraints (velocity mode, %d seeded runs "
      "per row, simulator %s)\n\n",
      runs, gDriver.c_str());
  std::printf(
      "| Task context | Success (sim) | Mean time (sim, virtual s) | Success (paper) | "
      "Time (paper) | wall s |\n|---|---|---|---|---|---|\n");
  std::vector<std::string> notes;
  for (const Row& row : rows) {
    const RowStats s = runRow(row.scenario, ControlMode::Velocity, 1, runs);
    const double rate = 100.0 * s.successes / s.runs;
    const double mean = s.successes ? s.seconds / s.successes : 0;
    std::printf("| %s | %.0f%% (%d/%d) | %.2fs | %s | %s | %.1f |\n", row.context, rate,
                s.successes, s.runs, mean, row.paperRate, row.paperTime, s.wall);
    std::fflush(stdout);
    for (const auto& f : s.failures) notes.push_back(std::string(row.scenario) + " " + f);
  }
  for (const auto& n : notes) std::printf("\n- failed: %s", n.c_str());
  std::printf("\n");
}

void table3(int attempts) {
  struct Row {
    const char* task;
    const char* context;
    const char* scenario;
    const char* paper;
  };
  const Row rows[] = {
      {"Pick-and-Place", "Lemon -> Bowl", "lemon_to_bowl", "100%"},
      {"", "Apple -> Basket", "apple_to_basket", "100%"},
      {"", "Teabag -> Mug", "teabag_to_mug", "100%"},
      {"", "Marker Pen -> Rectangle Box (box aligned in sequence)", "pen_to_box", "100%"},
      {"", "Marker Pen -> Rectangle Box (box aligned in parallel)", "pen_to_box_parallel", "100%"},
      {"Composition-1", "2 Fruits & Candy -> Basket", "composition_1", "50%"},
      {"Composition-2", "Open Drawer; Grasp Tennis Ball; Ball -> Box", "composition_2", "100%"},
  };
  std::printf(
      "\n### Table III: success per task and mode (%d attempts per mode, seeds 1..%d; a "
      "mode succeeds with at least 2 of 3 attempts scaled to %d; a task scores 50%% per "
      "mode; simulator %s)\n\n",
      attempts, attempts, attempts, gDriver.c_str());
  std::printf(
      "| Task | Context | Waypoint | Velocity | Success (sim) | Success (paper) |\n"
      "|---|---|---|---|---|---|\n");
  std::vector<std::string> notes;
  for (const Row& row : rows) {
    int score = 0;
    std::string cells[2];
    int m = 0;
    for (ControlMode mode : {ControlMode::Waypoint, ControlMode::Velocity}) {
      const RowStats s = runRow(row.scenario, mode, 1, attempts);
      const bool pass = 3 * s.successes >= 2 * s.runs;
      score += pass ? 50 : 0;
      cells[m++] =
          std::to_string(s.successes) + "/" + std::to_string(s.runs) + (pass ? " pass" : " fail");
      for (const auto& f : s.failures)
        notes.push_back(std::string(row.scenario) + " " + executor::control::controlModeName(mode) +
                        " " + f);
    }
    std::printf("| %s | %s | %s | %s | %d%% | %s |\n", row.task, row.context, cells[0].c_str(),
                cells[1].c_str(), score, row.paper);
    std::fflush(stdout);
  }
  for (const auto& n : notes) std::printf("\n- failed: %s", n.c_str());
  std::printf("\n");
}

/// Serves a frame rendered before the timed step, so the step's cost excludes rendering (the
/// camera's work, not the controller's).
class PrerenderedCamera final : public drivers::Camera {
 public:
  explicit PrerenderedCamera(drivers::sim::SimCamera& camera) : camera_(camera) {}
  drivers::Intrinsics intrinsics() const override { return camera_.intrinsics(); }
  drivers::Frame grab() override { return frame_; }
  void prepare() { frame_ = camera_.renderNow(); }

 private:
  drivers::sim::SimCamera& camera_;
  drivers::Frame frame_;
};

double threadCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

double percentile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<size_t>(q * static_cast<double>(v.size() - 1)))];
}

void stepBench(int steps, const std::string& csv) {
  drivers::sim::SimWorld world(
      drivers::sim::Scene::load(executor::control::defaultScenesDir() + "/marker_pen.json"));
  PrerenderedCamera camera(world.camera());
  std::vector<executor::perception::ObjectModel> models;
  for (const char* name : {"pen", "apple"})
    models.push_back(executor::perception::modelFor(*executor::perception::describeObject(name)));
  executor::perception::Perception perception(models);
  executor::control::ControllerOptions o;
  o.mode = ControlMode::Velocity;
  o.axes = {executor::control::MotorAxis::Vx, executor::control::MotorAxis::Vy,
            executor::control::MotorAxis::Wz};
  o.tolerance = 0.01;  // keep servoing: the pen moves on, the controller follows
  o.timeout = 1e9;
  o.divergenceFrames = 1 << 30;
  using executor::control::ConstraintSpec;
  using executor::control::ConstraintType;
  using executor::control::Operand;
  const std::vector<ConstraintSpec> constraints{
      ConstraintSpec::make(ConstraintType::PointToPoint, Operand::point("gripper", "grasp_point"),
                           Operand::point("pen", "centroid")),
      ConstraintSpec::make(ConstraintType::Parallel, Operand::line("gripper", "slot"),
                           Operand::line("pen", "axis")),
      ConstraintSpec::make(ConstraintType::PointToLine, Operand::point("pen", "end_a"),
                           Operand::line("gripper", "slot")),
      ConstraintSpec::make(ConstraintType::LineToLine, Operand::line("pen", "axis"),
                           Operand::line("gripper", "slot")),
  };
  executor::control::UibvsController controller(world.arm(), camera, world.clock(), perception, o);
  controller.start(constraints);
  std::vector<double> wall, cpu;
  auto& pen = world.scene().at("pen");
  const Eigen::Vector3d origin = pen.pose.translation();
  int guard = 0;
  while (static_cast<int>(wall.size()) < steps && guard++ < 20 * steps) {
    world.clock().sleepFor(1.0 / o.rate);
    // The pen drifts slowly on a circle so that there is always something to servo.
    const double t = world.clock().now();
    pen.pose.translation() =
        origin + Eigen::Vector3d(0.02 * std::sin(0.4 * t), 0.02 * std::sin(0.3 * t), 0);
    camera.prepare();
    const int before = controller.report().steps;
    const double c0 = threadCpuSeconds();
    const auto w0 = std::chrono::steady_clock::now();
    const executor::control::StepStatus s = controller.step();
    const auto w1 = std::chrono::steady_clock::now();
    const double c1 = threadCpuSeconds();
    if (s != executor::control::StepStatus::Running) {
      std::fprintf(stderr, "controller stopped: %s\n", controller.report().reason.c_str());
      break;
    }
    if (controller.report().steps == before) continue;  // exploration or no new frame
    wall.push_back(std::chrono::duration<double, std::milli>(w1 - w0).count());
    cpu.push_back(1e3 * (c1 - c0));
  }
  if (wall.empty()) {
    std::printf("no control steps measured\n");
    return;
  }
  if (!csv.empty()) {
    std::FILE* f = std::fopen(csv.c_str(), "w");
    if (!f) throw std::runtime_error("cannot write " + csv);
    std::fprintf(f, "step,wall_ms,cpu_ms\n");
    for (size_t i = 0; i < wall.size(); ++i) std::fprintf(f, "%zu,%.4f,%.4f\n", i, wall[i], cpu[i]);
    std::fclose(f);
  }
  std::printf(
      "\n### Control step (perception + 4 stacked constraints (p2p, par, p2l, l2l; 6 rows)"
      " + Broyden + twist command), 640x480, %zu steps\n\n",
      wall.size());
  std::printf("| clock | median ms | p99 ms | max ms |\n|---|---|---|---|\n");
  std::printf("| wall | %.3f | %.3f | %.3f |\n", percentile(wall, 0.5), percentile(wall, 0.99),
              percentile(wall, 1.0));
  std::printf("| thread CPU | %.3f | %.3f | %.3f |\n", percentile(cpu, 0.5), percentile(cpu, 0.99),
              percentile(cpu, 1.0));
  std::printf("\nBroyden updates: %d; final error norm %.2f\n", controller.report().broydenUpdates,
              controller.report().errorNorm);
}

int intArg(int argc, char** argv, int i, int fallback) {
  return argc > i ? std::atoi(argv[i]) : fallback;
}

}  // namespace

int main(int argc, char** argv) {
  // --sim NAME may come anywhere; the rest are positional.
  std::vector<char*> args;
  for (int i = 0; i < argc; ++i) {
    const std::string flag = argv[i];
    if ((flag == "--sim" || flag == "--robot") && i + 1 < argc) {
      gDriver = argv[++i];
      continue;
    }
    args.push_back(argv[i]);
  }
  argc = static_cast<int>(args.size());
  argv = args.data();
  if (gDriver.empty()) gDriver = drivers::defaultDriver();
  if (!drivers::driverAvailable(gDriver)) {
    std::fprintf(stderr, "--sim %s: not available (drivers: %s)\n", gDriver.c_str(),
                 drivers::driverHelp().c_str());
    return 2;
  }
  if (gDriver == "kortex") {
    std::fprintf(stderr,
                 "--robot kortex: the tables check each run against a simulator's ground truth "
                 "(held object, containment); run them on kinematic or mujoco\n");
    return 2;
  }
  const std::string what = argc > 1 ? argv[1] : "all";
  try {
    if (what == "run" && argc > 2) {
      const ControlMode mode =
          argc > 3 ? executor::control::parseControlMode(argv[3]).value_or(ControlMode::Velocity)
                   : ControlMode::Velocity;
      const auto r = runOne(argv[2], mode, static_cast<unsigned>(intArg(argc, argv, 4, 0)),
                            argc > 5 ? argv[5] : "");
      std::cout << r.toJson() << "\n";
      return r.success ? 0 : 1;
    }
    if (what == "table2") {
      table2(intArg(argc, argv, 2, 20));
    } else if (what == "table3") {
      table3(intArg(argc, argv, 2, 3));
    } else if (what == "step") {
      stepBench(intArg(argc, argv, 2, 2000), argc > 3 ? argv[3] : "");
    } else if (what == "all") {
      table2(20);
      table3(3);
      stepBench(2000, "");
    } else {
      std::fprintf(stderr,
                   "usage: rkg_control_bench [all|table2 [N]|table3 [N]|step [N [CSV]]|run NAME "
                   "[mode] [seed]]\n");
      return 2;
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "rkg_control_bench: %s\n", e.what());
    return 1;
  }
  return 0;
}
