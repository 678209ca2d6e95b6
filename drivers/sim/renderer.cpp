// SPDX-License-Identifier: MIT
// Painter's-algorithm polygon renderer with Lambert shading, per-face texture and pixel noise.
#include "drivers/sim/renderer.h"

#include <algorithm>
#include <cmath>
#include <random>

#include <opencv2/imgproc.hpp>

namespace rkg::drivers::sim {

namespace {
constexpr int kShift = 3;  // sub-pixel bits for fillConvexPoly
constexpr double kScale = 1 << kShift;
constexpr double kNear = 0.02;
}  // namespace

Renderer::Renderer(const Intrinsics& intrinsics, const RenderOptions& options)
    : k_(intrinsics), options_(options), light_(Eigen::Vector3d(0.25, -0.35, 1.0).normalized()) {
  const cv::Size size(k_.width + 64, k_.height + 64);
  cv::Mat noise(size, CV_32FC3);
  cv::RNG rng(options_.seed * 7919u + 17u);
  rng.fill(noise, cv::RNG::NORMAL, 0.0, options_.noiseSigma);
  cv::Mat pos = cv::max(noise, 0.0), neg = cv::max(-noise, 0.0);
  pos.convertTo(noisePos_, CV_8UC3);
  neg.convertTo(noiseNeg_, CV_8UC3);
}

void Renderer::buildTable(const Scene& scene) {
  table_ = Mesh();
  // The table top as 5 cm tiles, each slightly different, like wood or laminate.
  const double tile = 0.05;
  const int nx = std::max(1, int(scene.tableSize.x() / tile));
  const int ny = std::max(1, int(scene.tableSize.y() / tile));
  Mesh tiles;
  std::mt19937 rng(4242);
  std::uniform_real_distribution<double> grain(-0.06, 0.06);
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      Mesh q;
      const double x0 = scene.tableCenter.x() - scene.tableSize.x() / 2 + i * tile;
      const double y0 = scene.tableCenter.y() - scene.tableSize.y() / 2 + j * tile;
      q.vertices = {{x0, y0, 0}, {x0 + tile, y0, 0}, {x0 + tile, y0 + tile, 0}, {x0, y0 + tile, 0}};
      sim::Face f;
      f.vertices = {0, 1, 2, 3};
      f.normal = Eigen::Vector3d::UnitZ();
      for (int c = 0; c < 3; ++c) f.color[c] = scene.tableColor[c];
      f.brightness = static_cast<float>(1.0 + grain(rng) + ((i + j) % 2 ? 0.02 : -0.02));
      q.faces.push_back(f);
      tiles.append(q, Eigen::Isometry3d::Identity());
    }
  table_ = std::move(tiles);
  tableFor_ = &scene;
}

void Renderer::collect(const Mesh& mesh, const Eigen::Isometry3d& worldFromObject,
                       const Eigen::Isometry3d& cameraFromWorld) {
  const Eigen::Isometry3d cam = cameraFromWorld * worldFromObject;
  thread_local std::vector<Eigen::Vector3d> v;
  v.resize(mesh.vertices.size());
  for (size_t i = 0; i < v.size(); ++i) v[i] = cam * mesh.vertices[i];
  for (const sim::Face& f : mesh.faces) {
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    bool inFront = true;
    for (int i : f.vertices) {
      if (v[i].z() < kNear) inFront = false;
      c += v[i];
    }
    if (!inFront) continue;
    c /= double(f.vertices.size());
    const Eigen::Vector3d n = cam.linear() * f.normal;
    if (n.dot(c) >= 0) continue;  // facing away
    const Eigen::Vector3d nw = worldFromObject.linear() * f.normal;
    const double shade = (0.42 + 0.58 * std::max(0.0, nw.dot(light_))) * f.brightness;
    Face out;
    out.depth = static_cast<float>(c.z());
    out.first = static_cast<int>(points_.size());
    out.count = static_cast<int>(f.vertices.size());
    out.nx = static_cast<float>(n.x());
    out.ny = static_cast<float>(n.y());
    out.nz = static_cast<float>(n.z());
    out.d = static_cast<float>(n.dot(c));
    out.color = cv::Scalar(std::min(255.0, f.color[0] * shade), std::min(255.0, f.color[1] * shade),
                           std::min(255.0, f.color[2] * shade));
    for (int i : f.vertices) {
      const double u = k_.fx * v[i].x() / v[i].z() + k_.cx;
      const double w = k_.fy * v[i].y() / v[i].z() + k_.cy;
      points_.emplace_back(cv::saturate_cast<int>(u * kScale), cv::saturate_cast<int>(w * kScale));
    }
    faces_.push_back(out);
  }
}

void Renderer::render(const Scene& scene, const std::vector<Extra>& extras,
                      const Eigen::Isometry3d& worldFromCamera, long sequence, Frame& frame) {
  if (tableFor_ != &scene || table_.faces.empty()) buildTable(scene);
  faces_.clear();
  points_.clear();
  const Eigen::Isometry3d cameraFromWorld = worldFromCamera.inverse();
  collect(table_, Eigen::Isometry3d::Identity(), cameraFromWorld);
  for (const SceneObject& o : scene.objects) collect(o.mesh, o.pose, cameraFromWorld);
  for (const Extra& e : extras) collect(*e.first, e.second, cameraFromWorld);
  std::sort(faces_.begin(), faces_.end(),
            [](const Face& a, const Face& b) { return a.depth > b.depth; });

  // Fresh buffers: frames handed out earlier share their pixels and must not change.
  frame.color = cv::Mat(k_.height, k_.width, CV_8UC3,
                        cv::Scalar(scene.floorColor[0], scene.floorColor[1], scene.floorColor[2]));
  if (options_.depth) faceIds_ = cv::Mat(k_.height, k_.width, CV_32S, cv::Scalar(0));
  for (size_t i = 0; i < faces_.size(); ++i) {
    const Face& f = faces_[i];
    const cv::Point* pts = points_.data() + f.first;
    cv::fillConvexPoly(frame.color, pts, f.count, f.color, cv::LINE_AA, kShift);
    if (options_.depth)
      cv::fillConvexPoly(faceIds_, pts, f.count, cv::Scalar(static_cast<double>(i + 1)), cv::LINE_8,
                         kShift);
  }
  frame.depth = cv::Mat();
  if (options_.depth) {
    // Exact depth per pixel: intersect the pixel's ray (x, y, 1) with its face's plane.
    frame.depth = cv::Mat(k_.height, k_.width, CV_32F, cv::Scalar(0));
    for (int v = 0; v < k_.height; ++v) {
      const int* id = faceIds_.ptr<int>(v);
      float* z = frame.depth.ptr<float>(v);
      const float ry = static_cast<float>((v - k_.cy) / k_.fy);
      for (int u = 0; u < k_.width; ++u) {
        if (id[u] == 0) continue;
        const Face& f = faces_[id[u] - 1];
        const float rx = static_cast<float>((u - k_.cx) / k_.fx);
        const float den = f.nx * rx + f.ny * ry + f.nz;
        const float depth = std::abs(den) > 1e-6f ? f.d / den : f.depth;
        z[u] = depth > 0 && depth < 4 * f.depth ? depth : f.depth;
      }
    }
  }
  if (options_.noiseSigma > 0) {
    std::mt19937 rng(static_cast<unsigned>(sequence) * 2654435761u + options_.seed);
    const int ox = static_cast<int>(rng() % 64), oy = static_cast<int>(rng() % 64);
    const cv::Rect roi(ox, oy, k_.width, k_.height);
    cv::add(frame.color, noisePos_(roi), frame.color);
    cv::subtract(frame.color, noiseNeg_(roi), frame.color);
  }
  frame.sequence = sequence;
}

}  // namespace rkg::drivers::sim
