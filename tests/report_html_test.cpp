// The HTML report (keyfit/io/report_html.h): a self-contained page whose embedded data read
// back (with a decoder written here) to the reduction's counts and values, and to the world
// positions of forward kinematics.
#include "keyfit/io/report_html.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "io/base64.h"
#include "keyfit/io/formats.h"
#include "keyfit/kinematics.h"
#include "keyfit/reduce.h"
#include "keyfit/sample.h"
#include "test_support.h"

namespace keyfit {
namespace {

Reduction reduced_walk(double seconds = 1.0) {
  SampleOptions options;
  options.duration_seconds = seconds;
  Result<Reduction> done = reduce(make_sample_clip(options), ReduceSettings{});
  EXPECT_TRUE(done) << done.error().message;
  return *std::move(done);
}

std::string page_of(const Reduction& reduction, const std::string& name = "walk.bvh") {
  Result<std::string> page = report_html::format(reduction, {name, {}});
  EXPECT_TRUE(page) << page.error().message;
  return page ? *page : std::string();
}

std::string lower(std::string text) {
  std::transform(text.begin(), text.end(), text.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return text;
}

std::size_t count_of(const std::string& text, const std::string& part) {
  std::size_t count = 0;
  for (std::size_t at = text.find(part); at != std::string::npos; at = text.find(part, at + 1)) {
    ++count;
  }
  return count;
}

// The JSON inside <script type="application/json" id="keyfit-data">.
nlohmann::json embedded_data(const std::string& page) {
  const std::string open = R"(<script type="application/json" id="keyfit-data">)";
  const std::size_t begin = page.find(open);
  EXPECT_NE(begin, std::string::npos);
  if (begin == std::string::npos) return {};
  const std::size_t end = page.find("</script>", begin);
  return nlohmann::json::parse(page.substr(begin + open.size(), end - begin - open.size()));
}

// An independent base64 decoder (RFC 4648).
std::vector<std::uint8_t> decoded(const std::string& text) {
  std::vector<std::uint8_t> bytes;
  std::uint32_t group = 0;
  int bits = 0;
  for (char c : text) {
    int value = -1;
    if (c >= 'A' && c <= 'Z') value = c - 'A';
    if (c >= 'a' && c <= 'z') value = c - 'a' + 26;
    if (c >= '0' && c <= '9') value = c - '0' + 52;
    if (c == '+') value = 62;
    if (c == '/') value = 63;
    if (value < 0) continue;  // padding
    group = (group << 6) | static_cast<std::uint32_t>(value);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      bytes.push_back(static_cast<std::uint8_t>((group >> bits) & 0xffu));
    }
  }
  return bytes;
}

std::vector<float> floats(const nlohmann::json& text) {
  const std::vector<std::uint8_t> bytes = decoded(text.get<std::string>());
  std::vector<float> out(bytes.size() / 4);
  for (std::size_t i = 0; i < out.size(); ++i) {
    std::uint32_t bits = 0;
    for (int b = 3; b >= 0; --b) bits = (bits << 8) | bytes[4 * i + b];
    out[i] = std::bit_cast<float>(bits);
  }
  return out;
}

std::vector<double> doubles(const nlohmann::json& text) {
  const std::vector<std::uint8_t> bytes = decoded(text.get<std::string>());
  std::vector<double> out(bytes.size() / 8);
  for (std::size_t i = 0; i < out.size(); ++i) {
    std::uint64_t bits = 0;
    for (int b = 7; b >= 0; --b) bits = (bits << 8) | bytes[8 * i + b];
    out[i] = std::bit_cast<double>(bits);
  }
  return out;
}

TEST(Base64, KnownAnswers) {
  // RFC 4648, section 10.
  EXPECT_EQ(io::base64(""), "");
  EXPECT_EQ(io::base64("f"), "Zg==");
  EXPECT_EQ(io::base64("fo"), "Zm8=");
  EXPECT_EQ(io::base64("foo"), "Zm9v");
  EXPECT_EQ(io::base64("foob"), "Zm9vYg==");
  EXPECT_EQ(io::base64("fooba"), "Zm9vYmE=");
  EXPECT_EQ(io::base64("foobar"), "Zm9vYmFy");
  // 1.0f is 0x3f800000, little-endian 00 00 80 3f.
  const double one[] = {1.0};
  EXPECT_EQ(io::base64_float32(one), io::base64(std::string("\x00\x00\x80\x3f", 4)));
}

TEST(ReportHtml, IsOneSelfContainedPage) {
  const std::string page = page_of(reduced_walk());
  const std::string text = lower(page);
  EXPECT_EQ(text.rfind("<!doctype html>", 0), 0u);
  for (const char* banned : {"http://", "https://", "<link", "<script src", "src=\"//",
                             "href=", "@import", "url(", "<iframe", "<img"}) {
    EXPECT_EQ(text.find(banned), std::string::npos) << banned;
  }
  // The data element and the script: nothing else opens or closes a script.
  EXPECT_EQ(count_of(text, "<script"), 2u);
  EXPECT_EQ(count_of(text, "</script"), 2u);
  EXPECT_EQ(count_of(text, "</style"), 1u);
  // Every template placeholder was filled.
  EXPECT_EQ(page.find("{{title}}"), std::string::npos);
  EXPECT_EQ(page.find("{{data}}"), std::string::npos);
  EXPECT_NE(page.find("<title>keyfit report: walk.bvh</title>"), std::string::npos);
  EXPECT_NE(page.find("window.keyfitReport"), std::string::npos);
}

TEST(ReportHtml, DataReadBackToTheReduction) {
  const Reduction reduction = reduced_walk();
  const Clip& target = reduction.target;
  const nlohmann::json data = embedded_data(page_of(reduction));
  EXPECT_EQ(data.at("format"), "keyfit.report");
  EXPECT_EQ(data.at("version"), 1);
  EXPECT_EQ(data.at("input"), "walk.bvh");
  EXPECT_EQ(data.at("frames"), target.frame_count);
  EXPECT_EQ(data.at("frame_time"), target.frame_time);
  EXPECT_EQ(data.at("up"), "y");
  EXPECT_EQ(data.at("summary").at("totals").at("keys"), reduction.total.keys);
  const std::size_t joints = target.skeleton.joints.size();
  ASSERT_EQ(data.at("joints").size(), joints);
  for (std::size_t j = 0; j < joints; ++j) {
    const Joint& joint = target.skeleton.joints[j];
    const nlohmann::json& embedded = data.at("joints")[j];
    EXPECT_EQ(embedded.at("parent"), joint.parent);
    EXPECT_EQ((embedded.at("offset").get<std::array<double, 3>>()), joint.offset);
    EXPECT_EQ(embedded.at("channel_offset"), joint.channel_offset);
    EXPECT_EQ(embedded.at("rotation_order").get<RotationOrder>(), joint.rotation_order);
    ASSERT_EQ(embedded.at("channels").size(), joint.channels.size());
    for (std::size_t n = 0; n < joint.channels.size(); ++n) {
      EXPECT_EQ(embedded.at("channels")[n], channel_name(joint.channels[n]));
    }
  }
  ASSERT_EQ(data.at("channels").size(), static_cast<std::size_t>(target.channel_count()));
  for (int c = 0; c < target.channel_count(); ++c) {
    const nlohmann::json& channel = data.at("channels")[c];
    EXPECT_EQ(channel.at("label"), target.channel_label(c));
    EXPECT_EQ(channel.at("tolerance"), reduction.channels[c].tolerance);
    EXPECT_EQ(channel.at("max"), reduction.channels[c].max);
    const std::vector<float> samples = floats(channel.at("data"));
    ASSERT_EQ(samples.size(), static_cast<std::size_t>(target.frame_count));
    EXPECT_EQ(samples[7], static_cast<float>(target.channel(c)[7]));
    // Keys travel exactly: six doubles each.
    const std::vector<Key>& keys = reduction.keyed.channels[c].keys;
    const std::vector<double> numbers = doubles(channel.at("key_data"));
    ASSERT_EQ(numbers.size(), 6 * keys.size());
    EXPECT_EQ(channel.at("keys"), static_cast<int>(keys.size()));
    const Key& last = keys.back();
    const std::size_t at = 6 * (keys.size() - 1);
    EXPECT_EQ(numbers[at], last.frame);
    EXPECT_EQ(numbers[at + 1], last.value);
    EXPECT_EQ(numbers[at + 3], last.in.value);
    EXPECT_EQ(numbers[at + 4], last.out.frame);
  }
  // keyfit's world positions at the first, middle and last frames, which the browser test
  // compares with the page's own forward kinematics.
  const nlohmann::json& check = data.at("check_positions");
  const std::vector<int> frames = {0, target.frame_count / 2, target.frame_count - 1};
  EXPECT_EQ(check.at("frames").get<std::vector<int>>(), frames);
  ASSERT_EQ(check.at("data").size(), 3 * 3 * joints);
  ASSERT_EQ(check.at("fitted").size(), 3 * 3 * joints);
  const Clip fitted = sample_reduction(reduction);
  std::vector<Eigen::Vector3d> world;
  std::vector<Eigen::Vector3d> fitted_world;
  joint_positions(target, frames[1], world);
  joint_positions(fitted, frames[1], fitted_world);
  for (std::size_t j = 0; j < joints; ++j) {
    for (int axis = 0; axis < 3; ++axis) {
      const std::size_t i = 3 * (joints + j) + axis;
      EXPECT_EQ(check.at("data")[i], world[j][axis]) << j;
      EXPECT_EQ(check.at("fitted")[i], fitted_world[j][axis]) << j;
    }
  }
  // The fitted positions are the curves', not the data's.
  EXPECT_NE(check.at("fitted"), check.at("data"));
  EXPECT_EQ(data.at("markers").size(), 0u);
}

// A name holding "</script>" or "<!--" stays inside the JSON string: the element cannot end
// early, and the name reads back unchanged.
TEST(ReportHtml, NamesCannotEndTheDataElement) {
  Reduction reduction = reduced_walk(0.5);
  const std::string name = "</script><script>alert(1)</script><!--";
  reduction.target.skeleton.joints[1].name = name;
  const std::string page = page_of(reduction, "</SCRIPT>walk.bvh");
  const std::string text = lower(page);
  EXPECT_EQ(count_of(text, "</script"), 2u);
  EXPECT_EQ(count_of(text, "<script"), 2u);
  EXPECT_EQ(text.find("<!--"), std::string::npos);
  EXPECT_NE(page.find("<title>keyfit report: &lt;/SCRIPT&gt;walk.bvh</title>"), std::string::npos);
  const nlohmann::json data = embedded_data(page);
  EXPECT_EQ(data.at("joints")[1].at("name"), name);
  EXPECT_EQ(data.at("input"), "</SCRIPT>walk.bvh");
}

// A name that is not UTF-8 (a Latin-1 file) is shown with U+FFFD instead of failing the run.
TEST(ReportHtml, NamesThatAreNotUtf8AreReplaced) {
  Reduction reduction = reduced_walk(0.5);
  reduction.target.skeleton.joints[1].name = "H\xe9ps";
  const nlohmann::json data = embedded_data(page_of(reduction));
  EXPECT_EQ(data.at("joints")[1].at("name"), "H\xef\xbf\xbdps");
  EXPECT_EQ(data.at("summary").at("joints")[1].at("joint"), "H\xef\xbf\xbdps");
}

TEST(ReportHtml, NeedsTheEulerKeys) {
  SampleOptions options;
  options.duration_seconds = 0.5;
  ReduceSettings settings;
  settings.forms.euler = false;
  settings.forms.quaternion = true;
  Result<Reduction> done = reduce(make_sample_clip(options), settings);
  ASSERT_TRUE(done) << done.error().message;
  Result<std::string> page = report_html::format(*done, {"walk.bvh", {}});
  ASSERT_FALSE(page);
  EXPECT_EQ(page.error().message,
            "walk.bvh: the report needs the Euler keys of every channel (KeyForms::euler)");
}

// Markers (C3D): no skeleton, each marker's data with gaps as NaN, its spans' keys exactly.
TEST(ReportHtml, ShowsMarkersWithTheirGaps) {
  KEYFIT_REQUIRE_MOCAP("c3d");
  Result<Clip> clip = read_clip(testing::mocap_dir("c3d") / "ezc3d_Optotrak_truncated.c3d");
  ASSERT_TRUE(clip) << clip.error().message;
  Result<Reduction> done = reduce(*clip, ReduceSettings{});
  ASSERT_TRUE(done) << done.error().message;
  const Reduction& reduction = *done;
  const Clip& target = reduction.target;
  const nlohmann::json data = embedded_data(page_of(reduction, "optotrak.c3d"));
  EXPECT_EQ(data.at("up"), "z");
  EXPECT_EQ(data.at("joints").size(), 0u);
  EXPECT_FALSE(data.contains("check_positions"));
  const int markers = target.markers.count();
  ASSERT_GT(markers, 0);
  ASSERT_EQ(data.at("markers").size(), static_cast<std::size_t>(markers));
  const std::vector<float> positions = floats(data.at("marker_data"));
  ASSERT_EQ(positions.size(), 3u * markers * target.frame_count);
  int gaps = 0;
  for (int m = 0; m < markers; ++m) {
    const nlohmann::json& marker = data.at("markers")[m];
    EXPECT_EQ(marker.at("name"), target.markers.names[m]);
    const std::vector<MarkerSpan>& spans = reduction.keyed.markers[m].spans;
    ASSERT_EQ(marker.at("spans").size(), spans.size());
    int keys = 0;
    for (std::size_t s = 0; s < spans.size(); ++s) {
      const std::vector<double> numbers = doubles(marker.at("spans")[s].at("key_data"));
      ASSERT_EQ(numbers.size(), 10 * spans[s].keys.size());
      EXPECT_EQ(numbers[1], spans[s].keys[0].value[0]);
      EXPECT_EQ(numbers[9], spans[s].keys[0].out_slope[2]);
      keys += static_cast<int>(spans[s].keys.size());
    }
    EXPECT_EQ(marker.at("keys"), keys);
    for (int f = 0; f < target.frame_count; ++f) {
      const float x = positions[3 * (f * markers + m)];
      if (target.marker_valid(m)[f] == 0) {
        EXPECT_TRUE(std::isnan(x));
        ++gaps;
      } else {
        EXPECT_EQ(x, static_cast<float>(target.marker_channel(m, 0)[f]));
      }
    }
  }
  EXPECT_GT(gaps, 0);  // the file has gaps: the test saw both cases
}

}  // namespace
}  // namespace keyfit
