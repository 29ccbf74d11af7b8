// `keyfit compare A B` as a user runs it: what it prints, its JSON (docs/compare-format.md),
// its errors and exit statuses, and a cross-check against a reduction's own figures.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

#include "test_support.h"

namespace keyfit {
namespace {

namespace fs = std::filesystem;
using testing::describe;
using testing::read_file;
using testing::run_keyfit;
using testing::RunResult;
using testing::scratch_dir;
using testing::write_file;

// Two joints and an end site, 9 channels, 4 frames at 25 fps; FRAMES is replaced by the motion.
constexpr std::string_view kHierarchy =
    "HIERARCHY\n"
    "ROOT Hips\n"
    "{\n"
    "\tOFFSET 0 0 0\n"
    "\tCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
    "\tJOINT Spine\n"
    "\t{\n"
    "\t\tOFFSET 0 10 0\n"
    "\t\tCHANNELS 3 Zrotation Xrotation Yrotation\n"
    "\t\tEnd Site\n"
    "\t\t{\n"
    "\t\t\tOFFSET 0 5 0\n"
    "\t\t}\n"
    "\t}\n"
    "}\n"
    "MOTION\n";

constexpr std::string_view kFrames =
    "Frames: 4\n"
    "Frame Time: 0.04\n"
    "1 2 3 10 20 30 -5 0 5\n"
    "1.5 2 3 11 21 31 -4 0 6\n"
    "2 2 3 12 22 32 -3 0 7\n"
    "2.5 2 3 13 23 33 -2 0 8\n";

// The same frames, with Hips.Xposition 0.5 higher at frame 2 and Spine.Zrotation at frame 1
// 356 (the same angle as -4) and at frame 3 -2 + 360 + 40 (40 degrees away).
constexpr std::string_view kChangedFrames =
    "Frames: 4\n"
    "Frame Time: 0.04\n"
    "1 2 3 10 20 30 -5 0 5\n"
    "1.5 2 3 11 21 31 356 0 6\n"
    "2.5 2 3 12 22 32 -3 0 7\n"
    "2.5 2 3 13 23 33 398 0 8\n";

fs::path write_bvh(const fs::path& dir, const std::string& name, std::string_view frames,
                   std::string_view hierarchy = kHierarchy) {
  const fs::path path = dir / name;
  write_file(path, std::string(hierarchy) + std::string(frames));
  return path;
}

// A failed comparison: status 1, exactly `message` as the error, nothing on standard output.
void expect_failure(const std::vector<std::string>& arguments, const std::string& message) {
  const RunResult run = run_keyfit(arguments);
  SCOPED_TRACE(describe(run));
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_EQ(run.err, "keyfit: error: " + message + "\n");
  EXPECT_EQ(run.out, "");
}

void expect_usage_error(const std::vector<std::string>& arguments, const std::string& message) {
  const RunResult run = run_keyfit(arguments);
  SCOPED_TRACE(describe(run));
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_EQ(run.err.rfind("keyfit: error: " + message + "\n", 0), 0u);
  EXPECT_EQ(run.out, "");
}

TEST(CompareCli, ClipAgainstItselfPrintsZeros) {
  const fs::path a = write_bvh(scratch_dir(), "a.bvh", kFrames);
  const RunResult run = run_keyfit({"compare", a.string(), a.string()});
  ASSERT_EQ(run.exit_code, 0) << describe(run);
  EXPECT_EQ(run.err, "");
  EXPECT_NE(run.out.find("frames:      4\n"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("channels:    9 (6 rotation, 3 translation)\n"), std::string::npos);
  EXPECT_NE(run.out.find("rotation:    max 0 deg (Hips.Zrotation, frame 0), rms 0 deg\n"),
            std::string::npos)
      << run.out;
  EXPECT_NE(run.out.find("joints:      max 0 units (Hips, frame 0), rms 0 units\n"),
            std::string::npos);
  EXPECT_EQ(run.out.find("warning"), std::string::npos);
}

TEST(CompareCli, PrintsTheLargestDifferencesAndTheirFrames) {
  const fs::path dir = scratch_dir();
  const fs::path a = write_bvh(dir, "a.bvh", kFrames);
  const fs::path b = write_bvh(dir, "b.bvh", kChangedFrames);
  const RunResult run = run_keyfit({"compare", a.string(), b.string(), "--top", "1"});
  ASSERT_EQ(run.exit_code, 0) << describe(run);
  const std::string& out = run.out;
  EXPECT_NE(out.find("rotation:    max 40 deg (Spine.Zrotation, frame 3), rms 8.16497 deg\n"),
            std::string::npos)
      << out;
  EXPECT_NE(out.find("translation: max 0.5 units (Hips.Xposition, frame 2), rms 0.144338 units\n"),
            std::string::npos)
      << out;
  // --top 1: one row per table, the worst.
  EXPECT_NE(out.find("rotation channels, degrees (worst 1 of 6; --top 0 shows all)\n"),
            std::string::npos)
      << out;
  EXPECT_NE(out.find("Spine.Zrotation"), std::string::npos);
  EXPECT_EQ(out.find("Hips.Zrotation "), std::string::npos) << out;
  const RunResult all = run_keyfit({"compare", a.string(), b.string(), "--top", "0"});
  EXPECT_NE(all.out.find("rotation channels, degrees (worst first)\n"), std::string::npos);
  EXPECT_NE(all.out.find("Hips.Zrotation "), std::string::npos) << all.out;
}

TEST(CompareCli, JsonHasTheDocumentedFields) {
  const fs::path dir = scratch_dir();
  const fs::path a = write_bvh(dir, "a.bvh", kFrames);
  const fs::path b = write_bvh(dir, "b.bvh", kChangedFrames);
  const RunResult run = run_keyfit({"compare", a.string(), b.string(), "--json"});
  ASSERT_EQ(run.exit_code, 0) << describe(run);
  const nlohmann::json j = nlohmann::json::parse(run.out);
  EXPECT_EQ(j.at("format"), "keyfit.compare");
  EXPECT_EQ(j.at("version"), 1);
  EXPECT_EQ(j.at("a").at("file"), a.string());
  EXPECT_EQ(j.at("a").at("format"), "BVH");
  EXPECT_EQ(j.at("a").at("frame_time"), 0.04);
  EXPECT_TRUE(j.at("a").at("length_unit").is_null());
  EXPECT_EQ(j.at("b").at("file"), b.string());
  EXPECT_EQ(j.at("frames"), 4);
  EXPECT_EQ(j.at("warnings"), nlohmann::json::array());
  const auto& totals = j.at("totals");
  EXPECT_EQ(totals.at("rotation").at("channels"), 6);
  EXPECT_EQ(totals.at("rotation").at("max"), 40.0);
  EXPECT_EQ(totals.at("rotation").at("max_channel"), "Spine.Zrotation");
  EXPECT_EQ(totals.at("rotation").at("max_frame"), 3);
  EXPECT_DOUBLE_EQ(totals.at("rotation").at("rms").get<double>(), std::sqrt(1600.0 / 24.0));
  EXPECT_EQ(totals.at("translation").at("max"), 0.5);
  EXPECT_EQ(totals.at("translation").at("max_channel"), "Hips.Xposition");
  EXPECT_EQ(totals.at("world").at("joints"), 3);
  EXPECT_EQ(totals.at("world").at("max_frame"), 3);  // a 40-degree swing of a 5-unit bone
  EXPECT_EQ(totals.at("world").at("max_joint"), "Spine_End");
  EXPECT_EQ(totals.at("markers").at("markers"), 0);
  EXPECT_TRUE(totals.at("markers").at("max_marker").is_null());
  EXPECT_EQ(totals.at("offset").at("max"), 0.0);
  EXPECT_TRUE(totals.at("offset").at("max_joint").is_null());
  ASSERT_EQ(j.at("channels").size(), 9u);
  const auto& x = j.at("channels").at(0);
  EXPECT_EQ(x.at("channel"), "Hips.Xposition");
  EXPECT_EQ(x.at("joint"), "Hips");
  EXPECT_EQ(x.at("type"), "Xposition");
  EXPECT_EQ(x.at("kind"), "translation");
  EXPECT_EQ(x.at("max"), 0.5);
  EXPECT_DOUBLE_EQ(x.at("rms").get<double>(), 0.25);
  EXPECT_EQ(x.at("max_frame"), 2);
  EXPECT_EQ(x.at("a_at_max"), 2.0);
  EXPECT_EQ(x.at("b_at_max"), 2.5);
  const auto& spine = j.at("channels").at(6);
  EXPECT_EQ(spine.at("channel"), "Spine.Zrotation");
  EXPECT_EQ(spine.at("max"), 40.0);  // 356 vs -4 at frame 1 is the same angle, 398 vs -2 is 40
  EXPECT_EQ(spine.at("max_frame"), 3);
  EXPECT_EQ(spine.at("a_at_max"), -2.0);
  EXPECT_EQ(spine.at("b_at_max"), 398.0);
  ASSERT_EQ(j.at("joints").size(), 3u);
  EXPECT_EQ(j.at("joints").at(2).at("joint"), "Spine_End");
  EXPECT_EQ(j.at("joints").at(2).at("end_site"), true);
  EXPECT_EQ(j.at("joints").at(2).at("offset_difference"), 0.0);
  EXPECT_EQ(j.at("markers"), nlohmann::json::array());
}

TEST(CompareCli, SkeletonMismatchIsAFailureNamingTheJoint) {
  const fs::path dir = scratch_dir();
  const fs::path a = write_bvh(dir, "a.bvh", kFrames);
  std::string renamed(kHierarchy);
  renamed.replace(renamed.find("JOINT Spine"), 11, "JOINT Chest");
  const fs::path b = write_bvh(dir, "b.bvh", kFrames, renamed);
  expect_failure({"compare", a.string(), b.string()},
                 "cannot compare " + a.string() + " (A) with " + b.string() +
                     " (B): B lacks joint Spine (A's joint 1; B has Chest there)");
  expect_failure({"compare", a.string(), b.string(), "--json"},
                 "cannot compare " + a.string() + " (A) with " + b.string() +
                     " (B): B lacks joint Spine (A's joint 1; B has Chest there)");
}

TEST(CompareCli, FrameCountMismatchIsAFailureNamingBoth) {
  const fs::path dir = scratch_dir();
  const fs::path a = write_bvh(dir, "a.bvh", kFrames);
  std::string three(kFrames);
  three.replace(three.find("Frames: 4"), 9, "Frames: 3");
  three.erase(three.rfind("2.5 2 3 13"));
  const fs::path b = write_bvh(dir, "b.bvh", three);
  expect_failure(
      {"compare", a.string(), b.string()},
      "cannot compare " + a.string() + " (A) with " + b.string() + " (B): A has 4 frames, B 3");
}

TEST(CompareCli, UnreadableInputIsAFailure) {
  const fs::path dir = scratch_dir();
  const fs::path a = write_bvh(dir, "a.bvh", kFrames);
  const RunResult run = run_keyfit({"compare", a.string(), (dir / "missing.bvh").string()});
  EXPECT_EQ(run.exit_code, 1) << describe(run);
  EXPECT_EQ(run.err.rfind("keyfit: error: " + (dir / "missing.bvh").string(), 0), 0u) << run.err;
  EXPECT_EQ(run.out, "");
}

TEST(CompareCli, UsageErrors) {
  const fs::path dir = scratch_dir();
  const std::string a = write_bvh(dir, "a.bvh", kFrames).string();
  expect_usage_error({"compare", a}, "B is required");
  expect_usage_error(
      {"compare", a, "b.txt"},
      "unknown input format '.txt'; expected .bvh, .json, .gltf, .glb, .c3d or .amc");
  expect_usage_error({"compare", a, a, "--top", "-1"},
                     "--top: expected a number of rows, 0 or more (0: all), got -1");
  expect_usage_error({"compare", a, a, "--fps", "30"},
                     "--fps applies to .amc input, which stores no frame rate; " + a +
                         " is BVH, which stores its own");
}

// The reduction bounds every frame by its tolerance: its key file, read back as curves and
// compared with the capture, must be within it on every channel, and give the summary's figures.
TEST(CompareCli, BvhAgainstItsKeyFileIsWithinTheReductionsTolerance) {
  KEYFIT_REQUIRE_MOCAP("bvh");
  const fs::path input = testing::mocap_dir("bvh") / "bandai1_walk_normal_001.bvh";
  const fs::path dir = scratch_dir();
  const fs::path keys = dir / "k.json";
  const fs::path summary = dir / "s.json";
  const RunResult reduced = run_keyfit({"reduce", input.string(), "-o", keys.string(), "--summary",
                                        summary.string(), "--rotation-tolerance", "0.5", "-q"});
  ASSERT_EQ(reduced.exit_code, 0) << describe(reduced);
  const RunResult run = run_keyfit({"compare", input.string(), keys.string(), "--json"});
  ASSERT_EQ(run.exit_code, 0) << describe(run);
  const nlohmann::json c = nlohmann::json::parse(run.out);
  const nlohmann::json s = nlohmann::json::parse(read_file(summary));
  ASSERT_EQ(c.at("channels").size(), s.at("channels").size());
  EXPECT_EQ(c.at("frames"), s.at("frames"));
  EXPECT_EQ(c.at("b").at("format"), "keyfit keys");
  for (std::size_t i = 0; i < c.at("channels").size(); ++i) {
    const auto& compared = c.at("channels")[i];
    const auto& fitted = s.at("channels")[i];
    SCOPED_TRACE(compared.at("channel").get<std::string>());
    EXPECT_EQ(compared.at("joint"), fitted.at("joint"));
    EXPECT_LE(compared.at("max").get<double>(), fitted.at("tolerance").get<double>() + 1e-9);
    EXPECT_NEAR(compared.at("max").get<double>(), fitted.at("max").get<double>(), 1e-9);
    EXPECT_NEAR(compared.at("rms").get<double>(), fitted.at("rms").get<double>(), 1e-9);
  }
  EXPECT_NEAR(c.at("totals").at("rotation").at("max").get<double>(),
              s.at("totals").at("rotation").at("max").get<double>(), 1e-9);
  ASSERT_EQ(c.at("joints").size(), s.at("joints").size());
  for (std::size_t i = 0; i < c.at("joints").size(); ++i) {
    EXPECT_NEAR(c.at("joints")[i].at("max").get<double>(),
                s.at("joints")[i].at("max").get<double>(), 1e-9);
  }
}

// A C3D against itself: every marker at distance 0, and its gaps (info's count) in both.
TEST(CompareCli, C3dAgainstItselfCountsItsGapsInBoth) {
  KEYFIT_REQUIRE_MOCAP("c3d");
  const std::string input =
      (testing::mocap_dir("c3d") / "btk_PiG_Motion-FlatFoot-Hole.c3d").string();
  const RunResult run = run_keyfit({"compare", input, input, "--json"});
  ASSERT_EQ(run.exit_code, 0) << describe(run);
  const RunResult info = run_keyfit({"info", input, "--json"});
  ASSERT_EQ(info.exit_code, 0) << describe(info);
  const nlohmann::json c = nlohmann::json::parse(run.out);
  const nlohmann::json i = nlohmann::json::parse(info.out);
  ASSERT_EQ(c.at("markers").size(), i.at("markers").size());
  ASSERT_GT(i.at("gap_samples").get<long long>(), 0);
  for (std::size_t m = 0; m < c.at("markers").size(); ++m) {
    const auto& marker = c.at("markers")[m];
    EXPECT_EQ(marker.at("marker"), i.at("markers")[m].at("marker"));
    EXPECT_EQ(marker.at("gaps_in_both"), i.at("markers")[m].at("gaps"));
    EXPECT_EQ(marker.at("gaps_only_in_a"), 0);
    EXPECT_EQ(marker.at("frames_compared").get<int>() + marker.at("gaps_in_both").get<int>(),
              i.at("frames").get<int>());
    EXPECT_EQ(marker.at("max"), 0.0);
  }
  EXPECT_EQ(c.at("channels"), nlohmann::json::array());
}

// --fps goes to the .amc input only (a BVH stores its own rate): an AMC converted to BVH at
// 60 fps compares equal to it at 60 fps, and at the AMC's default 120 with a frame-time warning.
TEST(CompareCli, FpsGoesToTheAmcInputOnly) {
  KEYFIT_REQUIRE_MOCAP("asf-amc");
  const std::string amc = (testing::mocap_dir("asf-amc") / "cmu_zombie.amc").string();
  const fs::path bvh = scratch_dir() / "z.bvh";
  const RunResult converted = run_keyfit({"convert", amc, bvh.string(), "--fps", "60"});
  ASSERT_EQ(converted.exit_code, 0) << describe(converted);
  const RunResult same = run_keyfit({"compare", bvh.string(), amc, "--fps", "60", "--json"});
  ASSERT_EQ(same.exit_code, 0) << describe(same);
  const nlohmann::json c = nlohmann::json::parse(same.out);
  EXPECT_EQ(c.at("warnings"), nlohmann::json::array());
  EXPECT_EQ(c.at("b").at("format"), "AMC");
  EXPECT_EQ(c.at("b").at("length_unit"), "in");
  EXPECT_EQ(c.at("totals").at("rotation").at("max"), 0.0);
  EXPECT_EQ(c.at("totals").at("translation").at("max"), 0.0);
  EXPECT_EQ(c.at("totals").at("world").at("max"), 0.0);
  const RunResult other_rate = run_keyfit({"compare", bvh.string(), amc});
  ASSERT_EQ(other_rate.exit_code, 0) << describe(other_rate);
  EXPECT_NE(other_rate.out.find("warning:     frame times differ: A 0.0166666667 s (60 fps), B "
                                "0.00833333333 s (120 fps); compared frame by frame\n"),
            std::string::npos)
      << other_rate.out;
}

// The same cross-check for markers: a C3D against its key file. Every marker is within its
// tolerance at every frame both saw, with the summary's figures, and the frames the reduction
// bridged (filled in B, gaps in A) are the gaps only in A.
TEST(CompareCli, C3dAgainstItsKeyFileIsWithinTheMarkerTolerance) {
  KEYFIT_REQUIRE_MOCAP("c3d");
  const fs::path input = testing::mocap_dir("c3d") / "c3dorg_Eb015pr_intel_float.c3d";
  const fs::path dir = scratch_dir();
  const fs::path keys = dir / "m.json";
  const fs::path summary = dir / "ms.json";
  const RunResult reduced = run_keyfit(
      {"reduce", input.string(), "-o", keys.string(), "--summary", summary.string(), "-q"});
  ASSERT_EQ(reduced.exit_code, 0) << describe(reduced);
  const RunResult run = run_keyfit({"compare", input.string(), keys.string(), "--json"});
  ASSERT_EQ(run.exit_code, 0) << describe(run);
  const nlohmann::json c = nlohmann::json::parse(run.out);
  const nlohmann::json s = nlohmann::json::parse(read_file(summary)).at("markers");
  ASSERT_EQ(c.at("markers").size(), s.at("markers").size());
  int filled = 0;
  int only_in_a = 0;
  for (std::size_t m = 0; m < c.at("markers").size(); ++m) {
    const auto& compared = c.at("markers")[m];
    const auto& fitted = s.at("markers")[m];
    SCOPED_TRACE(compared.at("marker").get<std::string>());
    EXPECT_EQ(compared.at("marker"), fitted.at("marker"));
    EXPECT_LE(compared.at("max").get<double>(), fitted.at("tolerance").get<double>() + 1e-9);
    EXPECT_NEAR(compared.at("max").get<double>(), fitted.at("max").get<double>(), 1e-9);
    EXPECT_NEAR(compared.at("rms").get<double>(), fitted.at("rms").get<double>(), 1e-9);
    EXPECT_EQ(compared.at("frames_compared"), fitted.at("seen"));
    filled += fitted.at("filled_frames").get<int>();
    only_in_a += compared.at("gaps_only_in_a").get<int>();
  }
  EXPECT_GT(filled, 0);  // the file has a bridged gap, so the count is checked
  EXPECT_EQ(only_in_a, filled);
}

}  // namespace
}  // namespace keyfit
