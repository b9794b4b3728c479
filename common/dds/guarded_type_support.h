// GuardedPubSubType<T>: a Fast DDS type support T (generated, or DynamicPubSubType for types discovered at run
// time) that refuses a payload Fast CDR throws on, like one that does not decode. The generated deserialize
// catches only NotEnoughMemoryException; a payload whose first encapsulation byte is not zero throws
// BadParamException, which would leave DataReader::take in the role's own thread and end the process (found by
// tests/fuzz/dds_sample_fuzz). Returning false makes Fast DDS drop the sample.
#pragma once

#include <fastcdr/exceptions/Exception.h>
#include <fastdds/rtps/common/SerializedPayload.h>

namespace lcerl::dds {

template <typename TypeSupport>
class GuardedPubSubType : public TypeSupport {
 public:
  using TypeSupport::TypeSupport;

  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override {
    try {
      return TypeSupport::deserialize(payload, data);
    } catch (const eprosima::fastcdr::exception::Exception&) {
      return false;
    }
  }
};

}  // namespace lcerl::dds
