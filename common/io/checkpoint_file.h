// Checkpoint files: one role's whole state at one point of a run, written atomically (temp file, fsync, rename,
// fsync of the directory) so that a crash leaves either the old file or the new one, never half of one.
// Layout: TFRecord framing (tfrecord.h: lengths and CRC32C of every record) of
//   record 0   CheckpointHeader (checkpoint.proto)
//   record 1   the role's state message (e.g. learner/learner_state.proto)
//   record 2.. raw little-endian arrays named in the header (a replay buffer: too big for one message)
// Files live in <run dir>/checkpoints/<role>-<sequence, 8 digits>.ckpt. Reading checks the framing, the header,
// the sequence in the name and the blob sizes: any damage is Corruption naming the file and what is wrong.
// Thread-safe: no shared state.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "common/io/checkpoint.pb.h"
#include "common/rng/rng.h"
#include "common/util/status.h"

namespace google::protobuf {
class MessageLite;
}

namespace lcerl::io {

inline constexpr uint32_t kCheckpointFormatVersion = 1;

struct CheckpointBlob {
  std::string name;
  std::string_view bytes;  // not owned; alive during the write
};

// header.format_version and the blob names/sizes are filled in here.
Status WriteCheckpointFile(const std::string& path, CheckpointHeader header, const google::protobuf::MessageLite& state,
                           const std::vector<CheckpointBlob>& blobs);

struct CheckpointContents {
  CheckpointHeader header;
  std::string state;               // record 1, for the caller's message type to parse
  std::vector<std::string> blobs;  // in header.blob_names order
};
// expected_role / expected_sequence are checked against the header (and the file name's sequence).
StatusOr<CheckpointContents> ReadCheckpointFile(const std::string& path, const std::string& expected_role,
                                                uint64_t expected_sequence);
// The same checks on a whole file's bytes already in memory; source names them in errors.
StatusOr<CheckpointContents> ParseCheckpoint(std::string_view bytes, const std::string& source,
                                             const std::string& expected_role, uint64_t expected_sequence);

// ReadCheckpointFile, then the header's config against config_text (InvalidArgument: "a checkpoint of another run
// config") and record 1 parsed into *state (Corruption): what a resume reads. normalize, if given, maps the
// header's text before the comparison (config::NormalizeDefiningConfigText: a config text of an earlier schema).
StatusOr<CheckpointContents> ReadCheckpointState(
    const std::string& path, const std::string& role, uint64_t sequence, const std::string& config_text,
    google::protobuf::MessageLite* state,
    const std::function<std::string(const std::string&)>& normalize = nullptr);

// What every role does to take a checkpoint: creates dir, writes <dir>/<role>-<sequence>.ckpt with a header of
// role, sequence, counted_steps and config_text, then deletes all but the role's newest `keep` files. A failed
// write leaves the older files as they were.
struct CheckpointId {
  std::string dir, role;
  uint64_t sequence = 0;
  int64_t counted_steps = 0;
  std::string config_text;
};
Status SaveCheckpoint(const CheckpointId& id, const google::protobuf::MessageLite& state,
                      const std::vector<CheckpointBlob>& blobs, int keep);

// <dir>/<role>-<sequence>.ckpt
std::string CheckpointPath(const std::string& dir, const std::string& role, uint64_t sequence);
// The sequences of role's checkpoint files in dir, ascending (temp files and other roles' ignored); empty if none.
std::vector<uint64_t> ListCheckpoints(const std::string& dir, const std::string& role);
// Deletes role's checkpoint files but the newest `keep`.
void PruneCheckpoints(const std::string& dir, const std::string& role, int keep);

// An Rng's exact position as a message and back; Corruption (rng untouched) if the message does not hold four words.
void RngToProto(const Rng& rng, RngStream* proto);
Status RestoreRng(const RngStream& proto, Rng* rng);

}  // namespace lcerl::io
