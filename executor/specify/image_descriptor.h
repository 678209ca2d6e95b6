// SPDX-License-Identifier: MIT
// A global image descriptor without a learned model: HSV colour histograms (whole frame and a
// 2x2 grid) plus an ORB bag of visual words, compared by cosine similarity.
#pragma once

#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace rkg::executor::specify {

/// The descriptor of one frame: two unit-length parts.
struct ImageDescriptor {
  std::vector<float> colour;  ///< Hellinger-normalised hue/saturation histograms
  std::vector<float> words;   ///< ORB visual-word histogram (empty without a vocabulary)
};

/// Weighted cosine similarity of two descriptors, in [0, 1] for these non-negative parts.
double similarity(const ImageDescriptor& a, const ImageDescriptor& b, double colourWeight = 0.6);

/// A visual vocabulary (binary ORB words, clustered from reference frames with a fixed seed)
/// and the descriptors of the reference frames.
class ImageIndex {
 public:
  /// Clusters the ORB descriptors of `frames` into `words` visual words and describes each.
  ImageIndex(const std::vector<cv::Mat>& frames, std::vector<std::string> keys, int words = 48);

  /// The descriptor of a BGR frame under this vocabulary (computed at 320x240).
  ImageDescriptor describe(const cv::Mat& bgr) const;
  /// (key, similarity) of every reference frame, most similar first.
  std::vector<std::pair<std::string, double>> rank(const cv::Mat& bgr) const;

  const std::vector<std::string>& keys() const { return keys_; }
  int vocabularySize() const { return vocabulary_.rows; }

 private:
  cv::Mat vocabulary_;  // CV_8U, one 32-byte binary word per row
  std::vector<std::string> keys_;
  std::vector<ImageDescriptor> descriptors_;
};

/// The colour part alone (no vocabulary needed).
std::vector<float> colourHistogram(const cv::Mat& bgr);

}  // namespace rkg::executor::specify
