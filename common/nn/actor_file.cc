#include "common/nn/actor_file.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "common/nn/actor.pb.h"
#include "common/nn/flat_params.h"
#include "common/util/text.h"

namespace lcerl::nn {

std::string SerializeActor(const MlpShape& shape, const float* params) {
  proto::ActorFile file;
  file.set_layout_version(kFlatParamsLayoutVersion);
  for (int size : shape.sizes) file.add_layer_sizes(size);
  file.set_output_activation(shape.output == OutputActivation::kTanhScaled ? proto::ActorFile::TANH_SCALED
                                                                           : proto::ActorFile::LINEAR);
  file.set_max_action(shape.max_action);
  file.mutable_params()->Add(params, params + ParamCount(shape));
  return file.SerializeAsString();
}

StatusOr<ActorSnapshot> ParseActor(const std::string& bytes, const std::string& source_name) {
  proto::ActorFile file;
  if (!file.ParseFromString(bytes)) return Status::Corruption(source_name + ": not a valid actor file");
  // Every actor file has a layout version and layer sizes; a file with neither (empty, or cut before them) is not one.
  if (file.layout_version() == 0 && file.layer_sizes().empty()) {
    return Status::Corruption(source_name + ": truncated or not an actor file (" + std::to_string(bytes.size()) +
                              " bytes, no layout version or layer sizes)");
  }
  if (file.layout_version() != kFlatParamsLayoutVersion) {
    return Status::Corruption(source_name + ": parameter layout version " + std::to_string(file.layout_version()) +
                              ", expected " + std::to_string(kFlatParamsLayoutVersion));
  }
  ActorSnapshot actor;
  actor.shape.sizes.assign(file.layer_sizes().begin(), file.layer_sizes().end());
  actor.shape.output = file.output_activation() == proto::ActorFile::TANH_SCALED ? OutputActivation::kTanhScaled
                                                                                 : OutputActivation::kLinear;
  actor.shape.max_action = file.max_action();
  if (Status valid = actor.shape.Validate(); !valid.ok()) {
    return Status::Corruption(source_name + ": " + valid.message());
  }
  if (file.params_size() != ParamCount(actor.shape)) {
    return Status::Corruption(source_name + ": " + std::to_string(file.params_size()) + " parameters, the shape needs " +
                              std::to_string(ParamCount(actor.shape)) + " (truncated?)");
  }
  actor.params.assign(file.params().begin(), file.params().end());
  // An actor with a NaN or infinite parameter (a diverged run's) acts NaN or saturates: refuse it, naming one.
  for (size_t i = 0; i < actor.params.size(); ++i) {
    if (!std::isfinite(actor.params[i])) {
      return Status::Corruption(source_name + ": parameter " + std::to_string(i) + " of " +
                                std::to_string(actor.params.size()) + " is " + NumberText(actor.params[i]) +
                                " (a diverged actor?)");
    }
  }
  return actor;
}

Status SaveActor(const std::string& path, const MlpShape& shape, const float* params) {
  // Write to a temporary name and rename, so a crash never leaves a half-written actor under the final name.
  const std::string temporary = path + ".tmp";
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    if (!out) return Status::IOError(temporary + ": cannot open for writing");
    const std::string bytes = SerializeActor(shape, params);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    if (!out.flush()) return Status::IOError(temporary + ": write failed");
  }
  if (std::rename(temporary.c_str(), path.c_str()) != 0) return Status::IOError(path + ": rename failed");
  return Status::OK();
}

StatusOr<ActorSnapshot> LoadActor(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) return Status::IOError(path + ": a directory, not an actor file");
  std::ifstream in(path, std::ios::binary);
  if (!in) return Status::IOError(path + ": cannot open for reading");
  std::ostringstream bytes;
  bytes << in.rdbuf();
  if (in.bad()) return Status::IOError(path + ": read failed");
  return ParseActor(bytes.str(), path);
}

}  // namespace lcerl::nn
