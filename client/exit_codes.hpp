// The client's exit codes for commands that talk to granlabd (`granlab help exit-codes`).
// `granlab analyze` and `granlab scene` keep theirs: 2 input refused, 4 not determinable.
#pragma once

namespace granlab::client {

inline constexpr int kExitOk = 0;
inline constexpr int kExitError = 1;      // usage, refused input, no daemon, I/O
inline constexpr int kExitCancelled = 2;  // the job was cancelled
inline constexpr int kExitTimeout = 3;    // `wait --timeout` ran out
inline constexpr int kExitAuth = 4;       // the server refused the credentials
inline constexpr int kExitJobFailed = 5;  // the job failed (its error is printed)

}  // namespace granlab::client
