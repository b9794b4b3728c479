// One named scalar of a metrics batch, e.g. {"eval/rl_return", 1234.5}. Tags are "<group>/<name>": TensorBoard
// groups charts by the part before the first '/'.
#pragma once

#include <string>

namespace lcerl::io {

struct Scalar {
  std::string tag;
  double value = 0;  // tfevents stores it as float32; the CSV keeps all 17 digits
};

}  // namespace lcerl::io
