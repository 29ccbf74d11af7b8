// What a capture session leaves behind, through the program as a user runs it (issue 11,
// "Robustness for every reader"):
//  - one file of each format cut at every 1% of its length and with bytes flipped at a few
//    hundred fixed positions: every run ends within a time bound, in a clear error (non-zero
//    exit, a message naming the file) or a read (a warned repair, or a flip that left a valid
//    file), and never leaves an output or a temporary file behind after an error;
//  - the program killed (SIGKILL) while it writes a large output over an existing one: the
//    old file is intact and what is left beside it is a temporary file no reader takes for
//    output.
#include <fcntl.h>
#include <fmt/format.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "keyfit/io/formats.h"
#include "test_support.h"

namespace keyfit {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

struct Outcome {
  int exit_code = -1;  // 128 + signal when killed; -2 when it ran out of time
  std::string err;
  double seconds = 0;
};

// Runs build/keyfit with `arguments`, killing it after `limit`; its standard error goes to
// `logs`/stderr.txt.
Outcome run_bounded(const std::vector<std::string>& arguments, std::chrono::milliseconds limit,
                    const fs::path& logs) {
  const fs::path err_path = logs / "stderr.txt";
  const Clock::time_point start = Clock::now();
  const pid_t pid = ::fork();
  if (pid == 0) {
    const int null = ::open("/dev/null", O_WRONLY);
    const int err = ::open(err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (null < 0 || err < 0) ::_exit(127);
    ::dup2(null, 1);
    ::dup2(err, 2);
    std::vector<char*> argv;
    std::string program = KEYFIT_PROGRAM;
    argv.push_back(program.data());
    std::vector<std::string> copies = arguments;
    for (std::string& argument : copies) argv.push_back(argument.data());
    argv.push_back(nullptr);
    ::execv(program.c_str(), argv.data());
    ::_exit(127);
  }
  Outcome run;
  int status = 0;
  while (true) {
    const pid_t done = ::waitpid(pid, &status, WNOHANG);
    if (done == pid) break;
    if (Clock::now() - start > limit) {
      ::kill(pid, SIGKILL);
      ::waitpid(pid, &status, 0);
      run.exit_code = -2;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  if (run.exit_code != -2) {
    run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  }
  run.seconds = std::chrono::duration<double>(Clock::now() - start).count();
  run.err = testing::read_file(err_path);
  return run;
}

std::set<std::string> names_in(const fs::path& dir) {
  std::set<std::string> names;
  for (const auto& entry : fs::directory_iterator(dir)) names.insert(entry.path().filename());
  return names;
}

// One format in the cut-and-flip test: a file of it (`make_seed` puts it at the path it gets;
// the extension is the format's), files the command needs beside it (named after the damaged
// file's stem, such as the .asf of an .amc), and the command, where {in} is the damaged file
// and {out} the output path (in a folder that must stay empty after an error).
struct Damaged {
  std::string format;     // for messages, and the damaged files' extension: "bvh"
  std::string mocap_sub;  // the shared folder it needs ("bvh"), or empty
  std::function<bool(const fs::path& seed)> make_seed;
  std::vector<std::string> command;
  // Extensions of companion files copied beside each damaged file from the seed's folder
  // (seed stem + extension -> damaged stem + extension).
  std::vector<std::string> companions = {};
  bool text = true;  // false for a binary format (C3D): no cut may read without a warning
  // For a text format whose records are lines of their own (AMC frames), whether a cut at
  // `size` bytes of `original` leaves a valid shorter file besides one in the last line.
  std::function<bool(const std::string& original, std::size_t size)> cut_may_read = {};
  // More runs than this of the 400 must end in an error. A C3D reads on past damage in its data (a
  // cut reads the complete frames, with a warning; a flipped byte there is another value), so only
  // the cuts into its header and parameters are errors.
  int min_errors = 100;
};

// An AMC has no frame count: cut at the end of a frame (at or inside its last bone's line, the
// line before a frame number), it is a valid motion with fewer frames, as a shorter capture.
bool amc_cut_at_frame_end(const std::string& original, std::size_t size) {
  const auto is_frame_number = [&](std::size_t start) {
    const std::size_t end = std::min(original.find_first_of("\r\n", start), original.size());
    if (end == start) return false;
    return std::all_of(original.begin() + static_cast<std::ptrdiff_t>(start),
                       original.begin() + static_cast<std::ptrdiff_t>(end),
                       [](char c) { return c >= '0' && c <= '9'; });
  };
  if (size > 0 && original[size - 1] == '\n' && is_frame_number(size)) return true;
  const std::size_t line_end = original.find('\n', size);
  return line_end != std::string::npos && line_end + 1 < original.size() &&
         is_frame_number(line_end + 1);
}

bool copy_shared(std::string_view sub, std::string_view name, const fs::path& seed) {
  const fs::path source = testing::mocap_dir(sub) / name;
  if (!fs::exists(source)) return false;
  fs::copy_file(source, seed, fs::copy_options::overwrite_existing);
  return true;
}

// The formats of the test, one row each: BVH, the key file, AMC (with its ASF), glTF and C3D. To
// add a reader's format, add its row like theirs.
std::vector<Damaged> damaged_formats() {
  return {
      {"bvh",
       "bvh",
       [](const fs::path& seed) { return copy_shared("bvh", "bandai1_dash_normal_001.bvh", seed); },
       {"convert", "{in}", "{out}.bvh"}},
      // A key file keyfit writes, read back as its curves at every frame.
      {"json",
       "bvh",
       [](const fs::path& seed) {
         const fs::path bvh = testing::mocap_dir("bvh") / "bandai1_dash_normal_001.bvh";
         return testing::run_keyfit({"reduce", bvh.string(), "-o", seed.string(), "-q"})
                    .exit_code == 0;
       },
       {"convert", "{in}", "{out}.bvh"}},
      // A CMU motion with its skeleton beside it (found by the stem, as the program does).
      {"amc",
       "asf-amc",
       [](const fs::path& seed) {
         return copy_shared("asf-amc", "cmu_backflip.amc", seed) &&
                copy_shared("asf-amc", "cmu_backflip.asf",
                            fs::path(seed).replace_extension(".asf"));
       },
       {"convert", "{in}", "{out}.bvh"},
       {".asf"},
       true,
       amc_cut_at_frame_end},
      // A glTF keyfit writes (binary: its chunks are checked; a flipped float is another value).
      {"glb",
       "bvh",
       [](const fs::path& seed) {
         const fs::path bvh = testing::mocap_dir("bvh") / "bandai1_dash_normal_001.bvh";
         return testing::run_keyfit({"reduce", bvh.string(), "-o", seed.string(), "-q"})
                    .exit_code == 0;
       },
       {"convert", "{in}", "{out}.bvh"},
       {},
       false},
      {"c3d",
       "c3d",
       [](const fs::path& seed) {
         return copy_shared("c3d", "c3dorg_Eb015pi_intel_int.c3d", seed);
       },
       {"convert", "{in}", "{out}.csv"},
       {},
       false,
       {},
       1},
  };
}

std::vector<std::string> substituted(const std::vector<std::string>& command, const fs::path& in,
                                     const fs::path& out) {
  std::vector<std::string> words;
  for (std::string word : command) {
    for (const auto& [from, to] : {std::pair<std::string, std::string>{"{in}", in.string()},
                                   std::pair<std::string, std::string>{"{out}", out.string()}}) {
      for (std::size_t at; (at = word.find(from)) != std::string::npos;) {
        word.replace(at, from.size(), to);
      }
    }
    words.push_back(std::move(word));
  }
  return words;
}

// Deterministic positions and replacement bytes: a fixed linear congruential sequence.
struct Flip {
  std::size_t position;
  unsigned char byte;
};
std::vector<Flip> flips(std::size_t size, int count) {
  // Bytes that matter to text and binary readers alike, then any byte.
  static constexpr unsigned char kBytes[] = {'{', '}', '\n', '\r', ' ', '-',  '.',  'e',
                                             '9', '"', '[',  ',',  ':', '\0', 0xFF, 0x80};
  std::vector<Flip> out;
  std::uint64_t state = 0x9E3779B97F4A7C15ULL;
  for (int i = 0; i < count; ++i) {
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    const std::size_t position = static_cast<std::size_t>((state >> 16) % size);
    const unsigned char byte =
        i % 2 == 0 ? kBytes[(state >> 8) % sizeof kBytes] : static_cast<unsigned char>(state >> 40);
    out.push_back({position, byte});
  }
  return out;
}

TEST(Robustness, CutAndFlippedFilesEndInAClearErrorOrARead) {
  constexpr auto kLimit = std::chrono::seconds(20);
  constexpr int kFlips = 300;
  for (const Damaged& format : damaged_formats()) {
    SCOPED_TRACE(format.format);
    if (!format.mocap_sub.empty() && testing::mocap_dir(format.mocap_sub).empty()) {
      GTEST_SKIP() << "../shared/mocap/" << format.mocap_sub << " is absent";
    }
    const fs::path dir = testing::scratch_dir();
    const fs::path seed = dir / ("seed." + format.format);
    ASSERT_TRUE(format.make_seed(seed)) << "no seed file for " << format.format;
    const std::string original = testing::read_file(seed);
    ASSERT_GT(original.size(), 100u);
    const fs::path inputs = dir / "in";
    const fs::path outputs = dir / "out";
    fs::create_directories(inputs);
    fs::create_directories(outputs);
    for (const std::string& extension : format.companions) {
      fs::copy_file(fs::path(seed).replace_extension(extension), inputs / ("damaged" + extension));
    }
    const fs::path damaged = inputs / ("damaged." + format.format);
    const std::set<std::string> input_names = [&] {
      testing::write_file(damaged, original);
      return names_in(inputs);
    }();

    int errors = 0;
    int reads = 0;
    const auto check = [&](const std::string& text, const std::string& what, bool may_read) {
      SCOPED_TRACE(what);
      testing::write_file(damaged, text);
      const Outcome run =
          run_bounded(substituted(format.command, damaged, outputs / "result"), kLimit, dir);
      ASSERT_NE(run.exit_code, -2) << "no end within " << kLimit.count() << " s";
      ASSERT_LT(run.exit_code, 128) << "killed by signal " << run.exit_code - 128 << "\n"
                                    << run.err;
      EXPECT_EQ(names_in(inputs), input_names) << "files appeared beside the input";
      if (run.exit_code == 0) {
        ++reads;
        // A warned repair, or damage that left a valid file.
        EXPECT_TRUE(may_read || run.err.find("warning") != std::string::npos)
            << "read without an error or a warning";
        fs::remove_all(outputs);
        fs::create_directories(outputs);
        return;
      }
      ++errors;
      EXPECT_NE(run.err.find(damaged.string()), std::string::npos)
          << "the message does not name the file: " << run.err;
      EXPECT_TRUE(names_in(outputs).empty()) << "output or temporary files left after an error";
    };
    for (int percent = 0; percent < 100; ++percent) {
      const std::size_t size = original.size() * static_cast<std::size_t>(percent) / 100;
      // A cut inside a text file's last line can leave a shorter last number and a valid file.
      const bool may_read =
          format.text && (original.find('\n', size) >= original.size() - 1 ||
                          (format.cut_may_read && format.cut_may_read(original, size)));
      check(original.substr(0, size), fmt::format("cut at {}% ({} bytes)", percent, size),
            may_read);
      if (::testing::Test::HasFatalFailure()) return;
    }
    for (const Flip& flip : flips(original.size(), kFlips)) {
      std::string text = original;
      text[flip.position] = static_cast<char>(flip.byte);
      // A changed digit or blank still makes a valid file: a read is allowed.
      check(text, fmt::format("byte {} set to {:#04x}", flip.position, flip.byte), true);
      if (::testing::Test::HasFatalFailure()) return;
    }
    // Most damage must be caught (of a C3D, see min_errors).
    EXPECT_GT(errors, format.min_errors) << reads << " reads";
    RecordProperty(format.format + "_errors", errors);
    RecordProperty(format.format + "_reads", reads);
  }
}

bool is_temporary_of(const std::string& name, const std::string& output) {
  // ".NAME.PID-XXXXXXXX.tmp" (src/io/file.cpp)
  const std::string prefix = "." + output + ".";
  return name.size() > prefix.size() + 4 && name.compare(0, prefix.size(), prefix) == 0 &&
         name.compare(name.size() - 4, 4, ".tmp") == 0;
}

TEST(Robustness, KilledWhileWritingLeavesTheOldFileIntact) {
  const fs::path dir = testing::scratch_dir();
  const fs::path big = dir / "big.bvh";
  // About 20 MB of BVH: five minutes of the sample walk at 120 fps.
  ASSERT_EQ(testing::run_keyfit({"sample", big.string(), "--duration", "300"}).exit_code, 0);
  ASSERT_GT(fs::file_size(big), 10'000'000u);
  const fs::path out_dir = dir / "out";
  fs::create_directories(out_dir);
  const fs::path out = out_dir / "walk.bvh";
  ASSERT_EQ(testing::run_keyfit({"sample", out.string(), "--duration", "1"}).exit_code, 0);
  const std::string old = testing::read_file(out);

  // Kill at several delays after the temporary file appears, so that the kill lands while
  // the output is written; every time, the old file is intact.
  int landed_during_write = 0;
  for (const int delay_ms : {0, 0, 1, 2, 5, 10, 20, 40, 80, 160}) {
    SCOPED_TRACE(fmt::format("killed {} ms after the temporary file appeared", delay_ms));
    const pid_t pid = ::fork();
    if (pid == 0) {
      const int null = ::open("/dev/null", O_WRONLY);
      ::dup2(null, 1);
      ::dup2(null, 2);
      std::string program = KEYFIT_PROGRAM;
      std::string command = "convert";
      std::string in = big.string();
      std::string target = out.string();
      char* argv[] = {program.data(), command.data(), in.data(), target.data(), nullptr};
      ::execv(program.c_str(), argv);
      ::_exit(127);
    }
    const Clock::time_point start = Clock::now();
    bool appeared = false;
    int status = 0;
    bool exited = false;
    while (Clock::now() - start < std::chrono::seconds(120)) {
      for (const std::string& name : names_in(out_dir)) {
        if (is_temporary_of(name, "walk.bvh")) appeared = true;
      }
      if (appeared) break;
      if (::waitpid(pid, &status, WNOHANG) == pid) {
        exited = true;
        break;
      }
      std::this_thread::sleep_for(std::chrono::microseconds(200));
    }
    if (!exited) {
      std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms));
      ::kill(pid, SIGKILL);
      ::waitpid(pid, &status, 0);
    }
    const bool killed = WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL;
    const std::set<std::string> left = names_in(out_dir);
    bool temporary_left = false;
    for (const std::string& name : left) {
      if (name == "walk.bvh") continue;
      // Anything else is a temporary file that no reader takes for output.
      EXPECT_TRUE(is_temporary_of(name, "walk.bvh")) << name;
      EXPECT_FALSE(builtin_formats().find(out_dir / name)) << name << " has a format's extension";
      temporary_left = true;
    }
    if (killed && temporary_left) {
      ++landed_during_write;
      // Killed mid-write: the old file is byte-identical.
      EXPECT_EQ(testing::read_file(out), old);
    } else if (killed) {
      // Killed before the write began or after the rename: old or new, whole.
      const std::string now = testing::read_file(out);
      EXPECT_TRUE(now == old || now == testing::read_file(big)) << "a partial output";
    }
    // Start each round from the old file, without leftovers.
    for (const std::string& name : left) fs::remove(out_dir / name);
    testing::write_file(out, old);
  }
  // The test is only worth something if kills landed during the write.
  EXPECT_GE(landed_during_write, 3);
  RecordProperty("kills_during_write", landed_during_write);
}

// A later write of the same output removes temporary files that killed runs left behind
// (their process is gone), and no other file.
TEST(Robustness, AWriteRemovesStaleTemporaryFilesOfItsOutput) {
  const fs::path dir = testing::scratch_dir();
  // A process id that is not running: a child that has exited and been reaped.
  const pid_t gone = ::fork();
  if (gone == 0) ::_exit(0);
  ::waitpid(gone, nullptr, 0);
  const std::string stale = fmt::format(".walk.bvh.{}-0123abcd.tmp", gone);
  const std::string alive = fmt::format(".walk.bvh.{}-0123abcd.tmp", ::getpid());
  const std::string other = fmt::format(".other.bvh.{}-0123abcd.tmp", gone);
  for (const std::string& name : {stale, alive, other}) testing::write_file(dir / name, "x");
  ASSERT_EQ(
      testing::run_keyfit({"sample", (dir / "walk.bvh").string(), "--duration", "1"}).exit_code, 0);
  EXPECT_EQ(names_in(dir), (std::set<std::string>{"walk.bvh", alive, other}));
}

}  // namespace
}  // namespace keyfit
