// RecordFile: an append-only text file of records (curve.csv, generations.jsonl) that a checkpoint can cut back
// to. Create() starts it afresh with its header; Reopen() cuts it back to the length a checkpoint recorded, so
// that the resumed run writes the records after that point again. Every Append() is flushed, so that a reader
// (lcerl report, lcerl sweep) sees whole lines while the run goes on; Sync() makes what was written durable and
// returns the length a checkpoint records. Every runner (reference, service, embedded trainer) writes its
// records through this one class. Not thread-safe: one writer.
#pragma once

#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>
#include <string_view>

#include "common/util/status.h"

namespace lcerl::io {

class RecordFile {
 public:
  // A new file at path (an old one is replaced) holding header (which may be empty); IOError when it cannot be
  // written.
  static StatusOr<RecordFile> Create(const std::string& path, std::string_view header);
  // The file at path cut back to `length` bytes and opened for appending. Corruption when it is missing or
  // shorter than that (lost in a crash of the host: cutting it would pad it with zeros), IOError when it cannot
  // be cut or opened.
  static StatusOr<RecordFile> Reopen(const std::string& path, uint64_t length);

  RecordFile(RecordFile&&) noexcept = default;
  RecordFile& operator=(RecordFile&&) noexcept = default;
  ~RecordFile() = default;  // closes the file (without reporting a failure: Close() does)

  // Writes line (with its own '\n') and flushes it; IOError naming the file when that fails.
  Status Append(std::string_view line);
  // Flushes and fsyncs; the file's length, which Reopen() takes back. IOError naming the file when that fails.
  StatusOr<uint64_t> Sync();
  // Closes the file; IOError when the last writes failed. Idempotent; Append() and Sync() fail after it.
  Status Close();

  const std::string& path() const { return path_; }

 private:
  struct Closer {
    void operator()(std::FILE* f) const { std::fclose(f); }
  };
  RecordFile(std::string path, std::FILE* file) : path_(std::move(path)), file_(file) {}

  std::string path_;
  std::unique_ptr<std::FILE, Closer> file_;
};

}  // namespace lcerl::io
