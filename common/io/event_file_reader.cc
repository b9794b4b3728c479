#include "common/io/event_file_reader.h"

#include <fstream>
#include <sstream>

#include "common/io/tf_event.pb.h"
#include "common/io/tfrecord.h"

namespace lcerl::io {

StatusOr<EventFileContents> ReadEventFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Status::IOError(path + ": cannot open");
  std::ostringstream buffer;
  buffer << in.rdbuf();
  if (in.bad()) return Status::IOError(path + ": read failed");
  return ParseEventFile(buffer.str(), path);
}

StatusOr<EventFileContents> ParseEventFile(std::string_view bytes, const std::string& source) {
  auto records = DecodeRecords(bytes, source);
  if (!records.ok()) return records.status();

  EventFileContents contents;
  size_t offset = 0;
  for (const std::string& record : *records) {
    tfevents::Event event;
    if (!event.ParseFromString(record))
      return Status::Corruption(source + ": record is not an Event at offset " + std::to_string(offset));
    offset += kRecordOverhead + record.size();
    ++contents.records;
    if (event.has_file_version() && contents.file_version.empty()) contents.file_version = event.file_version();
    if (!event.has_summary()) continue;
    for (const tfevents::SummaryValue& v : event.summary().value())
      contents.scalars.push_back({event.wall_time(), event.step(), v.tag(), v.simple_value()});
  }
  return contents;
}

}  // namespace lcerl::io
