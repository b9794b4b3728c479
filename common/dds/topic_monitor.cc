#include "common/dds/topic_monitor.h"

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <fastrtps/types/DynamicDataFactory.h>
#include <fastrtps/types/DynamicPubSubType.h>
#include <fastrtps/types/DynamicType.h>

#include <spdlog/spdlog.h>

#include <condition_variable>
#include <sstream>

#include "common/dds/guarded_type_support.h"
#include "common/dds/topics.h"

namespace lcerl::dds {
namespace fdds = eprosima::fastdds::dds;
namespace types = eprosima::fastrtps::types;
namespace rtps = eprosima::fastrtps::rtps;

namespace {

template <typename T>
std::string ToText(const T& value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

class SampleListener : public fdds::DataReaderListener {
 public:
  SampleListener(types::DynamicType_ptr type, TopicMonitor::SampleCallback callback)
      : type_(std::move(type)), callback_(std::move(callback)), pubsub_(type_) {
    sample_ = types::DynamicDataFactory::get_instance()->create_data(type_);
  }
  ~SampleListener() override { types::DynamicDataFactory::get_instance()->delete_data(sample_); }
  void on_subscription_matched(fdds::DataReader*, const fdds::SubscriptionMatchedStatus& status) override {
    spdlog::debug("monitor reader matched {} writer(s)", status.current_count);
  }
  void on_requested_incompatible_qos(fdds::DataReader*, const fdds::RequestedIncompatibleQosStatus& s) override {
    spdlog::warn("monitor reader: incompatible QoS (policy {})", s.last_policy_id);
  }
  void on_data_available(fdds::DataReader* reader) override {
    fdds::SampleInfo info;
    while (reader->take_next_sample(sample_, &info) == ReturnCode_t::RETCODE_OK) {
      if (!info.valid_data) continue;
      const uint32_t bytes = pubsub_.getSerializedSizeProvider(sample_)();
      callback_(sample_, type_, bytes);
    }
  }

 private:
  types::DynamicType_ptr type_;
  TopicMonitor::SampleCallback callback_;
  types::DynamicPubSubType pubsub_;  // only for the size of a sample
  types::DynamicData* sample_ = nullptr;
};

}  // namespace

class TopicMonitor::Impl : public fdds::DomainParticipantListener {
 public:
  ~Impl() override {
    if (participant_ == nullptr) return;
    participant_->set_listener(nullptr);
    participant_->delete_contained_entities();
    fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
  }

  Status Start(ParticipantOptions options) {
    options.role = "topics";
    options.observer = true;
    // Reuse the one participant recipe, then attach this listener (it needs the discovery callbacks).
    auto base = Participant::Create(options);
    if (!base.ok()) return base.status();
    // The listener must be set on a participant we own for its lifetime: make ours from the same QoS.
    fdds::DomainParticipantQos qos;
    (*base)->raw()->get_qos(qos);
    base->reset();
    // Without data_on_readers in the mask: a participant listener would otherwise take every sample
    // before the readers' own on_data_available sees it.
    participant_ = fdds::DomainParticipantFactory::get_instance()->create_participant(
        options.domain, qos, this, fdds::StatusMask::all() >> fdds::StatusMask::data_on_readers());
    if (participant_ == nullptr) return Status::Unavailable("monitor participant could not be created");
    self_prefix_ = ToText(participant_->guid().guidPrefix);
    subscriber_ = participant_->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
    return subscriber_ ? Status::OK() : Status::Unavailable("monitor subscriber could not be created");
  }

  void on_participant_discovery(fdds::DomainParticipant*, rtps::ParticipantDiscoveryInfo&& info) override {
    const std::string prefix = ToText(info.info.m_guid.guidPrefix);
    std::lock_guard<std::mutex> lock(mu_);
    if (info.status == rtps::ParticipantDiscoveryInfo::REMOVED_PARTICIPANT ||
        info.status == rtps::ParticipantDiscoveryInfo::DROPPED_PARTICIPANT) {
      participants_.erase(prefix);
      return;
    }
    ParticipantEntry& p = participants_[prefix];
    p.guid_prefix = prefix;
    p.name = info.info.m_participantName.to_string();
    for (auto property : info.info.m_properties) {
      const std::string key = property.first(), value = property.second();
      if (key == kRoleProperty) p.role = value;
      else if (key == kHostProperty) p.host = value;
      else if (key == kProcessProperty) p.process = value;
    }
  }

  void on_publisher_discovery(fdds::DomainParticipant*, rtps::WriterDiscoveryInfo&& info) override {
    Track(info.info.topicName().to_string(), info.info.typeName().to_string(), ToText(info.info.guid()),
          info.status == rtps::WriterDiscoveryInfo::REMOVED_WRITER, /*writer=*/true);
  }

  void on_subscriber_discovery(fdds::DomainParticipant*, rtps::ReaderDiscoveryInfo&& info) override {
    Track(info.info.topicName().to_string(), info.info.typeName().to_string(), ToText(info.info.guid()),
          info.status == rtps::ReaderDiscoveryInfo::REMOVED_READER, /*writer=*/false);
  }

  // Our types are flat (idl/lcerl.idl), so each writer's discovery data carries a complete TypeObject that
  // Fast DDS builds into a DynamicType here, without the TypeLookup service.
  void on_type_discovery(fdds::DomainParticipant*, const rtps::SampleIdentity&, const eprosima::fastrtps::string_255& topic,
                         const types::TypeIdentifier*, const types::TypeObject*, types::DynamicType_ptr type) override {
    if (type && !topic.to_string().empty()) StoreType(topic.to_string(), type);
  }

  void StoreType(const std::string& topic, types::DynamicType_ptr type) {
    std::lock_guard<std::mutex> lock(mu_);
    discovered_types_.emplace(topic, type);
    cv_.notify_all();
  }

  void Track(const std::string& topic, const std::string& type, const std::string& guid, bool removed, bool writer) {
    std::lock_guard<std::mutex> lock(mu_);
    if (guid.rfind(self_prefix_, 0) == 0) return;  // our own readers
    TopicEntry& t = topics_[topic];
    t.name = topic;
    t.type_name = type;
    auto& set = writer ? t.writers : t.readers;
    if (removed) set.erase(guid);
    else set.insert(guid);
  }

  Status Subscribe(const std::string& topic, SampleCallback callback, std::chrono::milliseconds timeout) {
    types::DynamicType_ptr type;
    {
      std::unique_lock<std::mutex> lock(mu_);
      if (!cv_.wait_for(lock, timeout, [&] { return discovered_types_.count(topic) > 0; }))
        return Status::NotFound("no writer with type information on topic '" + topic + "' within " +
                                std::to_string(timeout.count()) + " ms (is anything publishing it on this domain?)");
      type = discovered_types_[topic];
    }
    auto* pubsub = new GuardedPubSubType<types::DynamicPubSubType>(type);
    // A dynamic reader announcing its own type information failed to match (dds-notes): let the writer's win.
    pubsub->auto_fill_type_information(false);
    pubsub->auto_fill_type_object(false);
    fdds::TypeSupport support(pubsub);
    if (support.register_type(participant_) != ReturnCode_t::RETCODE_OK)
      return Status::Internal("could not register discovered type " + type->get_name());
    fdds::Topic* t = participant_->create_topic(topic, support.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
    if (t == nullptr) return Status::Internal("could not create topic " + topic);
    // Our topics: the reader QoS of their kind, best effort for streams. Others: best effort, volatile.
    fdds::DataReaderQos qos = ReaderQos(TopicKind::kStatus);
    for (const TopicInfo& info : AllTopics())
      if (info.name == topic && info.kind != TopicKind::kStream) qos = ReaderQos(info.kind);
    listeners_.push_back(std::make_unique<SampleListener>(type, std::move(callback)));
    if (subscriber_->create_datareader(t, qos, listeners_.back().get()) == nullptr)
      return Status::Internal("could not create a reader on " + topic);
    return Status::OK();
  }

  mutable std::mutex mu_;
  std::condition_variable cv_;
  std::map<std::string, ParticipantEntry> participants_;
  std::map<std::string, TopicEntry> topics_;
  std::map<std::string, types::DynamicType_ptr> discovered_types_;
  std::vector<std::unique_ptr<SampleListener>> listeners_;
  std::string self_prefix_;
  fdds::DomainParticipant* participant_ = nullptr;
  fdds::Subscriber* subscriber_ = nullptr;
};

StatusOr<std::unique_ptr<TopicMonitor>> TopicMonitor::Create(ParticipantOptions options) {
  auto impl = std::make_unique<Impl>();
  if (Status s = impl->Start(std::move(options)); !s.ok()) return s;
  return std::unique_ptr<TopicMonitor>(new TopicMonitor(std::move(impl)));
}

TopicMonitor::TopicMonitor(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
TopicMonitor::~TopicMonitor() = default;

std::vector<ParticipantEntry> TopicMonitor::Participants() const {
  std::lock_guard<std::mutex> lock(impl_->mu_);
  std::vector<ParticipantEntry> out;
  for (const auto& [prefix, p] : impl_->participants_)
    if (prefix != impl_->self_prefix_) out.push_back(p);
  return out;
}

std::vector<TopicEntry> TopicMonitor::Topics() const {
  std::lock_guard<std::mutex> lock(impl_->mu_);
  std::vector<TopicEntry> out;
  for (const auto& [name, t] : impl_->topics_)
    if (!t.writers.empty() || !t.readers.empty()) out.push_back(t);
  return out;
}

Status TopicMonitor::Subscribe(const std::string& topic, SampleCallback callback, std::chrono::milliseconds timeout) {
  return impl_->Subscribe(topic, std::move(callback), timeout);
}

}  // namespace lcerl::dds
