#include "common/io/event_file_writer.h"

#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>

#include "common/io/tf_event.pb.h"
#include "common/io/tfrecord.h"

namespace lcerl::io {
namespace {

std::string HostName() {
  char name[256] = {};
  if (gethostname(name, sizeof(name) - 1) != 0 || name[0] == '\0') return "localhost";
  return name;
}

}  // namespace

double UnixSeconds() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

StatusOr<std::unique_ptr<EventFileWriter>> EventFileWriter::Create(const std::string& dir, double wall_time) {
  if (wall_time < 0) wall_time = UnixSeconds();
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) return Status::IOError(dir + ": cannot create: " + ec.message());
  const std::string base = dir + "/events.out.tfevents." +
                           std::to_string(static_cast<long long>(std::floor(wall_time))) + "." + HostName();
  for (int suffix = 0; suffix < 1000; ++suffix) {
    std::string path = suffix == 0 ? base : base + "." + std::to_string(suffix);
    // "x": exclusive creation, so a second writer never truncates the first one's file.
    std::FILE* file = std::fopen(path.c_str(), "wbx");
    if (file == nullptr && errno == EEXIST) continue;
    if (file == nullptr) return Status::IOError(path + ": cannot create: " + std::strerror(errno));
    std::unique_ptr<EventFileWriter> writer(new EventFileWriter(std::move(path), file));
    tfevents::Event first;
    first.set_wall_time(wall_time);
    first.set_file_version(kEventFileVersion);
    if (Status s = writer->Append(first.SerializeAsString()); !s.ok()) return s;
    return writer;
  }
  return Status::IOError(base + ": 1000 event files of this name already exist");
}

EventFileWriter::~EventFileWriter() { std::fclose(file_); }

Status EventFileWriter::WriteScalars(int64_t step, double wall_time, const std::vector<Scalar>& scalars) {
  tfevents::Event event;
  event.set_wall_time(wall_time);
  event.set_step(step);
  tfevents::Summary* summary = event.mutable_summary();
  for (const Scalar& s : scalars) {
    tfevents::SummaryValue* v = summary->add_value();
    v->set_tag(s.tag);
    v->set_simple_value(static_cast<float>(s.value));
  }
  return Append(event.SerializeAsString());
}

Status EventFileWriter::Append(const std::string& serialized_event) {
  const std::string record = EncodeRecord(serialized_event);
  if (std::fwrite(record.data(), 1, record.size(), file_) != record.size() || std::fflush(file_) != 0)
    return Status::IOError(path_ + ": write failed: " + std::strerror(errno));
  return Status::OK();
}

}  // namespace lcerl::io
