// TopicMonitor: a passive observer of a DDS domain, the engine of `lcerl-topics`. It records every
// participant (name, role, host, process from the lcerl.* properties), every topic with its type name and its
// writer/reader counts, and can subscribe to any topic without compiled-in types, decoding samples from the
// type information that writers publish (fastddsgen -typeobject).
//
// Subscriptions to our own stream topics are best effort, so that a monitor never back-pressures the run.
// Thread safety: all methods may be called from any thread; sample callbacks run on a Fast DDS thread.
#pragma once

#include <fastrtps/types/DynamicData.h>
#include <fastrtps/types/DynamicTypePtr.h>

#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <vector>

#include "common/dds/participant.h"
#include "common/util/status.h"

namespace lcerl::dds {

struct ParticipantEntry {
  std::string guid_prefix;
  std::string name;
  std::string role, host, process;  // empty for participants that are not lcerl's
};

struct TopicEntry {
  std::string name;
  std::string type_name;
  std::set<std::string> writers;  // endpoint GUIDs
  std::set<std::string> readers;
};

class TopicMonitor {
 public:
  // Called once per received sample: the decoded sample, its type, and its serialized size in bytes.
  using SampleCallback = std::function<void(eprosima::fastrtps::types::DynamicData* sample,
                                            const eprosima::fastrtps::types::DynamicType_ptr& type,
                                            uint32_t serialized_bytes)>;

  // options.role is forced to "topics"; with a discovery server the monitor joins as a SUPER_CLIENT.
  static StatusOr<std::unique_ptr<TopicMonitor>> Create(ParticipantOptions options);
  ~TopicMonitor();

  std::vector<ParticipantEntry> Participants() const;  // other participants, not the monitor itself
  std::vector<TopicEntry> Topics() const;

  // Subscribes to topic once a writer's type information for it has been seen (waits up to timeout).
  // NotFound if no writer with type information appeared in time.
  Status Subscribe(const std::string& topic, SampleCallback callback, std::chrono::milliseconds timeout);

 private:
  class Impl;
  explicit TopicMonitor(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace lcerl::dds
