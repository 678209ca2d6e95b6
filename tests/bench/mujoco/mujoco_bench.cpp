// SPDX-License-Identifier: MIT
// One 15 Hz control period on the MuJoCo workcell: the physics steps of the period (a twist
// command held, as velocity-mode servoing sends) and one 640x480 colour + depth frame.
// Prints per-period wall times (median, p90, max) for physics, rendering and both.
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "drivers/mujoco/mujoco_world.h"

namespace {

using rkg::drivers::ReferenceFrame;
using rkg::drivers::Twist;
using namespace rkg::drivers::mujoco;

double ms(std::chrono::steady_clock::duration d) {
  return std::chrono::duration<double, std::milli>(d).count();
}

/// CPU seconds of the whole process (every llvmpipe thread included), in ms.
double cpuMs() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return t.tv_sec * 1e3 + t.tv_nsec * 1e-6;
}

struct Summary {
  double median, p90, max;
};

Summary summarize(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return {v[v.size() / 2], v[static_cast<std::size_t>(0.9 * (v.size() - 1))], v.back()};
}

void usage() {
  std::fprintf(stderr,
               "usage: rkg_mujoco_bench [--scene FILE] [--periods N] [--rate HZ] "
               "[--timestep S] [--shadow-size N] [--no-shadows] [--width W --height H]\n");
}

}  // namespace

int main(int argc, char** argv) {
  std::string scene = std::string(RKG_SCENES_DIR) + "/drink_can.json";
  int periods = 150;
  double rate = 15, timestep = 0.002;
  bool shadows = true;
  int shadowSize = 1024;
  int width = 640, height = 480;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const bool more = i + 1 < argc;
    if (a == "--scene" && more) {
      scene = argv[++i];
    } else if (a == "--periods" && more) {
      periods = std::atoi(argv[++i]);
    } else if (a == "--rate" && more) {
      rate = std::atof(argv[++i]);
    } else if (a == "--timestep" && more) {
      timestep = std::atof(argv[++i]);
    } else if (a == "--shadow-size" && more) {
      shadowSize = std::atoi(argv[++i]);
    } else if (a == "--no-shadows") {
      shadows = false;
    } else if (a == "--width" && more) {
      width = std::atoi(argv[++i]);
    } else if (a == "--height" && more) {
      height = std::atoi(argv[++i]);
    } else {
      usage();
      return 2;
    }
  }
  std::ifstream in(scene);
  if (!in) {
    std::fprintf(stderr, "cannot open %s\n", scene.c_str());
    return 1;
  }
  std::stringstream text;
  text << in.rdbuf();
  WorldOptions o;
  o.seed = 1;
  o.timestep = timestep;
  o.camera.shadows = shadows;
  o.camera.shadowSize = shadowSize;
  o.camera.intrinsics.width = width;
  o.camera.intrinsics.height = height;
  o.camera.intrinsics.cx = width / 2.0 - 7;
  o.camera.intrinsics.cy = height / 2.0 + 1;
  o.camera.fps = rate;  // one new frame per control period
  const auto t0 = std::chrono::steady_clock::now();
  MujocoWorld world(text.str(), o);
  world.camera().grab();  // the first frame compiles shaders and uploads textures
  const double setup = ms(std::chrono::steady_clock::now() - t0);

  const double period = 1.0 / rate;
  std::vector<double> physics, render, total, cpu;
  long steps0 = world.clock().ticks();
  for (int i = 0; i < periods; ++i) {
    // A slow circle in the horizontal plane, as a servo loop would command.
    const double phase = 2 * M_PI * i / 60.0;
    world.arm().sendTwist(Twist{{0.03 * std::cos(phase), 0.03 * std::sin(phase), 0}, {0, 0, 0.1}},
                          ReferenceFrame::Base);
    const double cpu0 = cpuMs();
    const auto a = std::chrono::steady_clock::now();
    world.clock().sleepFor(period);
    const auto b = std::chrono::steady_clock::now();
    const rkg::drivers::Frame f = world.camera().grab();
    const auto c = std::chrono::steady_clock::now();
    if (f.color.empty()) {
      std::fprintf(stderr, "no frame at period %d\n", i);
      return 1;
    }
    physics.push_back(ms(b - a));
    render.push_back(ms(c - b));
    total.push_back(ms(c - a));
    cpu.push_back(cpuMs() - cpu0);
  }
  const double stepsPerPeriod = double(world.clock().ticks() - steps0) / periods;
  const Summary p = summarize(physics), r = summarize(render), t = summarize(total),
                u = summarize(cpu);
  std::printf(
      "scene %s, %dx%d, shadows %s (%d), timestep %.4f s, %.1f physics steps per %.1f Hz "
      "period, %d periods (setup %.0f ms)\n",
      scene.c_str(), width, height, shadows ? "on" : "off", shadowSize, timestep, stepsPerPeriod,
      rate, periods, setup);
  std::printf("%-9s %8s %8s %8s  (ms per period)\n", "", "median", "p90", "max");
  std::printf("%-9s %8.2f %8.2f %8.2f\n", "physics", p.median, p.p90, p.max);
  std::printf("%-9s %8.2f %8.2f %8.2f\n", "render", r.median, r.p90, r.max);
  std::printf("%-9s %8.2f %8.2f %8.2f  (real time: %.1f ms)\n", "total", t.median, t.p90, t.max,
              1000 * period);
  std::printf("%-9s %8.2f %8.2f %8.2f  (CPU ms of all threads: 2 cores give up to 2 per ms)\n",
              "cpu", u.median, u.p90, u.max);
  return 0;
}
