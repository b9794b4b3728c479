// Fuzz target: every DDS topic type through the code a reader runs: Fast DDS's CDR deserialization of the
// payload, then the sample validator (common/dds/validate.h). The first byte picks the type, the rest is the
// payload. A refused sample is refused with a message; an accepted one serializes and reads back to a sample that
// is accepted again.
#include <cstdint>
#include <cstring>
#include <string_view>

#include "common/dds/validate.h"
#include "idl/lcerlPubSubTypes.h"
#include "tests/fuzz/fuzz_check.h"

namespace {

using eprosima::fastrtps::rtps::SerializedPayload_t;

bool Deserialize(eprosima::fastdds::dds::TopicDataType& type, std::string_view bytes, void* sample) {
  SerializedPayload_t payload(static_cast<uint32_t>(bytes.size()));
  if (!bytes.empty()) std::memcpy(payload.data, bytes.data(), bytes.size());
  payload.length = static_cast<uint32_t>(bytes.size());
  return type.deserialize(&payload, sample);
}

template <typename PubSubType>
void CheckType(std::string_view bytes) {
  PubSubType type;
  typename PubSubType::type sample;
  if (!Deserialize(type, bytes, &sample)) return;
  const lcerl::Status verdict = lcerl::dds::Validate(sample);
  if (!verdict.ok()) {
    FUZZ_CHECK(!verdict.message().empty());
    return;
  }
  SerializedPayload_t payload(type.getSerializedSizeProvider(&sample)());
  FUZZ_CHECK(type.serialize(&sample, &payload));
  typename PubSubType::type again;
  FUZZ_CHECK(type.deserialize(&payload, &again));
  FUZZ_CHECK(lcerl::dds::Validate(again).ok());
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  const std::string_view bytes(reinterpret_cast<const char*>(data) + 1, size - 1);
  namespace msg = lcerl::msg;
  switch (data[0] % 13) {
    case 0: CheckType<msg::ActorWeightsPubSubType>(bytes); break;
    case 1: CheckType<msg::TransitionBatchPubSubType>(bytes); break;
    case 2: CheckType<msg::TaskPubSubType>(bytes); break;
    case 3: CheckType<msg::TaskResultPubSubType>(bytes); break;
    case 4: CheckType<msg::StateSampleRequestPubSubType>(bytes); break;
    case 5: CheckType<msg::StateSampleReplyPubSubType>(bytes); break;
    case 6: CheckType<msg::SgdChildRequestPubSubType>(bytes); break;
    case 7: CheckType<msg::LearnerCommandPubSubType>(bytes); break;
    case 8: CheckType<msg::LearnerReportPubSubType>(bytes); break;
    case 9: CheckType<msg::RunControlPubSubType>(bytes); break;
    case 10: CheckType<msg::LearnerStatusPubSubType>(bytes); break;
    case 11: CheckType<msg::WorkerStatusPubSubType>(bytes); break;
    case 12: CheckType<msg::CoordinatorStatusPubSubType>(bytes); break;
  }
  return 0;
}
