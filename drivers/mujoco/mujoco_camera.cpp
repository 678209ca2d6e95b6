// SPDX-License-Identifier: MIT
// Offscreen rendering of the wrist camera, its noise, depth holes, latency and drops.
#include "drivers/mujoco/mujoco_camera.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <mujoco/mujoco.h>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "drivers/mujoco/detail/egl_context.h"
#include "drivers/mujoco/mujoco_world.h"

namespace rkg::drivers::mujoco {

namespace {

constexpr int kNoiseMargin = 48;  // pixels by which the noise bank exceeds the frame

int halfExtent(double principal, int size) {
  return static_cast<int>(std::ceil(std::max(principal, size - principal) - 1e-9));
}

/// splitmix64: a frame slot's drop decision, reproducible from the seed alone.
double unitHash(unsigned seed, long slot) {
  std::uint64_t z = (static_cast<std::uint64_t>(seed) << 32) ^ static_cast<std::uint64_t>(slot);
  z += 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  z ^= z >> 31;
  return static_cast<double>(z >> 11) / static_cast<double>(1ULL << 53);
}

}  // namespace

Eigen::Isometry3d CameraOptions::defaultMount() {
  Eigen::Isometry3d m = Eigen::Isometry3d::Identity();
  m.translation() = Eigen::Vector3d(0, -0.08, -0.16);
  return m;
}

int CameraOptions::renderWidth() const { return 2 * halfExtent(intrinsics.cx, intrinsics.width); }

int CameraOptions::renderHeight() const { return 2 * halfExtent(intrinsics.cy, intrinsics.height); }

double CameraOptions::renderFovyDeg() const {
  return 2 * std::atan(renderHeight() / 2.0 / intrinsics.fy) * 180 / std::numbers::pi;
}

/// The GL side: context, MuJoCo's render context, the abstract scene and a scratch state.
struct MujocoCamera::Gl {
  detail::EglContext egl;
  mjrContext context;
  mjvScene scene;
  mjvOption option;
  mjvCamera camera;
  mjData* scratch = nullptr;
  std::vector<unsigned char> rgb;
  std::vector<float> depth;

  Gl(const mjModel* m, int cameraId) {
    detail::EglContext::Current current(egl);
    mjr_defaultContext(&context);
    mjv_defaultScene(&scene);
    mjv_defaultOption(&option);
    mjv_defaultCamera(&camera);
    camera.type = mjCAMERA_FIXED;
    camera.fixedcamid = cameraId;
    mjv_makeScene(m, &scene, 2000);
    // The camera looks at the table; the skybox would only cost fragment work.
    scene.flags[mjRND_SKYBOX] = 0;
    mjr_makeContext(m, &context, mjFONTSCALE_50);
    mjr_setBuffer(mjFB_OFFSCREEN, &context);
    if (context.currentBuffer != mjFB_OFFSCREEN)
      throw std::runtime_error("MuJoCo has no offscreen framebuffer");
    scratch = mj_makeData(m);
  }

  ~Gl() {
    mj_deleteData(scratch);
    detail::EglContext::Current current(egl);
    mjr_freeContext(&context);
    mjv_freeScene(&scene);
  }
};

MujocoCamera::MujocoCamera(MujocoWorld& world, SimClock& clock, const CameraOptions& options)
    : world_(world), clock_(clock), options_(options), rng_(options.seed) {
  const Intrinsics& k = options_.intrinsics;
  if (std::abs(k.fx - k.fy) > 1e-6 || k.width <= 0 || k.height <= 0 || k.fx <= 0)
    throw DriverError(Fault::InvalidCommand,
                      "MujocoCamera: intrinsics need square pixels (fx == fy) and a positive size");
  const int id = mj_name2id(world_.model(), mjOBJ_CAMERA, ModelNames::kCamera);
  if (id < 0) throw DriverError(Fault::Communication, "MuJoCo model has no wrist camera");
  cv::RNG rng(options_.seed);
  colorNoise_.create(k.height + kNoiseMargin, k.width + kNoiseMargin, CV_16SC3);
  rng.fill(colorNoise_, cv::RNG::NORMAL, 0, options_.colorNoise);
  depthNoise_.create(k.height + kNoiseMargin, k.width + kNoiseMargin, CV_32F);
  rng.fill(depthNoise_, cv::RNG::NORMAL, 0, options_.depthNoise);
  try {
    gl_ = std::make_unique<Gl>(world_.model(), id);
  } catch (const std::exception& e) {
    throw DriverError(Fault::Communication, std::string("MujocoCamera: ") + e.what());
  }
}

MujocoCamera::~MujocoCamera() = default;

Eigen::Isometry3d MujocoCamera::worldFromCamera() const {
  return world_.arm().toolIsometry() * options_.mount;
}

void MujocoCamera::record() {
  const long slot = static_cast<long>(std::floor(clock_.now() * options_.fps + 1e-9));
  const mjModel* m = world_.model();
  const std::lock_guard lock(snapshotMutex_);
  if (!snapshots_.empty() && snapshots_.back().slot == slot) return;
  Snapshot s;
  s.slot = slot;
  s.qpos.assign(world_.data()->qpos, world_.data()->qpos + m->nq);
  snapshots_.push_back(std::move(s));
  // Keep what the latency reaches back to, and one frame more.
  const long keep = static_cast<long>(std::ceil(options_.latency * options_.fps)) + 2;
  while (static_cast<long>(snapshots_.size()) > keep) snapshots_.pop_front();
}

bool MujocoCamera::dropped(long slot) const {
  return options_.dropRate > 0 && unitHash(options_.seed, slot) < options_.dropRate;
}

Frame MujocoCamera::grab() {
  const std::lock_guard renderLock(renderMutex_);
  const long want =
      static_cast<long>(std::floor((clock_.now() - options_.latency) * options_.fps + 1e-9));
  // The newest kept slot not after `want` that was not dropped, copied out so that the physics
  // can go on recording while this renders.
  Snapshot pick;
  bool picked = false;
  {
    const std::lock_guard lock(snapshotMutex_);
    const Snapshot* p = nullptr;
    for (auto it = snapshots_.rbegin(); it != snapshots_.rend(); ++it) {
      if (it->slot > want) continue;
      if (dropped(it->slot) && !last_.color.empty()) break;  // lost: the previous frame stays
      p = &*it;
      break;
    }
    if (p == nullptr && last_.color.empty() && !snapshots_.empty()) p = &snapshots_.front();
    if (p != nullptr && (last_.color.empty() || p->slot > lastSlot_)) {
      pick = *p;
      picked = true;
    }
  }
  if (!picked) return last_;
  last_ = render(pick.qpos, pick.slot);
  last_.timestamp = pick.slot / options_.fps;
  lastSlot_ = pick.slot;
  return last_;
}

Frame MujocoCamera::renderNow() {
  const mjModel* m = world_.model();
  std::vector<double> q;
  double t = 0;
  {
    const std::lock_guard lock(world_.physicsMutex());
    q.assign(world_.data()->qpos, world_.data()->qpos + m->nq);
    t = clock_.now();
  }
  const std::lock_guard renderLock(renderMutex_);
  Frame f = render(q, -1);
  f.timestamp = t;
  return f;
}

void MujocoCamera::setIdeal(bool ideal) {
  const std::lock_guard renderLock(renderMutex_);
  ideal_ = ideal;
}

Frame MujocoCamera::render(const std::vector<double>& qpos, long /*slot*/) {
  const mjModel* m = world_.model();
  Gl& gl = *gl_;
  std::copy(qpos.begin(), qpos.end(), gl.scratch->qpos);
  mj_kinematics(m, gl.scratch);
  mj_camlight(m, gl.scratch);
  const int w = options_.renderWidth(), h = options_.renderHeight();
  const mjrRect viewport{0, 0, w, h};
  gl.rgb.resize(static_cast<std::size_t>(3) * w * h);
  gl.depth.resize(static_cast<std::size_t>(w) * h);
  {
    detail::EglContext::Current current(gl.egl);
    mjv_updateScene(m, gl.scratch, &gl.option, nullptr, &gl.camera, mjCAT_ALL, &gl.scene);
    mjr_setBuffer(mjFB_OFFSCREEN, &gl.context);
    mjr_render(viewport, &gl.scene, &gl.context);
    mjr_readPixels(gl.rgb.data(), gl.depth.data(), viewport, &gl.context);
  }
  // GL rows run bottom-up; the frame is the crop that puts the principal point at (cx, cy).
  const Intrinsics& k = options_.intrinsics;
  const int x0 = static_cast<int>(std::lround(w / 2.0 - k.cx));
  const int y0 = static_cast<int>(std::lround(h / 2.0 - k.cy));
  const double zNear = m->vis.map.znear * m->stat.extent, zFar = m->vis.map.zfar * m->stat.extent;
  Frame f;
  f.color.create(k.height, k.width, CV_8UC3);
  f.depth.create(k.height, k.width, CV_32F);
  for (int y = 0; y < k.height; ++y) {
    const int src = h - 1 - (y + y0);
    const unsigned char* in = gl.rgb.data() + (static_cast<std::size_t>(src) * w + x0) * 3;
    const float* din = gl.depth.data() + static_cast<std::size_t>(src) * w + x0;
    auto* out = f.color.ptr<unsigned char>(y);
    auto* dout = f.depth.ptr<float>(y);
    for (int x = 0; x < k.width; ++x) {
      out[3 * x] = in[3 * x + 2];
      out[3 * x + 1] = in[3 * x + 1];
      out[3 * x + 2] = in[3 * x];
      // Window depth to distance along the optical axis.
      const double zb = din[x];
      dout[x] = zb >= 1.0 ? 0.0f : static_cast<float>(zNear * zFar / (zFar - zb * (zFar - zNear)));
    }
  }
  f.sequence = ++sequence_;
  if (!ideal_) addNoise(f);
  return f;
}

void MujocoCamera::addNoise(Frame& f) {
  const CameraOptions& o = options_;
  // Noise comes from a bank drawn once (a margin wider than the frame), read at a random
  // offset each frame: drawing 1.2 million normal samples per frame would cost milliseconds.
  std::uniform_int_distribution<int> offset(0, kNoiseMargin - 1);
  const cv::Rect window(offset(rng_), offset(rng_), f.color.cols, f.color.rows);
  if (o.colorNoise > 0) {
    cv::Mat wide;
    f.color.convertTo(wide, CV_16SC3);
    wide += colorNoise_(window);
    wide.convertTo(f.color, CV_8UC3);
  }
  const int w = f.depth.cols, h = f.depth.rows;
  cv::Mat holes(h, w, CV_8U, cv::Scalar(0));
  for (int y = 0; y < h; ++y) {
    const float* z = f.depth.ptr<float>(y);
    unsigned char* hole = holes.ptr<unsigned char>(y);
    for (int x = 0; x < w; ++x) {
      if (z[x] <= 0 || z[x] < o.minDepth || z[x] > o.maxDepth) hole[x] = 1;
      // A nearer surface begins at x + 1: the left camera's view behind its edge is occluded
      // for the right one, so the stereo match fails on the strip left of the edge.
      if (x + 1 < w && z[x] - z[x + 1] > o.edgeHoleStep && z[x + 1] > 0)
        for (int k = 0; k < o.edgeHoleWidth && x - k >= 0; ++k) hole[x - k] = 1;
    }
  }
  if (o.speckleRate > 0) {
    const long n = static_cast<long>(o.speckleRate * w * h);
    std::uniform_int_distribution<int> ux(0, w - 1), uy(0, h - 1), ur(1, 3);
    for (long i = 0; i < n; ++i)
      cv::circle(holes, {ux(rng_), uy(rng_)}, ur(rng_), cv::Scalar(1), cv::FILLED);
  }
  // Noise grows with the square of the distance, as a stereo camera's does.
  if (o.depthNoise > 0) f.depth += f.depth.mul(f.depth).mul(depthNoise_(window));
  f.depth.setTo(0, holes);
}

}  // namespace rkg::drivers::mujoco
