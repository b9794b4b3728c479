// Fast DDS's own log (its errors: a refused handshake, a failed pairing) goes to this process's log, where the
// role's lines go (stderr and the role's log file), instead of Fast DDS's default, stdout: a supervisor that
// reads only stderr, or a pipe nobody reads, would lose it or block on it.
// Each category's first lines are kept, then one in a thousand with its count, so that a peer that retries a
// refused handshake forever cannot fill the log.
#pragma once

namespace lcerl::dds {

// Idempotent; the first Participant::Create calls it.
void RouteFastDdsLogToSpdlog();

}  // namespace lcerl::dds
