#include "common/dds/topics.h"

#include <stdexcept>

namespace lcerl::dds {
namespace fdds = eprosima::fastdds::dds;

const std::vector<TopicInfo>& AllTopics() {
  static const std::vector<TopicInfo> topics = {
      {TopicId::kWeights, "lcerl/weights", "lcerl::msg::ActorWeights", TopicKind::kWeights},
      {TopicId::kActors, "lcerl/actors", "lcerl::msg::ActorWeights", TopicKind::kCommand},
      {TopicId::kTransitions, "lcerl/transitions", "lcerl::msg::TransitionBatch", TopicKind::kStream},
      {TopicId::kTasks, "lcerl/tasks", "lcerl::msg::Task", TopicKind::kCommand},
      {TopicId::kTaskResults, "lcerl/task_results", "lcerl::msg::TaskResult", TopicKind::kCommand},
      {TopicId::kStateRequests, "lcerl/state_requests", "lcerl::msg::StateSampleRequest", TopicKind::kCommand},
      {TopicId::kStateReplies, "lcerl/state_replies", "lcerl::msg::StateSampleReply", TopicKind::kCommand},
      {TopicId::kSgdRequests, "lcerl/sgd_requests", "lcerl::msg::SgdChildRequest", TopicKind::kCommand},
      {TopicId::kLearnerCommands, "lcerl/learner_commands", "lcerl::msg::LearnerCommand", TopicKind::kCommand},
      {TopicId::kLearnerReports, "lcerl/learner_reports", "lcerl::msg::LearnerReport", TopicKind::kCommand},
      {TopicId::kControl, "lcerl/control", "lcerl::msg::RunControl", TopicKind::kCommand},
      {TopicId::kLearnerStatus, "lcerl/status/learner", "lcerl::msg::LearnerStatus", TopicKind::kStatus},
      {TopicId::kWorkerStatus, "lcerl/status/worker", "lcerl::msg::WorkerStatus", TopicKind::kStatus},
      {TopicId::kCoordinatorStatus, "lcerl/status/coordinator", "lcerl::msg::CoordinatorStatus",
       TopicKind::kStatus},
  };
  return topics;
}

const TopicInfo& Info(TopicId id) {
  for (const TopicInfo& t : AllTopics())
    if (t.id == id) return t;
  throw std::logic_error("TopicId missing from AllTopics()");  // a programming error, not input
}

namespace {

// Unbounded sequences: payloads are sized per sample, so a 300 KB actor and a 200 B status share one mechanism.
constexpr auto kMemoryPolicy = eprosima::fastrtps::rtps::PREALLOCATED_WITH_REALLOC_MEMORY_MODE;

// What writers and readers of one kind must agree on; applied to both so that they always match.
template <typename Qos>
void ApplyKind(TopicKind kind, Qos& qos) {
  qos.endpoint().history_memory_policy = kMemoryPolicy;
  const bool reliable = kind != TopicKind::kStatus;
  qos.reliability().kind = reliable ? fdds::RELIABLE_RELIABILITY_QOS : fdds::BEST_EFFORT_RELIABILITY_QOS;
  qos.durability().kind =
      kind == TopicKind::kWeights ? fdds::TRANSIENT_LOCAL_DURABILITY_QOS : fdds::VOLATILE_DURABILITY_QOS;
  switch (kind) {
    case TopicKind::kWeights:
    case TopicKind::kStatus:
      qos.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
      qos.history().depth = 1;
      break;
    case TopicKind::kStream:
      qos.history().kind = fdds::KEEP_ALL_HISTORY_QOS;
      qos.resource_limits().max_samples = kStreamHistorySamples;
      qos.resource_limits().allocated_samples = 16;
      break;
    case TopicKind::kCommand:
      qos.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
      qos.history().depth = 64;
      qos.liveliness().kind = fdds::AUTOMATIC_LIVELINESS_QOS;
      qos.liveliness().lease_duration = eprosima::fastrtps::Duration_t(3, 0);
      break;
  }
}

}  // namespace

fdds::DataWriterQos WriterQos(TopicKind kind) {
  fdds::DataWriterQos qos = fdds::DATAWRITER_QOS_DEFAULT;
  ApplyKind(kind, qos);
  auto& times = qos.reliable_writer_qos().times;
  switch (kind) {
    case TopicKind::kWeights:
      times.heartbeatPeriod = eprosima::fastrtps::Duration_t(0, 100'000'000);
      break;
    case TopicKind::kStream:
      qos.reliability().max_blocking_time = eprosima::fastrtps::Duration_t(0, kStreamBlockingMs * 1'000'000);
      times.heartbeatPeriod = eprosima::fastrtps::Duration_t(0, 20'000'000);
      times.nackResponseDelay = eprosima::fastrtps::Duration_t(0, 0);
      break;
    case TopicKind::kCommand:
      qos.liveliness().announcement_period = eprosima::fastrtps::Duration_t(1, 0);
      times.heartbeatPeriod = eprosima::fastrtps::Duration_t(0, 50'000'000);
      break;
    case TopicKind::kStatus:
      break;
  }
  return qos;
}

fdds::DataReaderQos ReaderQos(TopicKind kind) {
  fdds::DataReaderQos qos = fdds::DATAREADER_QOS_DEFAULT;
  ApplyKind(kind, qos);
  return qos;
}

}  // namespace lcerl::dds
