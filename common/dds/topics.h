// The topics of lcerl: name, message type and QoS kind, as one table (docs/topics.md describes each).
// A role names a topic by its TopicId; the QoS follows from the topic's kind (measured in dds-notes.md):
//   kWeights     reliable, transient-local, keep-last 1: a late joiner gets the current actor at once.
//   kStream      reliable, keep-all within bounded resource limits; a full history blocks the writer up to
//                kStreamBlockingMs, then Write() returns Unavailable: back-pressure, never unbounded queues.
//   kCommand     reliable, keep-last 64, with a 3 s liveliness lease so that dead writers are noticed.
//   kStatus      best effort, keep-last 1: status and heartbeats, about 1 Hz.
#pragma once

#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>

#include <string_view>
#include <vector>

namespace lcerl::dds {

enum class TopicKind { kWeights, kStream, kCommand, kStatus };

enum class TopicId {
  kWeights,             // ActorWeights: the learner's RL actor
  kActors,              // ActorWeights: SGD children and other actors sent on request
  kTransitions,         // TransitionBatch: workers -> learner
  kTasks,               // Task: coordinator -> workers
  kTaskResults,         // TaskResult: workers -> coordinator
  kStateRequests,       // StateSampleRequest: coordinator -> learner
  kStateReplies,        // StateSampleReply: learner -> coordinator
  kSgdRequests,         // SgdChildRequest: coordinator -> learner
  kLearnerCommands,     // LearnerCommand: coordinator -> learner (lockstep order)
  kLearnerReports,      // LearnerReport: learner -> coordinator
  kControl,             // RunControl: anyone -> all
  kLearnerStatus,       // LearnerStatus
  kWorkerStatus,        // WorkerStatus
  kCoordinatorStatus,   // CoordinatorStatus
};

struct TopicInfo {
  TopicId id;
  std::string_view name;       // DDS topic name, all under "lcerl/"
  std::string_view type_name;  // IDL type
  TopicKind kind;
};

const std::vector<TopicInfo>& AllTopics();
const TopicInfo& Info(TopicId id);

// How long a full kStream history blocks Write() before it reports back-pressure.
inline constexpr int kStreamBlockingMs = 200;
// Samples a kStream reader or writer holds at most (x a 64-transition batch: about 1 MB of Walker2d data).
inline constexpr int kStreamHistorySamples = 256;

eprosima::fastdds::dds::DataWriterQos WriterQos(TopicKind kind);
eprosima::fastdds::dds::DataReaderQos ReaderQos(TopicKind kind);

}  // namespace lcerl::dds
