#include "common/io/metrics_writer.h"

#include <cerrno>
#include <cstring>
#include <filesystem>

namespace lcerl::io {

StatusOr<std::unique_ptr<MetricsWriter>> MetricsWriter::Open(const std::string& run_dir, const std::string& role) {
  if (role.empty() || role.find_first_of("/\\") != std::string::npos)
    return Status::InvalidArgument("metrics role '" + role + "': must be a non-empty file name");
  const std::string dir = run_dir + "/metrics";
  auto events = EventFileWriter::Create(dir + "/" + role);
  if (!events.ok()) return events.status();
  std::string csv_path = dir + "/" + role + ".csv";
  std::FILE* csv = std::fopen(csv_path.c_str(), "ab");
  if (csv == nullptr) return Status::IOError(csv_path + ": cannot open: " + std::strerror(errno));
  // Append mode: the position is the end, so an empty file is one that has no header yet.
  std::fseek(csv, 0, SEEK_END);
  if (std::ftell(csv) == 0 && (std::fputs("wall_time,step,tag,value\n", csv) < 0 || std::fflush(csv) != 0)) {
    std::fclose(csv);
    return Status::IOError(csv_path + ": write failed: " + std::strerror(errno));
  }
  return std::unique_ptr<MetricsWriter>(new MetricsWriter(std::move(csv_path), csv, std::move(*events)));
}

MetricsWriter::~MetricsWriter() { std::fclose(csv_); }

Status MetricsWriter::Write(int64_t step, const std::vector<Scalar>& scalars) {
  return Write(step, UnixSeconds(), scalars);
}

Status MetricsWriter::Write(int64_t step, double wall_time, const std::vector<Scalar>& scalars) {
  for (const Scalar& s : scalars)
    if (s.tag.empty() || s.tag.find_first_of(",\"\r\n") != std::string::npos)
      return Status::InvalidArgument("metrics tag '" + s.tag + "': must be non-empty, without , \" or line breaks");
  std::lock_guard<std::mutex> lock(mu_);
  for (const Scalar& s : scalars)
    if (std::fprintf(csv_, "%.17g,%lld,%s,%.17g\n", wall_time, static_cast<long long>(step), s.tag.c_str(),
                     s.value) < 0)
      return Status::IOError(csv_path_ + ": write failed: " + std::strerror(errno));
  if (std::fflush(csv_) != 0) return Status::IOError(csv_path_ + ": write failed: " + std::strerror(errno));
  return events_->WriteScalars(step, wall_time, scalars);
}

}  // namespace lcerl::io
