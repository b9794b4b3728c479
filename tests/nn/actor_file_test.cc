#include "common/nn/actor_file.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>

#include "common/nn/actor.pb.h"
#include "common/nn/flat_params.h"
#include "common/nn/init.h"

namespace lcerl::nn {
namespace {

std::string TempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("lcerl_actor_test_" + name)).string();
}

void WriteBytes(const std::string& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
}

TEST(ActorFileTest, RoundTrip) {
  const MlpShape shape = ActorShape(11, 3, 0.4f, {64, 64});
  std::vector<float> params(ParamCount(shape));
  Rng rng(1);
  InitPyTorchDefault(shape, rng, params.data());
  const std::string path = TempPath("roundtrip.pb");
  ASSERT_TRUE(SaveActor(path, shape, params.data()).ok());
  StatusOr<ActorSnapshot> loaded = LoadActor(path);
  ASSERT_TRUE(loaded.ok()) << loaded.status().ToString();
  EXPECT_EQ(loaded->shape.sizes, shape.sizes);
  EXPECT_EQ(loaded->shape.output, OutputActivation::kTanhScaled);
  EXPECT_EQ(loaded->shape.max_action, 0.4f);
  EXPECT_EQ(loaded->params, params);
  std::remove(path.c_str());
}

TEST(ActorFileTest, CorruptAndTruncatedFilesAreCorruption) {
  const MlpShape shape = ActorShape(5, 2, 1.0f, {8});
  std::vector<float> params(ParamCount(shape), 0.5f);
  const std::string good = SerializeActor(shape, params.data());
  const std::string path = TempPath("corrupt.pb");

  WriteBytes(path, "\xff\xff\xff this is not a protobuf");
  StatusOr<ActorSnapshot> garbage = LoadActor(path);
  ASSERT_FALSE(garbage.ok());
  EXPECT_EQ(garbage.status().code(), Status::Code::kCorruption);
  EXPECT_NE(garbage.status().message().find(path), std::string::npos) << garbage.status().message();

  for (size_t keep : {good.size() - 1, good.size() / 2, size_t{3}}) {
    WriteBytes(path, good.substr(0, keep));
    StatusOr<ActorSnapshot> truncated = LoadActor(path);
    ASSERT_FALSE(truncated.ok()) << "kept " << keep << " bytes";
    EXPECT_EQ(truncated.status().code(), Status::Code::kCorruption);
    EXPECT_NE(truncated.status().message().find(path), std::string::npos);
  }
  std::remove(path.c_str());

  StatusOr<ActorSnapshot> missing = LoadActor(TempPath("does_not_exist.pb"));
  EXPECT_EQ(missing.status().code(), Status::Code::kIOError);
}

// What a user may hand `lcerl eval` by mistake: each is refused saying what it is, never evaluated.
TEST(ActorFileTest, EmptyFilesDirectoriesAndNonFiniteActorsAreRefusedSayingWhat) {
  const MlpShape shape = ActorShape(5, 2, 1.0f, {8});
  std::vector<float> params(ParamCount(shape), 0.5f);
  const std::string path = TempPath("odd.pb");
  auto expect_refused = [&](const std::string& bytes, const std::string& what) {
    WriteBytes(path, bytes);
    StatusOr<ActorSnapshot> loaded = LoadActor(path);
    ASSERT_FALSE(loaded.ok()) << what;
    EXPECT_EQ(loaded.status().code(), Status::Code::kCorruption);
    EXPECT_NE(loaded.status().message().find(what), std::string::npos) << loaded.status().message();
  };
  expect_refused("", "truncated or not an actor file");
  expect_refused(std::string("\x18\x01", 2), "truncated or not an actor file");  // output_activation only
  params[7] = std::nanf("");
  expect_refused(SerializeActor(shape, params.data()), "parameter 7 of");
  params[7] = -std::numeric_limits<float>::infinity();
  expect_refused(SerializeActor(shape, params.data()), "is -inf");
  params[7] = 0.5f;
  MlpShape infinite = shape;
  infinite.max_action = std::numeric_limits<float>::infinity();
  expect_refused(SerializeActor(infinite, params.data()), "max_action must be positive and finite");
  std::remove(path.c_str());

  const std::string dir = TempPath("actor_dir");
  std::filesystem::create_directories(dir);
  StatusOr<ActorSnapshot> directory = LoadActor(dir);
  EXPECT_EQ(directory.status().code(), Status::Code::kIOError);
  EXPECT_NE(directory.status().message().find("a directory"), std::string::npos) << directory.status().message();
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace lcerl::nn

namespace lcerl::nn {
namespace {

// Found by actor_fuzz: a file claiming a layer of 2^31 - 1 units overflowed ParamCount before the count check.
TEST(MlpShapeTest, WidthsAndDepthAreBoundedSoThatParamCountCannotOverflow) {
  MlpShape shape;
  shape.sizes = {11, std::numeric_limits<int>::max(), 3};
  Status wide = shape.Validate();
  EXPECT_FALSE(wide.ok());
  EXPECT_NE(wide.message().find("above the limit"), std::string::npos) << wide.message();
  shape.sizes = {11, kMaxMlpWidth, kMaxMlpWidth, 3};
  EXPECT_TRUE(shape.Validate().ok());
  EXPECT_EQ(ParamCount(shape), int64_t{kMaxMlpWidth} * 12 + int64_t{kMaxMlpWidth} * (kMaxMlpWidth + 1) +
                                   3 * (int64_t{kMaxMlpWidth} + 1));
  shape.sizes.assign(kMaxMlpLayers + 2, 4);
  Status deep = shape.Validate();
  EXPECT_FALSE(deep.ok());
  EXPECT_NE(deep.message().find("layers"), std::string::npos) << deep.message();

  proto::ActorFile file;
  file.set_layout_version(kFlatParamsLayoutVersion);
  for (int width : {11, std::numeric_limits<int>::max(), 3}) file.add_layer_sizes(width);
  file.set_output_activation(proto::ActorFile::TANH_SCALED);
  file.set_max_action(1.0f);
  auto parsed = ParseActor(file.SerializeAsString(), "huge.pb");
  EXPECT_EQ(parsed.status().code(), Status::Code::kCorruption);
  EXPECT_NE(parsed.status().message().find("huge.pb"), std::string::npos);
}

}  // namespace
}  // namespace lcerl::nn
