#include "test_support.h"

#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <fstream>
#include <sstream>
#include <utility>

namespace keyfit::testing {

std::filesystem::path mocap_dir(std::string_view sub) {
  std::filesystem::path dir = std::filesystem::path(KEYFIT_MOCAP_DIR) / sub;
  std::error_code ec;
  return std::filesystem::is_directory(dir, ec) ? dir : std::filesystem::path();
}

std::vector<std::filesystem::path> mocap_files(std::string_view sub, std::string_view extension) {
  std::vector<std::filesystem::path> files;
  const std::filesystem::path dir = mocap_dir(sub);
  if (dir.empty()) return files;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.path().extension() == extension) files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

namespace {

std::filesystem::path process_scratch_root() {
  static const std::filesystem::path root = [] {
    std::string pattern = (std::filesystem::temp_directory_path() / "keyfit-tests-XXXXXX").string();
    const char* made = ::mkdtemp(pattern.data());
    std::filesystem::path dir = made ? std::filesystem::path(made) : std::filesystem::path();
    static struct Remover {
      std::filesystem::path dir;
      ~Remover() {
        std::error_code ec;
        std::filesystem::remove_all(dir, ec);
      }
    } remover{dir};
    return dir;
  }();
  return root;
}

}  // namespace

std::filesystem::path scratch_dir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string name = info ? std::string(info->test_suite_name()) + "." + info->name() : "global";
  std::replace(name.begin(), name.end(), '/', '_');
  std::filesystem::path dir = process_scratch_root() / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

std::string read_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream contents;
  contents << in.rdbuf();
  return contents.str();
}

void write_file(const std::filesystem::path& path, std::string_view contents) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(contents.data(), static_cast<std::streamsize>(contents.size()));
}

std::string describe(const RunResult& run) {
  return "exit " + std::to_string(run.exit_code) + "\n--- stdout:\n" + run.out + "--- stderr:\n" +
         run.err;
}

RunResult run_keyfit(const std::vector<std::string>& arguments) {
  const std::filesystem::path dir = process_scratch_root() / "run-output";
  std::filesystem::create_directories(dir);
  const std::filesystem::path out_path = dir / "stdout.txt";
  const std::filesystem::path err_path = dir / "stderr.txt";
  RunResult result;
  const pid_t pid = ::fork();
  if (pid == 0) {
    FILE* out = std::freopen(out_path.c_str(), "w", stdout);
    FILE* err = std::freopen(err_path.c_str(), "w", stderr);
    if (!out || !err) ::_exit(127);
    std::vector<char*> argv;
    std::string program = KEYFIT_PROGRAM;
    argv.push_back(program.data());
    std::vector<std::string> copies = arguments;
    for (std::string& argument : copies) argv.push_back(argument.data());
    argv.push_back(nullptr);
    ::execv(program.c_str(), argv.data());
    ::_exit(127);
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  result.out = read_file(out_path);
  result.err = read_file(err_path);
  return result;
}

Clip one_joint_clip(std::vector<ChannelType> channels,
                    const std::vector<std::vector<double>>& channel_values, double frame_time) {
  Clip clip;
  Joint root;
  root.name = "Root";
  root.channels = std::move(channels);
  clip.skeleton.joints.push_back(std::move(root));
  finalize_skeleton(clip.skeleton);
  clip.frame_time = frame_time;
  const std::size_t channel_count = clip.skeleton.joints[0].channels.size();
  if (channel_values.size() != channel_count) {
    ADD_FAILURE() << "one_joint_clip: " << channel_count << " channels but "
                  << channel_values.size() << " lists of samples";
    return clip;
  }
  clip.frame_count = channel_values.empty() ? 0 : static_cast<int>(channel_values[0].size());
  for (std::size_t c = 0; c < channel_values.size(); ++c) {
    if (channel_values[c].size() != channel_values[0].size()) {
      ADD_FAILURE() << "one_joint_clip: channel " << c << " has " << channel_values[c].size()
                    << " samples, channel 0 has " << channel_values[0].size();
      return clip;
    }
    clip.samples.insert(clip.samples.end(), channel_values[c].begin(), channel_values[c].end());
  }
  if (const Status valid = validate_clip(clip); !valid) {
    ADD_FAILURE() << "one_joint_clip: " << valid.error().message;
  }
  return clip;
}

}  // namespace keyfit::testing
