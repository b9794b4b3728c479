#include "common/util/status.h"

namespace lcerl {

std::string Status::ToString() const {
  const char* name = "OK";
  switch (code_) {
    case Code::kOk: return "OK";
    case Code::kInvalidArgument: name = "InvalidArgument"; break;
    case Code::kNotFound: name = "NotFound"; break;
    case Code::kCorruption: name = "Corruption"; break;
    case Code::kIOError: name = "IOError"; break;
    case Code::kUnavailable: name = "Unavailable"; break;
    case Code::kInternal: name = "Internal"; break;
    case Code::kCancelled: name = "Cancelled"; break;
    case Code::kDiverged: name = "Diverged"; break;
  }
  return std::string(name) + ": " + message_;
}

}  // namespace lcerl
