// Writes the seed corpus of dds_sample_fuzz: one valid sample of every topic type (common/dds/demo_samples.h,
// small sizes), as its selector byte followed by the CDR payload a reader receives.
//   build/bin/tests/make_dds_corpus tests/fuzz/corpus/dds_sample_fuzz
#include <cstdio>
#include <fstream>
#include <string>

#include "common/dds/demo_samples.h"
#include "idl/lcerlPubSubTypes.h"

namespace {

int written = 0;

template <typename PubSubType>
void Write(const std::string& dir, int selector, const std::string& name, typename PubSubType::type sample) {
  PubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&sample)());
  if (!type.serialize(&sample, &payload)) {
    std::fprintf(stderr, "%s: does not serialize\n", name.c_str());
    return;
  }
  std::ofstream out(dir + "/" + name, std::ios::binary);
  out.put(static_cast<char>(selector));
  out.write(reinterpret_cast<const char*>(payload.data), payload.length);
  written += static_cast<bool>(out);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) return std::fprintf(stderr, "usage: make_dds_corpus DIR\n"), 2;
  const std::string dir = argv[1], run = "run-fuzz";
  namespace dds = lcerl::dds;
  namespace msg = lcerl::msg;
  // The selector bytes are dds_sample_fuzz.cc's switch.
  Write<msg::ActorWeightsPubSubType>(dir, 0, "actor_weights", dds::DemoActorWeights(run, 1, {3, 4, 2}));
  Write<msg::TransitionBatchPubSubType>(dir, 1, "transition_batch", dds::DemoTransitionBatch(run, 1, 4, 3, 2));
  Write<msg::TaskPubSubType>(dir, 2, "task", dds::DemoTask(run, 1));
  Write<msg::TaskResultPubSubType>(dir, 3, "task_result", dds::DemoTaskResult(run, 1));
  Write<msg::StateSampleRequestPubSubType>(dir, 4, "state_sample_request", dds::DemoStateSampleRequest(run, 1));
  Write<msg::StateSampleReplyPubSubType>(dir, 5, "state_sample_reply", dds::DemoStateSampleReply(run, 1));
  Write<msg::SgdChildRequestPubSubType>(dir, 6, "sgd_child_request", dds::DemoSgdChildRequest(run, 1));
  Write<msg::LearnerCommandPubSubType>(dir, 7, "learner_command", dds::DemoLearnerCommand(run, 1));
  Write<msg::LearnerReportPubSubType>(dir, 8, "learner_report", dds::DemoLearnerReport(run, 1));
  Write<msg::RunControlPubSubType>(dir, 9, "run_control", dds::DemoRunControl(run, 1));
  Write<msg::LearnerStatusPubSubType>(dir, 10, "learner_status", dds::DemoLearnerStatus(run, 1));
  Write<msg::WorkerStatusPubSubType>(dir, 11, "worker_status", dds::DemoWorkerStatus(run, 1));
  Write<msg::CoordinatorStatusPubSubType>(dir, 12, "coordinator_status", dds::DemoCoordinatorStatus(run, 1));
  std::printf("%d seeds written to %s\n", written, dir.c_str());
  return written == 13 ? 0 : 1;
}
