// Shared helpers for the tests: where the real captures are, a scratch folder per test,
// running the keyfit program as a user would, and small clips built by hand.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "keyfit/clip.h"

namespace keyfit::testing {

// ../shared/mocap/<sub>, or an empty path when it is absent.
std::filesystem::path mocap_dir(std::string_view sub);
// Files in ../shared/mocap/<sub> ending in `extension` (".bvh"), sorted by name.
std::vector<std::filesystem::path> mocap_files(std::string_view sub, std::string_view extension);

// A fresh, empty folder for the current test, removed when the process ends.
std::filesystem::path scratch_dir();

std::string read_file(const std::filesystem::path& path);
void write_file(const std::filesystem::path& path, std::string_view contents);

struct RunResult {
  int exit_code = -1;
  std::string out;
  std::string err;
};
// Runs build/keyfit with the arguments (each passed as one word, no shell expansion).
RunResult run_keyfit(const std::vector<std::string>& arguments);
// "exit 1", then its standard output and error, for a failed assertion's message.
std::string describe(const RunResult& run);

// A clip of a single root joint "Root" at the origin, without end site, whose channels are
// `channels` in file order (3 or 6 of them, see clip.h), channel c holding the samples
// channel_values[c]. Every channel has the same number of samples: the clip's frame count.
// Adds a test failure (and returns what it could build) when the shapes disagree or the clip
// breaks an invariant of clip.h.
Clip one_joint_clip(std::vector<ChannelType> channels,
                    const std::vector<std::vector<double>>& channel_values,
                    double frame_time = 1.0 / 120);

}  // namespace keyfit::testing

// Skips the current test, saying why, when ../shared/mocap/<sub> is not there.
#define KEYFIT_REQUIRE_MOCAP(sub)                                                        \
  do {                                                                                   \
    if (::keyfit::testing::mocap_dir(sub).empty()) {                                     \
      GTEST_SKIP() << "../shared/mocap/" << (sub)                                        \
                   << " is absent: real-file tests need the shared captures beside the " \
                      "repository";                                                      \
    }                                                                                    \
  } while (false)
