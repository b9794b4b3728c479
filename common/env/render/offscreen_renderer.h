// OffscreenRenderer: pictures of a MuJoCo task's current state with MuJoCo's own renderer (mjv_/mjr_), in an
// OpenGL context that needs no display and no GPU: EGL on Mesa's surfaceless platform (drawn by llvmpipe on the
// CPU, or by the machine's GPU driver if Mesa has one; LIBGL_ALWAYS_SOFTWARE=1 forces llvmpipe). The camera tracks the task's torso (body 1) from the side; two lines of text can go in the top-left corner.
// The renderer keeps its own copy of the model (for its offscreen buffer size) and reads the env's data as-is:
// render after a step, before the next. Frames are RGB, 3 bytes a pixel, rows top to bottom.
// Use a renderer on one thread at a time (Render makes its GL context current on the calling thread); not copyable.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "common/env/env.h"
#include "common/util/status.h"

namespace lcerl::env {

struct RenderOptions {
  int width = 640;   // pixels; H.264 wants both even
  int height = 480;
  double camera_distance = 0;  // 0: from the model's extent (stat.extent), so every task fits
};

class OffscreenRenderer {
 public:
  // InvalidArgument for a task that is not a MuJoCo scene (MEMG-v0) or a size outside 16..4096; Unavailable
  // naming what failed when no EGL/OpenGL context can be made (e.g. Mesa's EGL is not installed).
  static StatusOr<std::unique_ptr<OffscreenRenderer>> Create(const Env& env, const RenderOptions& options);
  ~OffscreenRenderer();
  OffscreenRenderer(const OffscreenRenderer&) = delete;
  OffscreenRenderer& operator=(const OffscreenRenderer&) = delete;

  // The env's current state, with `text_left` / `text_right` as the corner's two columns ("" for none).
  // env must be the one Create saw (same model). rgb is resized to width * height * 3.
  Status Render(Env& env, const std::string& text_left, const std::string& text_right,
                std::vector<uint8_t>* rgb);

  int width() const;
  int height() const;

 private:
  struct Impl;
  explicit OffscreenRenderer(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace lcerl::env
