// Every BVH capture in ../shared/mocap/bvh: it parses, is a valid clip with the frame and
// channel counts the file states, and survives a write and read back.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>
#include <sstream>
#include <string>
#include <string_view>

#include "keyfit/io/bvh.h"
#include "test_support.h"

namespace keyfit {
namespace {

std::string lowercase(std::string text) {
  std::transform(text.begin(), text.end(), text.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return text;
}

// What the file says about itself, found with a plain word scan independent of the reader.
struct Stated {
  long long frames = -1;
  long long channels = 0;
  int joints = 0;  // ROOT and JOINT blocks
  int end_sites = 0;
};

Stated stated_counts(const std::string& text) {
  Stated stated;
  std::istringstream words(text);
  std::string word;
  std::string previous;
  bool expect_channel_count = false;
  while (words >> word) {
    const std::string lower = lowercase(word);
    if (expect_channel_count) stated.channels += std::stoll(word);
    expect_channel_count = lower == "channels";
    if (lower == "root" || lower == "joint") ++stated.joints;
    if (lower == "site" && previous == "end") ++stated.end_sites;
    if (lower == "frames:") {
      words >> stated.frames;
      break;
    }
    previous = lower;
  }
  return stated;
}

// CRLF counts once, as a lone CR or LF does.
int count_line_ends(std::string_view text) {
  int count = 0;
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i] == '\n' || (text[i] == '\r' && (i + 1 == text.size() || text[i + 1] != '\n'))) {
      ++count;
    }
  }
  return count;
}

double max_relative_error(const std::vector<double>& a, const std::vector<double>& b) {
  double worst = 0.0;
  for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i) {
    worst = std::max(worst, std::abs(a[i] - b[i]) / std::max(1.0, std::abs(a[i])));
  }
  return worst;
}

TEST(BvhRealFiles, ParseValidateAndRoundTrip) {
  KEYFIT_REQUIRE_MOCAP("bvh");
  const auto files = keyfit::testing::mocap_files("bvh", ".bvh");
  ASSERT_FALSE(files.empty()) << "no .bvh files in ../shared/mocap/bvh";
  for (const auto& path : files) {
    const std::string name = path.filename().string();
    SCOPED_TRACE(name);
    const std::string text = keyfit::testing::read_file(path);

    const auto start = std::chrono::steady_clock::now();
    Result<Clip> clip = bvh::parse(text, name);
    const double parse_ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    ASSERT_TRUE(clip.ok()) << clip.error().message;
    const Status valid = validate_clip(*clip);
    ASSERT_TRUE(valid.ok()) << valid.error().message;

    const Stated stated = stated_counts(text);
    EXPECT_EQ(clip->frame_count, stated.frames);
    EXPECT_EQ(clip->channel_count(), stated.channels);
    EXPECT_EQ(clip->skeleton.joints.size(),
              static_cast<std::size_t>(stated.joints + stated.end_sites));
    EXPECT_EQ(clip->samples.size(),
              static_cast<std::size_t>(clip->frame_count) * clip->channel_count());

    // read_file gives the same clip.
    Result<Clip> from_file = bvh::read_file(path);
    ASSERT_TRUE(from_file.ok()) << from_file.error().message;
    EXPECT_EQ(from_file->samples, clip->samples);

    const std::string written = bvh::format(*clip);
    Result<Clip> back = bvh::parse(written, name + " (written)");
    ASSERT_TRUE(back.ok()) << back.error().message;
    const auto& joints = clip->skeleton.joints;
    const auto& back_joints = back->skeleton.joints;
    ASSERT_EQ(joints.size(), back_joints.size());
    for (std::size_t j = 0; j < joints.size(); ++j) {
      EXPECT_EQ(joints[j].name, back_joints[j].name);
      EXPECT_EQ(joints[j].parent, back_joints[j].parent);
      EXPECT_EQ(joints[j].end_site, back_joints[j].end_site);
      EXPECT_EQ(joints[j].offset, back_joints[j].offset);
      EXPECT_EQ(joints[j].channels, back_joints[j].channels);
      EXPECT_EQ(joints[j].rotation_order, back_joints[j].rotation_order);
    }
    EXPECT_EQ(back->frame_time, clip->frame_time);
    EXPECT_EQ(back->frame_count, clip->frame_count);
    ASSERT_EQ(back->samples.size(), clip->samples.size());
    const double max_rel = max_relative_error(clip->samples, back->samples);
    EXPECT_LE(max_rel, 1e-6);
    EXPECT_EQ(back->samples, clip->samples);  // the writer promises exactness

    const std::string figures =
        fmt::format("frames={} channels={} parse_ms={:.2f} roundtrip_max_rel={:g}",
                    clip->frame_count, clip->channel_count(), parse_ms, max_rel);
    std::cout << "BVH " << name << ' ' << figures << std::endl;
    RecordProperty(name, figures);
  }
}

TEST(BvhRealFiles, TruncatedCopiesSayWhereTheDataEnds) {
  KEYFIT_REQUIRE_MOCAP("bvh");
  for (const auto& path : keyfit::testing::mocap_files("bvh", ".bvh")) {
    const std::string name = path.filename().string();
    SCOPED_TRACE(name);
    const std::string text = keyfit::testing::read_file(path);
    const long long frames = stated_counts(text).frames;
    ASSERT_GT(frames, 4);
    // Drop the last four frame lines.
    std::size_t end = text.find_last_not_of("\r\n") + 1;
    for (int dropped = 0; dropped < 4; ++dropped) {
      const std::size_t line_break = text.find_last_of("\r\n", end - 1);
      end = text.find_last_not_of("\r\n", line_break) + 1;
    }
    const std::string truncated = text.substr(0, end) + "\n";
    const int last_line = count_line_ends(truncated);
    Result<Clip> clip = bvh::parse(truncated, name);
    ASSERT_FALSE(clip.ok());
    const std::string expected_end =
        fmt::format(": expected {} frames, found {}", frames, frames - 4);
    const std::string& message = clip.error().message;
    EXPECT_TRUE(message.size() >= expected_end.size() &&
                message.compare(message.size() - expected_end.size(), expected_end.size(),
                                expected_end) == 0)
        << message;
    EXPECT_EQ(message.rfind(fmt::format("{}:{}:", name, last_line), 0), 0u) << message;
  }
}

}  // namespace
}  // namespace keyfit
