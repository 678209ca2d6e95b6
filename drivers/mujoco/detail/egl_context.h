// SPDX-License-Identifier: MIT
// An OpenGL context that needs no display: EGL on Mesa's surfaceless platform.
#pragma once

#include <string>

namespace rkg::drivers::mujoco::detail {

/// One desktop-OpenGL context without a surface (MuJoCo renders into its own framebuffer).
/// Current on one thread at a time: `Current` makes it current and releases it.
class EglContext {
 public:
  /// Throws std::runtime_error naming the EGL step that failed.
  EglContext();
  ~EglContext();
  EglContext(const EglContext&) = delete;
  EglContext& operator=(const EglContext&) = delete;

  class Current {
   public:
    explicit Current(EglContext& c);
    ~Current();
    Current(const Current&) = delete;
    Current& operator=(const Current&) = delete;

   private:
    EglContext& c_;
  };

  /// The GL renderer's name (e.g. "llvmpipe ..."), for logs; only while current.
  static std::string renderer();

 private:
  void* display_ = nullptr;
  void* context_ = nullptr;
};

}  // namespace rkg::drivers::mujoco::detail
