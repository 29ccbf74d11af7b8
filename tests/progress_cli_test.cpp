// Progress on standard error (`reduce --progress auto|bar|lines|none`): plain lines when
// standard error is not a terminal, a bar redrawn in place when it is (run under a
// pseudo-terminal with util-linux's `script`), nothing when asked for none or with -q.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "test_support.h"

namespace keyfit {
namespace {

namespace fs = std::filesystem;
using testing::describe;
using testing::run_keyfit;
using testing::RunResult;
using testing::scratch_dir;

fs::path write_sample(const fs::path& dir, const std::string& name, const std::string& seed) {
  const fs::path path = dir / name;
  const RunResult run = run_keyfit({"sample", "--duration", "2", "--seed", seed, path.string()});
  EXPECT_EQ(run.exit_code, 0) << describe(run);
  return path;
}

// What a terminal shows of `keyfit ARGUMENTS` (its standard output and error, both on the
// pseudo-terminal `script` gives it); empty when `script` cannot run.
std::string on_a_terminal(const std::vector<std::string>& arguments) {
  std::string command = KEYFIT_PROGRAM;
  for (const std::string& argument : arguments) command += " '" + argument + "'";
  const std::string line = "script -qfec \"" + command + "\" /dev/null 2>&1";
  FILE* pipe = ::popen(line.c_str(), "r");
  if (!pipe) return {};
  std::string shown;
  char buffer[4096];
  for (std::size_t n; (n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0;)
    shown.append(buffer, n);
  ::pclose(pipe);
  return shown;
}

bool have_script() {
  return fs::exists("/usr/bin/script") || fs::exists("/bin/script");
}

TEST(ProgressCli, LinesWhenAskedShowEachTenthOfASingleFit) {
  const fs::path dir = scratch_dir();
  const fs::path input = write_sample(dir, "walk.bvh", "3");
  // The paper method reports after every channel: every tenth from 10% to 90%, in order.
  const RunResult run = run_keyfit({"reduce", input.string(), "--method", "paper", "-o",
                                    (dir / "k.json").string(), "-q", "--progress", "lines"});
  ASSERT_EQ(run.exit_code, 0) << describe(run);
  std::size_t at = 0;
  for (int percent = 10; percent <= 90; percent += 10) {
    const std::string line = "keyfit: walk.bvh: " + std::to_string(percent) + "% fitted, ";
    const std::size_t found = run.err.find(line, at);
    ASSERT_NE(found, std::string::npos) << line << " after byte " << at << "\n" << run.err;
    at = found + line.size();
  }
  EXPECT_EQ(run.err.find('\r'), std::string::npos) << "no bar off a terminal";
}

TEST(ProgressCli, NoneAndQuietPrintNothing) {
  const fs::path dir = scratch_dir();
  const fs::path input = write_sample(dir, "walk.bvh", "4");
  for (const std::vector<std::string>& extra :
       {std::vector<std::string>{"--progress", "none"}, std::vector<std::string>{"-q"}}) {
    std::vector<std::string> arguments = {"reduce", input.string(), "--method",
                                          "paper",  "-o",           (dir / "k.json").string()};
    arguments.insert(arguments.end(), extra.begin(), extra.end());
    const RunResult run = run_keyfit(arguments);
    ASSERT_EQ(run.exit_code, 0) << describe(run);
    EXPECT_EQ(run.err, "") << extra.front();
  }
}

TEST(ProgressCli, BatchOffATerminalPrintsALinePerFile) {
  const fs::path dir = scratch_dir();
  fs::create_directories(dir / "in");
  write_sample(dir / "in", "a.bvh", "5");
  write_sample(dir / "in", "b.bvh", "6");
  const RunResult run = run_keyfit(
      {"reduce", (dir / "in").string(), "-o", (dir / "out").string() + "/", "--jobs", "1"});
  ASSERT_EQ(run.exit_code, 0) << describe(run);
  for (const auto& [count, name] : {std::pair{"[1/2] ", "a.bvh"}, std::pair{"[2/2] ", "b.bvh"}}) {
    const std::string line = "keyfit: " + std::string(count) + (dir / "in" / name).string() + ": ";
    EXPECT_NE(run.err.find(line), std::string::npos) << line << "\n" << run.err;
  }
  EXPECT_EQ(run.err.find('\r'), std::string::npos) << run.err;
}

TEST(ProgressCli, BatchOnATerminalDrawsABar) {
  if (!have_script()) GTEST_SKIP() << "util-linux's script is not installed";
  const fs::path dir = scratch_dir();
  fs::create_directories(dir / "in");
  write_sample(dir / "in", "a.bvh", "7");
  write_sample(dir / "in", "b.bvh", "8");
  const std::string shown =
      on_a_terminal({"reduce", (dir / "in").string(), "-o", (dir / "out").string() + "/"});
  EXPECT_TRUE(fs::exists(dir / "out" / "a.json") && fs::exists(dir / "out" / "b.json"));
  // --progress auto on a terminal: the bar, redrawn after a carriage return, at 2 of 2 files.
  EXPECT_NE(shown.find("\r[########################] 2/2 files, "), std::string::npos) << shown;
  EXPECT_NE(shown.find(" frames/s, "), std::string::npos) << shown;
  EXPECT_EQ(shown.find("keyfit: [1/2]"), std::string::npos) << "no plain lines on a terminal";
}

TEST(ProgressCli, SingleRunOnATerminalDrawsABarWhenAsked) {
  if (!have_script()) GTEST_SKIP() << "util-linux's script is not installed";
  const fs::path dir = scratch_dir();
  const fs::path input = write_sample(dir, "walk.bvh", "9");
  const std::string shown = on_a_terminal({"reduce", input.string(), "--method", "paper", "-o",
                                           (dir / "k.json").string(), "--progress", "bar"});
  EXPECT_TRUE(fs::exists(dir / "k.json")) << shown;
  EXPECT_NE(shown.find("\r["), std::string::npos) << shown;
  EXPECT_NE(shown.find(" walk.bvh: "), std::string::npos) << shown;
  EXPECT_NE(shown.find("% fitted, "), std::string::npos) << shown;
  // Cleared before the summary: the erase-line sequence follows the last bar.
  EXPECT_NE(shown.find("\r\x1b[K"), std::string::npos) << shown;
}

}  // namespace
}  // namespace keyfit
