// TFRecord framing, the container of tfevents files. Each record is
//   uint64 length (little-endian) | uint32 masked CRC32C of those 8 bytes | data | uint32 masked CRC32C of data
// (crc32c.h for the mask). Pure functions; safe to call from any thread.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "common/util/status.h"

namespace lcerl::io {

// Bytes of one record: 8 + 4 + data.size() + 4.
constexpr size_t kRecordOverhead = 16;
std::string EncodeRecord(std::string_view data);

// Splits bytes (a whole file) into its records' data, checking both CRCs of every record. Any damage, including a
// last record cut short, is Corruption "<source>: <what> at offset <byte offset of the record>".
StatusOr<std::vector<std::string>> DecodeRecords(std::string_view bytes, const std::string& source);

// The records before the first damaged one (a file whose writer crashed mid-record ends in one).
std::vector<std::string> DecodeIntactRecords(std::string_view bytes);

}  // namespace lcerl::io
