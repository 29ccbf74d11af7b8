#include "batch_worker.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>

#include <cerrno>
#include <cstring>

extern char** environ;

namespace keyfit::cli {

std::filesystem::path own_executable() {
  // The running program's own file, even when build/keyfit is replaced while the batch runs
  // (a rebuild, an upgrade): every worker is the same program as its parent.
  return "/proc/self/exe";
}

namespace {

// posix_spawn's file actions, released however the spawn ends.
class FileActions {
 public:
  FileActions() { posix_spawn_file_actions_init(&actions_); }
  ~FileActions() { posix_spawn_file_actions_destroy(&actions_); }
  FileActions(const FileActions&) = delete;
  FileActions& operator=(const FileActions&) = delete;
  posix_spawn_file_actions_t* get() { return &actions_; }

 private:
  posix_spawn_file_actions_t actions_;
};

}  // namespace

Result<pid_t> spawn_worker(const std::filesystem::path& program,
                           const std::vector<std::string>& arguments,
                           const std::filesystem::path& errors) {
  FileActions actions;
  posix_spawn_file_actions_addopen(actions.get(), 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(actions.get(), 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(actions.get(), 2, errors.c_str(), O_WRONLY | O_CREAT | O_TRUNC,
                                   0600);
  std::vector<char*> argv;
  for (const std::string& argument : arguments) argv.push_back(const_cast<char*>(argument.c_str()));
  argv.push_back(nullptr);
  pid_t pid = 0;
  if (const int failed =
          posix_spawn(&pid, program.c_str(), actions.get(), nullptr, argv.data(), environ);
      failed != 0) {
    return Error{
        fmt::format("cannot start a worker ({}): {}", program.string(), std::strerror(failed))};
  }
  return pid;
}

std::optional<WorkerExit> next_worker_exit(bool block) {
  int status = 0;
  rusage usage{};
  pid_t pid = 0;
  do {
    pid = wait4(-1, &status, block ? 0 : WNOHANG, &usage);
  } while (pid < 0 && errno == EINTR);
  if (pid <= 0) return std::nullopt;
  WorkerExit exit;
  exit.pid = pid;
  exit.peak_kib = usage.ru_maxrss;  // KiB on Linux
  if (WIFEXITED(status)) exit.exit_code = WEXITSTATUS(status);
  if (WIFSIGNALED(status)) exit.signal = WTERMSIG(status);
  return exit;
}

}  // namespace keyfit::cli
