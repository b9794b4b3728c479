// TopicWriter<Msg> / TopicReader<Msg>: typed endpoints on one of lcerl's topics, with the topic's QoS kind
// (topics.h). Role code uses only these, never raw Fast DDS entities.
//
// A reader filters before its callback sees anything: samples of another run_id are dropped and counted
// (rejected_other_run), samples that fail Validate() are dropped, counted (rejected_malformed) and logged
// (rate-limited); the reader keeps working. The callback runs on a Fast DDS listener thread, one sample at a
// time, in arrival order per writer; it must not block for long. The sample reference is valid only during
// the call.
//
// Thread safety: Write() may be called from several threads; counters may be read from any thread.
// Destroy endpoints before their Participant.
#pragma once

#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <spdlog/spdlog.h>

#include <atomic>
#include <chrono>
#include <functional>
#include <memory>
#include <string>
#include <thread>

#include "common/dds/message_types.h"
#include "common/dds/participant.h"
#include "common/dds/topics.h"
#include "common/dds/validate.h"
#include "common/util/status.h"

namespace lcerl::dds {

// The type support of Msg as lcerl announces it: with its TypeObject (lcerl-topics builds its dynamic types from
// it) but without XTypes 1.3 TypeInformation, whose encoding in Fast DDS 2.9 other vendors reject: Cyclone DDS
// 0.10 drops every such writer's discovery data as "pid 75 (TYPE_INFORMATION) invalid" (docs/topics.md).
template <typename Msg>
eprosima::fastdds::dds::TypeSupport TypeSupportOf() {
  auto* type = new typename PubSubTypeOf<Msg>::type();
  type->auto_fill_type_information(false);
  type->auto_fill_type_object(true);
  return eprosima::fastdds::dds::TypeSupport(type);
}

// Why a writer or reader was not made: under DDS Security, most likely this identity's permissions.
inline Status NotCreated(const char* what, std::string_view topic, const Participant& participant) {
  std::string message = "DDS " + std::string(what) + " for " + std::string(topic) + " not created";
  if (!participant.options().security_dir.empty())
    message += " (DDS Security: this identity's permissions.xml does not allow it, under " +
               participant.options().security_dir + ")";
  return Status::Internal(std::move(message));
}

// Polls cond every millisecond until it holds or timeout passes; returns cond().
bool WaitUntil(const std::function<bool()>& cond, std::chrono::milliseconds timeout);

template <typename Msg>
class TopicWriter {
 public:
  static StatusOr<std::unique_ptr<TopicWriter>> Create(Participant& participant, TopicId id) {
    const TopicInfo& info = Info(id);
    auto topic = participant.Topic(std::string(info.name),
                                   TypeSupportOf<Msg>());
    if (!topic.ok()) return topic.status();
    std::unique_ptr<TopicWriter> self(new TopicWriter(participant, info));
    self->writer_ = participant.publisher()->create_datawriter(*topic, WriterQos(info.kind));
    if (self->writer_ == nullptr) return NotCreated("writer", info.name, participant);
    return self;
  }
  ~TopicWriter() {
    if (writer_ != nullptr) participant_.publisher()->delete_datawriter(writer_);  // null: Create() failed
  }

  // OK, or Unavailable when a reliable history stayed full past its blocking time (back-pressure: the caller
  // retries later or slows down; nothing was sent).
  Status Write(const Msg& sample) {
    if (writer_->write(const_cast<Msg*>(&sample))) return Status::OK();
    return Status::Unavailable("DDS write on " + std::string(info_.name) + " timed out (back-pressure)");
  }

  // For samples that the next one supersedes (kStatus topics: heartbeats and status at about 1 Hz): a write that
  // fails is dropped, not retried, since a newer sample follows within a second.
  void WriteBestEffort(const Msg& sample) { (void)Write(sample); }

  // Writes until accepted: Unavailable is back-pressure (and, in Fast DDS 2.9, sometimes reported although the
  // history just emptied), so it means "retry", never "drop". false only when stop() turned true first.
  bool WriteRetrying(const Msg& sample, const std::function<bool()>& stop) {
    while (!Write(sample).ok()) {
      if (stop()) return false;
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    return true;
  }

  int matched_readers() const {
    eprosima::fastdds::dds::PublicationMatchedStatus status;
    writer_->get_publication_matched_status(status);
    return status.current_count;
  }
  bool WaitForReaders(int count, std::chrono::milliseconds timeout) const {
    return WaitUntil([&] { return matched_readers() >= count; }, timeout);
  }
  // Waits until every matched reliable reader acknowledged everything written; false on timeout.
  bool WaitForAcknowledgments(std::chrono::milliseconds timeout) {
    const auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(timeout).count();
    return writer_->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(
               static_cast<int32_t>(ns / 1'000'000'000), static_cast<uint32_t>(ns % 1'000'000'000))) ==
           ReturnCode_t::RETCODE_OK;
  }
  const TopicInfo& info() const { return info_; }

 private:
  TopicWriter(Participant& participant, const TopicInfo& info) : participant_(participant), info_(info) {}
  Participant& participant_;
  const TopicInfo& info_;
  eprosima::fastdds::dds::DataWriter* writer_ = nullptr;
};

template <typename Msg>
class TopicReader {
 public:
  using Callback = std::function<void(const Msg&)>;

  // run_id: accept only samples of this run; empty accepts every run (monitors, tests).
  static StatusOr<std::unique_ptr<TopicReader>> Create(Participant& participant, TopicId id, std::string run_id,
                                                       Callback callback) {
    const TopicInfo& info = Info(id);
    auto topic = participant.Topic(std::string(info.name),
                                   TypeSupportOf<Msg>());
    if (!topic.ok()) return topic.status();
    std::unique_ptr<TopicReader> self(new TopicReader(participant, info, std::move(run_id), std::move(callback)));
    self->reader_ = participant.subscriber()->create_datareader(*topic, ReaderQos(info.kind), &self->listener_);
    if (self->reader_ == nullptr) return NotCreated("reader", info.name, participant);
    return self;
  }
  ~TopicReader() {
    if (reader_ == nullptr) return;  // Create() failed
    reader_->set_listener(nullptr);
    participant_.subscriber()->delete_datareader(reader_);
  }

  uint64_t accepted() const { return accepted_.load(); }
  uint64_t rejected_other_run() const { return rejected_other_run_.load(); }
  uint64_t rejected_malformed() const { return rejected_malformed_.load(); }
  int matched_writers() const { return matched_writers_.load(); }
  bool WaitForWriters(int count, std::chrono::milliseconds timeout) const {
    return WaitUntil([&] { return matched_writers() >= count; }, timeout);
  }
  const TopicInfo& info() const { return info_; }

 private:
  class Listener : public eprosima::fastdds::dds::DataReaderListener {
   public:
    explicit Listener(TopicReader* owner) : owner_(owner) {}
    void on_data_available(eprosima::fastdds::dds::DataReader* reader) override { owner_->Drain(reader); }
    void on_subscription_matched(eprosima::fastdds::dds::DataReader*,
                                 const eprosima::fastdds::dds::SubscriptionMatchedStatus& status) override {
      owner_->matched_writers_.store(status.current_count);
    }

   private:
    TopicReader* owner_;
  };

  TopicReader(Participant& participant, const TopicInfo& info, std::string run_id, Callback callback)
      : participant_(participant), info_(info), run_id_(std::move(run_id)), callback_(std::move(callback)),
        listener_(this) {}

  void Drain(eprosima::fastdds::dds::DataReader* reader) {
    eprosima::fastdds::dds::SampleInfo sample_info;
    while (reader->take_next_sample(&sample_, &sample_info) == ReturnCode_t::RETCODE_OK) {
      if (!sample_info.valid_data) continue;
      if (!run_id_.empty() && sample_.run_id() != run_id_) {
        if (rejected_other_run_.fetch_add(1) % 1000 == 0)
          spdlog::warn("{}: ignoring sample of run '{}' (this run is '{}')", info_.name, sample_.run_id(), run_id_);
        continue;
      }
      if (Status s = Validate(sample_); !s.ok()) {
        if (rejected_malformed_.fetch_add(1) % 100 == 0)
          spdlog::error("{}: rejected malformed sample: {}", info_.name, s.message());
        continue;
      }
      accepted_.fetch_add(1);
      callback_(sample_);
    }
  }

  Participant& participant_;
  const TopicInfo& info_;
  const std::string run_id_;
  Callback callback_;
  Listener listener_;
  Msg sample_;  // reused: its vectors keep their capacity between samples
  eprosima::fastdds::dds::DataReader* reader_ = nullptr;
  std::atomic<uint64_t> accepted_{0}, rejected_other_run_{0}, rejected_malformed_{0};
  std::atomic<int> matched_writers_{0};
};

}  // namespace lcerl::dds
