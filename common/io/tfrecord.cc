#include "common/io/tfrecord.h"

#include "common/io/crc32c.h"

namespace lcerl::io {
namespace {

// Fixed little-endian widths whatever the host's byte order: the files move between machines.
void PutFixed(std::string* out, uint64_t v, int bytes) {
  for (int i = 0; i < bytes; ++i) out->push_back(static_cast<char>((v >> (8 * i)) & 0xFFu));
}
uint64_t GetFixed(const char* p, int bytes) {
  uint64_t v = 0;
  for (int i = 0; i < bytes; ++i) v |= static_cast<uint64_t>(static_cast<unsigned char>(p[i])) << (8 * i);
  return v;
}

}  // namespace

std::string EncodeRecord(std::string_view data) {
  std::string out;
  out.reserve(kRecordOverhead + data.size());
  PutFixed(&out, data.size(), 8);
  PutFixed(&out, MaskCrc(Crc32c(std::string_view(out.data(), 8))), 4);
  out.append(data);
  PutFixed(&out, MaskCrc(Crc32c(data)), 4);
  return out;
}

namespace {

// Appends the records of bytes to *records up to the first damaged one; *offset ends where that one starts (or
// at the end). Returns what is wrong with it, or "" if every record is intact.
std::string DecodeUntilDamage(std::string_view bytes, std::vector<std::string>* records, size_t* offset) {
  *offset = 0;
  while (*offset < bytes.size()) {
    const size_t left = bytes.size() - *offset;
    const char* p = bytes.data() + *offset;
    if (left < 12) return "truncated record header (" + std::to_string(left) + " of 12 bytes)";
    if (UnmaskCrc(static_cast<uint32_t>(GetFixed(p + 8, 4))) != Crc32c(std::string_view(p, 8)))
      return "length CRC mismatch";
    const uint64_t length = GetFixed(p, 8);
    // Checked before adding so that a huge length cannot wrap around.
    if (length > left - 12 || left - 12 - length < 4)
      return "truncated record (length " + std::to_string(length) + ", " + std::to_string(left) + " bytes left)";
    const std::string_view data(p + 12, length);
    if (UnmaskCrc(static_cast<uint32_t>(GetFixed(p + 12 + length, 4))) != Crc32c(data)) return "data CRC mismatch";
    records->emplace_back(data);
    *offset += kRecordOverhead + length;
  }
  return "";
}

}  // namespace

StatusOr<std::vector<std::string>> DecodeRecords(std::string_view bytes, const std::string& source) {
  std::vector<std::string> records;
  size_t offset = 0;
  const std::string damage = DecodeUntilDamage(bytes, &records, &offset);
  if (!damage.empty()) return Status::Corruption(source + ": " + damage + " at offset " + std::to_string(offset));
  return records;
}

std::vector<std::string> DecodeIntactRecords(std::string_view bytes) {
  std::vector<std::string> records;
  size_t damaged_at = 0;
  (void)DecodeUntilDamage(bytes, &records, &damaged_at);
  return records;
}

}  // namespace lcerl::io
