// DynamicToJson: one sample of any DDS type, decoded from the type information published on the wire
// (fastddsgen -typeobject), written as one JSON object. No compiled-in knowledge of the type.
// Numeric sequences longer than max_full_elements are summarized as {"len":n,"min":..,"max":..,"mean":..}
// (booleans as {"len":n,"true":k}) unless full is set. Floats print as %.9g, doubles as %.17g (exact read-back),
// or rounded to significant_digits for people to read; integers always in full.
#pragma once

#include <fastrtps/types/DynamicData.h>
#include <fastrtps/types/DynamicTypePtr.h>

#include <string>

namespace lcerl::dds {

struct JsonOptions {
  bool full = false;
  uint32_t max_full_elements = 16;
  int significant_digits = 0;  // 0: exact
};

std::string DynamicToJson(eprosima::fastrtps::types::DynamicData* data,
                          const eprosima::fastrtps::types::DynamicType_ptr& type, const JsonOptions& options);

// JSON string literal of text, with quotes.
std::string JsonQuote(const std::string& text);

}  // namespace lcerl::dds
