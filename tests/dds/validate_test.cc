// Sample validation without DDS: each malformation is caught and named.
#include "common/dds/validate.h"

#include <gtest/gtest.h>

#include <cmath>

#include "common/dds/demo_samples.h"

namespace lcerl::dds {
namespace {

void ExpectRejected(const Status& s, const std::string& names) {
  EXPECT_FALSE(s.ok());
  EXPECT_NE(s.message().find(names), std::string::npos) << s.message();
}

TEST(ValidateTest, DemoSamplesAreValid) {
  for (uint64_t i = 0; i < 3; ++i) {
    EXPECT_TRUE(Validate(DemoActorWeights("r", i)).ok());
    EXPECT_TRUE(Validate(DemoTransitionBatch("r", i)).ok());
    EXPECT_TRUE(Validate(DemoTask("r", i)).ok()) << Validate(DemoTask("r", i)).message();
    EXPECT_TRUE(Validate(DemoTaskResult("r", i)).ok());
    EXPECT_TRUE(Validate(DemoStateSampleRequest("r", i)).ok());
    EXPECT_TRUE(Validate(DemoStateSampleReply("r", i)).ok());
    EXPECT_TRUE(Validate(DemoRunControl("r", i)).ok());
  }
}

TEST(ValidateTest, ParameterCountMustMatchLayerSizes) {
  EXPECT_EQ(ParameterCount({17, 256, 256, 6}), 71942u);
  auto m = DemoActorWeights("r", 0, {3, 4, 2});
  m.parameters().push_back(0.f);
  ExpectRejected(Validate(m), "ActorWeights.parameters");
  auto nan = DemoActorWeights("r", 0, {3, 4, 2});
  nan.parameters()[5] = std::nanf("");
  ExpectRejected(Validate(nan), "NaN");
  auto origin = DemoActorWeights("r", 0, {3, 4, 2});
  origin.origin("MAGIC");
  ExpectRejected(Validate(origin), "origin");
}

TEST(ValidateTest, TransitionSizesAndValues) {
  auto obs = DemoTransitionBatch("r", 0, 4);
  obs.obs().resize(obs.obs().size() - 1);
  ExpectRejected(Validate(obs), "TransitionBatch.obs");
  auto next = DemoTransitionBatch("r", 0, 4);
  next.next_obs().push_back(1.f);
  ExpectRejected(Validate(next), "next_obs");
  auto actions = DemoTransitionBatch("r", 0, 4);
  actions.act_dim(5);
  ExpectRejected(Validate(actions), "actions");
  auto flags = DemoTransitionBatch("r", 0, 4);
  flags.terminated().pop_back();
  ExpectRejected(Validate(flags), "terminated");
  auto inf = DemoTransitionBatch("r", 0, 4);
  inf.obs()[0] = INFINITY;
  ExpectRejected(Validate(inf), "NaN or Inf");
}

TEST(ValidateTest, TaskStatesAndEnumerations) {
  auto states = DemoTask("r", 0);
  states.state_count(states.state_count() + 1);
  ExpectRejected(Validate(states), "Task.states");
  auto kind = DemoTask("r", 0);
  kind.kind("DANCE");
  ExpectRejected(Validate(kind), "Task.kind");
  auto actor = DemoTask("r", 0);
  actor.actor_parameters().pop_back();
  ExpectRejected(Validate(actor), "Task.actor_parameters");
  auto request = DemoStateSampleRequest("r", 0);
  request.source("ELSEWHERE");
  ExpectRejected(Validate(request), "source");
  auto reply = DemoStateSampleReply("r", 0);
  reply.count(reply.count() + 1);
  ExpectRejected(Validate(reply), "StateSampleReply.states");
  auto result = DemoTaskResult("r", 0);
  result.fitness(NAN);
  ExpectRejected(Validate(result), "fitness");
}

// Found by dds_sample_fuzz: a string with a NUL byte passed, and came back as another sample once re-serialized
// (Fast CDR writes a string up to its first NUL).
TEST(ValidateTest, TextFieldsWithANulByteAreRefusedNamingTheField) {
  const std::string with_nul("sensitivity\0states", 18);
  auto request = DemoStateSampleRequest("r", 0);
  request.stream(with_nul);
  ExpectRejected(Validate(request), "StateSampleRequest.stream holds a NUL byte");
  auto batch = DemoTransitionBatch("r", 0, 4);
  batch.worker_id(with_nul);
  ExpectRejected(Validate(batch), "TransitionBatch.worker_id");
  auto status = DemoWorkerStatus("r", 0);
  status.host(with_nul);
  ExpectRejected(Validate(status), "WorkerStatus.host");
  auto failure = DemoTaskResult("r", 0);
  failure.ok(false);
  failure.error(with_nul);
  ExpectRejected(Validate(failure), "TaskResult.error");  // checked before a failure report's early accept
  auto control = DemoRunControl(std::string("run\0x", 5), 0);
  ExpectRejected(Validate(control), "RunControl.run_id");
  EXPECT_TRUE(Validate(DemoWorkerStatus("r", 0)).ok());
  EXPECT_TRUE(Validate(DemoLearnerStatus("r", 0)).ok());
  EXPECT_TRUE(Validate(DemoCoordinatorStatus("r", 0)).ok());
  EXPECT_TRUE(Validate(DemoLearnerReport("r", 0)).ok());
  EXPECT_TRUE(Validate(DemoLearnerCommand("r", 0)).ok());
  EXPECT_TRUE(Validate(DemoSgdChildRequest("r", 0)).ok());
}

// Layer sizes beyond nn::MlpShape's limits are refused before their parameter count can wrap around.
TEST(ValidateTest, HugeLayerSizesAreRefused) {
  auto wide = DemoActorWeights("r", 0, {3, 4, 2});
  wide.layer_sizes()[1] = 0xFFFFFFFFu;
  ExpectRejected(Validate(wide), "above");
  auto deep = DemoActorWeights("r", 0, {3, 4, 2});
  deep.layer_sizes().assign(2000, 2);
  ExpectRejected(Validate(deep), "at most");
}

}  // namespace
}  // namespace lcerl::dds
