#include "common/io/record_file.h"

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

namespace lcerl::io {

StatusOr<RecordFile> RecordFile::Create(const std::string& path, std::string_view header) {
  std::FILE* file = std::fopen(path.c_str(), "w");
  if (file == nullptr) return Status::IOError(path + ": cannot create: " + std::strerror(errno));
  RecordFile records(path, file);
  if (!header.empty())
    if (Status s = records.Append(header); !s.ok()) return s;
  return records;
}

StatusOr<RecordFile> RecordFile::Reopen(const std::string& path, uint64_t length) {
  std::error_code ec;
  const uintmax_t size = std::filesystem::file_size(path, ec);
  if (ec)
    return Status::Corruption(path + ": missing (" + ec.message() + "), but a checkpoint recorded " +
                              std::to_string(length) + " bytes of it: start the run afresh");
  if (size < length)
    return Status::Corruption(path + ": " + std::to_string(size) + " bytes, shorter than the checkpoint recorded (" +
                              std::to_string(length) + "): the run cannot continue from it; start it afresh");
  std::filesystem::resize_file(path, length, ec);
  if (ec) return Status::IOError(path + ": cannot cut back to the checkpoint: " + ec.message());
  std::FILE* file = std::fopen(path.c_str(), "a");
  if (file == nullptr) return Status::IOError(path + ": cannot open for appending: " + std::strerror(errno));
  return RecordFile(path, file);
}

Status RecordFile::Append(std::string_view line) {
  if (!file_) return Status::IOError(path_ + ": written after it was closed");
  if (std::fwrite(line.data(), 1, line.size(), file_.get()) != line.size() || std::fflush(file_.get()) != 0)
    return Status::IOError(path_ + ": cannot write: " + std::strerror(errno));
  return Status::OK();
}

StatusOr<uint64_t> RecordFile::Sync() {
  if (!file_) return Status::IOError(path_ + ": synced after it was closed");
  if (std::fflush(file_.get()) != 0 || fsync(fileno(file_.get())) != 0)
    return Status::IOError(path_ + ": cannot make durable: " + std::strerror(errno));
  const long length = std::ftell(file_.get());
  if (length < 0) return Status::IOError(path_ + ": cannot tell its length: " + std::strerror(errno));
  return static_cast<uint64_t>(length);
}

Status RecordFile::Close() {
  if (!file_) return Status::OK();
  const bool closed = std::fclose(file_.release()) == 0;
  return closed ? Status::OK() : Status::IOError(path_ + ": cannot write: " + std::strerror(errno));
}

}  // namespace lcerl::io
