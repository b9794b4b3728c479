// Fuzz target: every DDS topic type through the code a reader runs: the type support a reader registers
// (common/dds/message_types.h: Fast DDS's CDR deserialization, guarded), then the sample validator
// (common/dds/validate.h). The first byte picks the type, the rest is the
// payload. A refused sample is refused with a message; an accepted one serializes and reads back to a sample that
// is accepted again.
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string_view>

#include "common/dds/message_types.h"
#include "common/dds/validate.h"
#include "tests/fuzz/fuzz_check.h"

namespace {

using eprosima::fastrtps::rtps::SerializedPayload_t;

bool Deserialize(eprosima::fastdds::dds::TopicDataType& type, std::string_view bytes, void* sample) {
  SerializedPayload_t payload(static_cast<uint32_t>(bytes.size()));
  if (!bytes.empty()) std::memcpy(payload.data, bytes.data(), bytes.size());
  payload.length = static_cast<uint32_t>(bytes.size());
  return type.deserialize(&payload, sample);
}

template <typename Msg>
void CheckType(std::string_view bytes) {
  typename lcerl::dds::PubSubTypeOf<Msg>::type type;
  Msg sample;
  if (!Deserialize(type, bytes, &sample)) return;
  const lcerl::Status verdict = lcerl::dds::Validate(sample);
  if (!verdict.ok()) {
    FUZZ_CHECK(!verdict.message().empty());
    return;
  }
  SerializedPayload_t payload(type.getSerializedSizeProvider(&sample)());
  FUZZ_CHECK(type.serialize(&sample, &payload));
  Msg again;
  FUZZ_CHECK(type.deserialize(&payload, &again));
  const lcerl::Status again_verdict = lcerl::dds::Validate(again);
  if (!again_verdict.ok()) std::fprintf(stderr, "the sample read back: %s\n", again_verdict.ToString().c_str());
  FUZZ_CHECK(again_verdict.ok());
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  const std::string_view bytes(reinterpret_cast<const char*>(data) + 1, size - 1);
  namespace msg = lcerl::msg;
  switch (data[0] % 13) {
    case 0: CheckType<msg::ActorWeights>(bytes); break;
    case 1: CheckType<msg::TransitionBatch>(bytes); break;
    case 2: CheckType<msg::Task>(bytes); break;
    case 3: CheckType<msg::TaskResult>(bytes); break;
    case 4: CheckType<msg::StateSampleRequest>(bytes); break;
    case 5: CheckType<msg::StateSampleReply>(bytes); break;
    case 6: CheckType<msg::SgdChildRequest>(bytes); break;
    case 7: CheckType<msg::LearnerCommand>(bytes); break;
    case 8: CheckType<msg::LearnerReport>(bytes); break;
    case 9: CheckType<msg::RunControl>(bytes); break;
    case 10: CheckType<msg::LearnerStatus>(bytes); break;
    case 11: CheckType<msg::WorkerStatus>(bytes); break;
    case 12: CheckType<msg::CoordinatorStatus>(bytes); break;
  }
  return 0;
}
