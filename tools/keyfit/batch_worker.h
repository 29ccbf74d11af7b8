// Worker processes of a batch: each input is reduced by a `keyfit reduce` process of its own,
// so that a crash or an out-of-memory in one file cannot take down the others, and the peak
// memory of each is measured (wait4's ru_maxrss).
#pragma once

#include <sys/types.h>

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "keyfit/result.h"

namespace keyfit::cli {

// This program's own executable (/proc/self/exe, which stays the running program's file even
// when its path is replaced), to run as the workers.
std::filesystem::path own_executable();

// Starts `program` with `arguments` (arguments[0] is the name it sees), its standard output
// discarded and its standard error written to `errors`. Returns its process id.
Result<pid_t> spawn_worker(const std::filesystem::path& program,
                           const std::vector<std::string>& arguments,
                           const std::filesystem::path& errors);

struct WorkerExit {
  pid_t pid = 0;
  int exit_code = -1;  // its exit status; -1 when a signal ended it
  int signal = 0;      // the signal that ended it, 0 if none
  long peak_kib = 0;   // its peak resident memory, KiB
};
// The next worker to end: waits for one when `block`, else returns nothing if none has ended.
std::optional<WorkerExit> next_worker_exit(bool block);

}  // namespace keyfit::cli
