// SPDX-License-Identifier: MIT
// Colour histograms, ORB features, k-means over unpacked bits, word histograms, cosine.
#include "executor/specify/image_descriptor.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include <opencv2/core.hpp>
#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>

namespace rkg::executor::specify {

namespace {

void normalise(std::vector<float>& v) {
  double n = 0;
  for (float x : v) n += double(x) * x;
  if (n <= 0) return;
  const double inv = 1.0 / std::sqrt(n);
  for (float& x : v) x = static_cast<float>(x * inv);
}

double cosine(const std::vector<float>& a, const std::vector<float>& b) {
  if (a.empty() || a.size() != b.size()) return 0;
  double dot = 0;
  for (std::size_t i = 0; i < a.size(); ++i) dot += double(a[i]) * b[i];
  return dot;  // both unit length
}

cv::Mat orbDescriptors(const cv::Mat& bgr) {
  cv::Mat grey;
  cv::cvtColor(bgr, grey, cv::COLOR_BGR2GRAY);
  auto orb = cv::ORB::create(300);
  std::vector<cv::KeyPoint> keypoints;
  cv::Mat descriptors;
  orb->detectAndCompute(grey, cv::noArray(), keypoints, descriptors);
  return descriptors;  // CV_8U, 32 bytes per row (or empty)
}

cv::Mat unpackBits(const cv::Mat& packed) {
  cv::Mat out(packed.rows, packed.cols * 8, CV_32F);
  for (int r = 0; r < packed.rows; ++r)
    for (int c = 0; c < packed.cols; ++c)
      for (int b = 0; b < 8; ++b)
        out.at<float>(r, c * 8 + b) = float((packed.at<std::uint8_t>(r, c) >> b) & 1);
  return out;
}

cv::Mat packBits(const cv::Mat& bits) {
  cv::Mat out = cv::Mat::zeros(bits.rows, bits.cols / 8, CV_8U);
  for (int r = 0; r < bits.rows; ++r)
    for (int c = 0; c < out.cols; ++c) {
      std::uint8_t v = 0;
      for (int b = 0; b < 8; ++b)
        if (bits.at<float>(r, c * 8 + b) >= 0.5f) v = static_cast<std::uint8_t>(v | (1 << b));
      out.at<std::uint8_t>(r, c) = v;
    }
  return out;
}

/// Every frame is described at 320x240, whatever camera took it.
cv::Mat workingSize(const cv::Mat& bgr) {
  if (bgr.cols == 320 && bgr.rows == 240) return bgr;
  cv::Mat out;
  cv::resize(bgr, out, cv::Size(320, 240), 0, 0, cv::INTER_AREA);
  return out;
}

}  // namespace

std::vector<float> colourHistogram(const cv::Mat& bgr) {
  if (bgr.empty() || bgr.type() != CV_8UC3) throw std::invalid_argument("expected a BGR image");
  cv::Mat hsv;
  cv::cvtColor(bgr, hsv, cv::COLOR_BGR2HSV);
  const int hBins = 18, sBins = 4;
  std::vector<float> out;
  auto addRegion = [&](const cv::Rect& roi) {
    std::vector<float> h(static_cast<std::size_t>(hBins * sBins), 0.f);
    const cv::Mat region = hsv(roi);
    for (int y = 0; y < region.rows; ++y)
      for (int x = 0; x < region.cols; ++x) {
        const cv::Vec3b p = region.at<cv::Vec3b>(y, x);
        const int hb = std::min(hBins - 1, p[0] * hBins / 180);
        const int sb = std::min(sBins - 1, p[1] * sBins / 256);
        h[static_cast<std::size_t>(hb * sBins + sb)] += 1.f;
      }
    const float total = std::accumulate(h.begin(), h.end(), 0.f);
    for (float& x : h) x = std::sqrt(x / std::max(total, 1.f));  // Hellinger
    out.insert(out.end(), h.begin(), h.end());
  };
  addRegion({0, 0, bgr.cols, bgr.rows});
  const int hw = bgr.cols / 2, hh = bgr.rows / 2;
  for (int gy = 0; gy < 2; ++gy)
    for (int gx = 0; gx < 2; ++gx) addRegion({gx * hw, gy * hh, hw, hh});
  normalise(out);
  return out;
}

double similarity(const ImageDescriptor& a, const ImageDescriptor& b, double colourWeight) {
  const double c = cosine(a.colour, b.colour);
  if (a.words.empty() || b.words.empty()) return c;
  return colourWeight * c + (1 - colourWeight) * cosine(a.words, b.words);
}

ImageIndex::ImageIndex(const std::vector<cv::Mat>& frames, std::vector<std::string> keys, int words)
    : keys_(std::move(keys)) {
  if (frames.size() != keys_.size()) throw std::invalid_argument("one key per frame");
  cv::Mat all;
  for (const cv::Mat& f : frames) {
    const cv::Mat d = orbDescriptors(workingSize(f));
    if (!d.empty()) all.push_back(d);
  }
  if (all.rows >= words && words > 0) {
    cv::Mat labels, centres;
    cv::theRNG().state = 0x5eed;  // reproducible clustering
    cv::kmeans(unpackBits(all), words, labels,
               cv::TermCriteria(cv::TermCriteria::COUNT + cv::TermCriteria::EPS, 20, 1e-3), 2,
               cv::KMEANS_PP_CENTERS, centres);
    vocabulary_ = packBits(centres);
  }
  for (const cv::Mat& f : frames) descriptors_.push_back(describe(f));
}

ImageDescriptor ImageIndex::describe(const cv::Mat& input) const {
  const cv::Mat bgr = workingSize(input);
  ImageDescriptor out;
  out.colour = colourHistogram(bgr);
  if (vocabulary_.empty()) return out;
  out.words.assign(static_cast<std::size_t>(vocabulary_.rows), 0.f);
  const cv::Mat d = orbDescriptors(bgr);
  for (int r = 0; r < d.rows; ++r) {
    int best = 0;
    double bestDistance = 1e18;
    for (int w = 0; w < vocabulary_.rows; ++w) {
      const double dist = cv::norm(d.row(r), vocabulary_.row(w), cv::NORM_HAMMING);
      if (dist < bestDistance) bestDistance = dist, best = w;
    }
    out.words[static_cast<std::size_t>(best)] += 1.f;
  }
  for (float& x : out.words) x = std::sqrt(x);
  normalise(out.words);
  return out;
}

std::vector<std::pair<std::string, double>> ImageIndex::rank(const cv::Mat& bgr) const {
  const ImageDescriptor q = describe(bgr);
  std::vector<std::pair<std::string, double>> out;
  for (std::size_t i = 0; i < keys_.size(); ++i)
    out.emplace_back(keys_[i], similarity(q, descriptors_[i]));
  std::stable_sort(out.begin(), out.end(),
                   [](const auto& a, const auto& b) { return a.second > b.second; });
  return out;
}

}  // namespace rkg::executor::specify
