#include "common/io/checkpoint_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <google/protobuf/message_lite.h>

#include "common/io/tfrecord.h"

namespace lcerl::io {
namespace {

Status WriteAll(int fd, std::string_view bytes, const std::string& path) {
  while (!bytes.empty()) {
    const ssize_t n = ::write(fd, bytes.data(), bytes.size());
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return Status::IOError(path + ": write failed: " + std::strerror(errno));
    bytes.remove_prefix(static_cast<size_t>(n));
  }
  return Status::OK();
}

// "<role>-<digits>.ckpt" -> digits; false for anything else.
bool ParseName(const std::string& name, const std::string& role, uint64_t* sequence) {
  const std::string prefix = role + "-", suffix = ".ckpt";
  if (name.size() <= prefix.size() + suffix.size() || name.compare(0, prefix.size(), prefix) != 0 ||
      name.compare(name.size() - suffix.size(), suffix.size(), suffix) != 0)
    return false;
  const std::string digits = name.substr(prefix.size(), name.size() - prefix.size() - suffix.size());
  if (digits.empty() || !std::all_of(digits.begin(), digits.end(), [](char c) { return c >= '0' && c <= '9'; }))
    return false;
  *sequence = std::stoull(digits);
  return true;
}

}  // namespace

Status WriteCheckpointFile(const std::string& path, CheckpointHeader header, const google::protobuf::MessageLite& state,
                           const std::vector<CheckpointBlob>& blobs) {
  header.set_format_version(kCheckpointFormatVersion);
  header.clear_blob_names();
  header.clear_blob_bytes();
  for (const CheckpointBlob& b : blobs) {
    header.add_blob_names(b.name);
    header.add_blob_bytes(b.bytes.size());
  }
  header.set_unix_time(
      std::chrono::duration_cast<std::chrono::seconds>(std::chrono::system_clock::now().time_since_epoch()).count());
  std::string serialized_state;
  if (!state.SerializeToString(&serialized_state)) return Status::Internal(path + ": state does not serialize");

  const std::filesystem::path target(path);
  const std::string temp = path + ".tmp-" + std::to_string(::getpid());
  const int fd = ::open(temp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) return Status::IOError(temp + ": cannot create: " + std::strerror(errno));
  Status s = WriteAll(fd, EncodeRecord(header.SerializeAsString()), temp);
  if (s.ok()) s = WriteAll(fd, EncodeRecord(serialized_state), temp);
  for (size_t i = 0; s.ok() && i < blobs.size(); ++i) s = WriteAll(fd, EncodeRecord(blobs[i].bytes), temp);
  if (s.ok() && ::fsync(fd) != 0) s = Status::IOError(temp + ": fsync failed: " + std::strerror(errno));
  if (::close(fd) != 0 && s.ok()) s = Status::IOError(temp + ": close failed: " + std::strerror(errno));
  if (s.ok() && std::rename(temp.c_str(), path.c_str()) != 0)
    s = Status::IOError(path + ": rename failed: " + std::strerror(errno));
  if (!s.ok()) {
    std::remove(temp.c_str());
    return s;
  }
  // The rename itself is durable only once the directory is synced.
  const std::string dir = target.has_parent_path() ? target.parent_path().string() : ".";
  const int dir_fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dir_fd >= 0) {
    ::fsync(dir_fd);
    ::close(dir_fd);
  }
  return Status::OK();
}

StatusOr<CheckpointContents> ReadCheckpointFile(const std::string& path, const std::string& expected_role,
                                                uint64_t expected_sequence) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return Status::IOError(path + ": cannot open");
  std::ostringstream bytes;
  bytes << in.rdbuf();
  if (in.bad()) return Status::IOError(path + ": read failed");
  return ParseCheckpoint(bytes.str(), path, expected_role, expected_sequence);
}

StatusOr<CheckpointContents> ParseCheckpoint(std::string_view bytes, const std::string& source,
                                             const std::string& expected_role, uint64_t expected_sequence) {
  auto records = DecodeRecords(bytes, source);
  if (!records.ok()) return records.status();
  if (records->size() < 2)
    return Status::Corruption(source + ": " + std::to_string(records->size()) + " record(s), a checkpoint has at least 2");
  CheckpointContents contents;
  if (!contents.header.ParseFromString((*records)[0])) return Status::Corruption(source + ": header does not parse");
  const CheckpointHeader& h = contents.header;
  if (h.format_version() != kCheckpointFormatVersion)
    return Status::Corruption(source + ": format version " + std::to_string(h.format_version()) + ", expected " +
                              std::to_string(kCheckpointFormatVersion));
  if (h.role() != expected_role)
    return Status::Corruption(source + ": a checkpoint of role '" + h.role() + "', expected '" + expected_role + "'");
  if (h.sequence() != expected_sequence)
    return Status::Corruption(source + ": holds checkpoint " + std::to_string(h.sequence()) + ", its name says " +
                              std::to_string(expected_sequence));
  if (h.blob_names_size() != h.blob_bytes_size() || records->size() != 2 + static_cast<size_t>(h.blob_names_size()))
    return Status::Corruption(source + ": header names " + std::to_string(h.blob_names_size()) + " arrays, the file has " +
                              std::to_string(records->size() - 2));
  for (int i = 0; i < h.blob_names_size(); ++i)
    if ((*records)[2 + i].size() != h.blob_bytes(i))
      return Status::Corruption(source + ": array '" + h.blob_names(i) + "' has " +
                                std::to_string((*records)[2 + i].size()) + " bytes, the header says " +
                                std::to_string(h.blob_bytes(i)));
  contents.state = std::move((*records)[1]);
  for (size_t i = 2; i < records->size(); ++i) contents.blobs.push_back(std::move((*records)[i]));
  return contents;
}

StatusOr<CheckpointContents> ReadCheckpointState(const std::string& path, const std::string& role, uint64_t sequence,
                                                 const std::string& config_text, google::protobuf::MessageLite* state,
                                                 const std::function<std::string(const std::string&)>& normalize) {
  auto contents = ReadCheckpointFile(path, role, sequence);
  if (!contents.ok()) return contents.status();
  const std::string& saved = contents->header.config_text();
  if (saved != config_text && (!normalize || normalize(saved) != config_text))
    return Status::InvalidArgument(path + ": a checkpoint of another run config (seed, task, budget, ...)");
  if (!state->ParseFromString(contents->state)) return Status::Corruption(path + ": " + role + " state does not parse");
  return contents;
}

std::string CheckpointPath(const std::string& dir, const std::string& role, uint64_t sequence) {
  char digits[32];
  std::snprintf(digits, sizeof(digits), "%08llu", static_cast<unsigned long long>(sequence));
  return dir + "/" + role + "-" + digits + ".ckpt";
}

std::vector<uint64_t> ListCheckpoints(const std::string& dir, const std::string& role) {
  std::vector<uint64_t> sequences;
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(dir, ec)) {
    uint64_t sequence;
    if (entry.is_regular_file(ec) && ParseName(entry.path().filename().string(), role, &sequence))
      sequences.push_back(sequence);
  }
  std::sort(sequences.begin(), sequences.end());
  return sequences;
}

void PruneCheckpoints(const std::string& dir, const std::string& role, int keep) {
  const std::vector<uint64_t> sequences = ListCheckpoints(dir, role);
  for (size_t i = 0; i + static_cast<size_t>(std::max(keep, 0)) < sequences.size(); ++i)
    std::filesystem::remove(CheckpointPath(dir, role, sequences[i]));
}

Status SaveCheckpoint(const CheckpointId& id, const google::protobuf::MessageLite& state,
                      const std::vector<CheckpointBlob>& blobs, int keep) {
  std::error_code ec;
  std::filesystem::create_directories(id.dir, ec);
  if (ec) return Status::IOError(id.dir + ": cannot create: " + ec.message());
  CheckpointHeader header;
  header.set_role(id.role);
  header.set_sequence(id.sequence);
  header.set_counted_steps(id.counted_steps);
  header.set_config_text(id.config_text);
  if (Status s = WriteCheckpointFile(CheckpointPath(id.dir, id.role, id.sequence), header, state, blobs); !s.ok())
    return s;
  PruneCheckpoints(id.dir, id.role, keep);
  return Status::OK();
}

void RngToProto(const Rng& rng, RngStream* proto) {
  const lcerl::RngState st = rng.state();
  proto->clear_s();
  for (uint64_t w : st.s) proto->add_s(w);
  proto->set_normal_cached(st.has_spare);
  proto->set_cached_normal(st.spare);
}

Status RestoreRng(const RngStream& proto, Rng* rng) {
  if (proto.s_size() != 4) return Status::Corruption("an RNG stream of " + std::to_string(proto.s_size()) + " words");
  lcerl::RngState st;
  for (int i = 0; i < 4; ++i) st.s[i] = proto.s(i);
  st.has_spare = proto.normal_cached();
  st.spare = proto.cached_normal();
  *rng = Rng::FromState(st);
  return Status::OK();
}

}  // namespace lcerl::io
