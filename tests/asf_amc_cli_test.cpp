// The program with AMC input: --skeleton and --fps on info, convert and reduce, the .asf found
// beside the .amc, and the usage errors of those options with formats that do not take them.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "keyfit/io/bvh.h"
#include "test_support.h"

namespace keyfit {
namespace {

namespace fs = std::filesystem;
using testing::describe;
using testing::run_keyfit;
using testing::RunResult;
using testing::scratch_dir;
using testing::write_file;

constexpr std::string_view kAsf =
    ":units\n  length 1\n  angle deg\n"
    ":root\n  order TX TY TZ RX RY RZ\n  axis XYZ\n  position 0 0 0\n  orientation 0 0 0\n"
    ":bonedata\n"
    "  begin\n    name leg\n    direction 0 -1 0\n    length 30\n    axis 0 0 0 XYZ\n"
    "    dof rx\n  end\n"
    ":hierarchy\n  begin\n    root leg\n  end\n";

// 12 frames: the root rises, the leg swings.
std::string amc_text() {
  std::string out = ":FULLY-SPECIFIED\n:DEGREES\n";
  for (int f = 1; f <= 12; ++f) {
    out += std::to_string(f) + "\nroot 0 " + std::to_string(30 + f) + " 0 0 0 0\nleg " +
           std::to_string(2 * f) + "\n";
  }
  return out;
}

void expect_usage_error(const std::vector<std::string>& arguments, const std::string& message) {
  const RunResult run = run_keyfit(arguments);
  SCOPED_TRACE(describe(run));
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_EQ(run.err, "keyfit: error: " + message + "\nRun 'keyfit " + arguments[0] +
                         " --help' for usage.\n");
  EXPECT_EQ(run.out, "");
}

TEST(CliAsfAmc, InfoNamesTheSkeletonAndTheRate) {
  const fs::path dir = scratch_dir();
  write_file(dir / "walk.asf", kAsf);
  write_file(dir / "walk.amc", amc_text());
  const RunResult run = run_keyfit({"info", (dir / "walk.amc").string()});
  SCOPED_TRACE(describe(run));
  ASSERT_EQ(run.exit_code, 0);
  EXPECT_NE(run.out.find("format:     AMC\n"), std::string::npos);
  EXPECT_NE(run.out.find("skeleton:   " + (dir / "walk.asf").string() + "\n"), std::string::npos);
  EXPECT_NE(run.out.find("frames:     12\n"), std::string::npos);
  EXPECT_NE(run.out.find("frame rate: 120 fps (frame time 0.00833333333 s; AMC stores none: the "
                         "default, --fps to change)\n"),
            std::string::npos);
  EXPECT_NE(run.out.find("joints:     2 (+1 end sites)\n"), std::string::npos);
  EXPECT_NE(run.out.find("unit:       in (declared by the file)\n"), std::string::npos);
  EXPECT_NE(run.out.find("leg.Xrotation"), std::string::npos);

  const RunResult json = run_keyfit({"info", "--json", "--fps", "30", (dir / "walk.amc").string()});
  ASSERT_EQ(json.exit_code, 0) << describe(json);
  const auto facts = nlohmann::json::parse(json.out);
  EXPECT_EQ(facts["format"], "AMC");
  EXPECT_EQ(facts["skeleton"], (dir / "walk.asf").string());
  EXPECT_EQ(facts["frame_rate"], 30.0);
  EXPECT_EQ(facts["frame_rate_source"], "given");
}

TEST(CliAsfAmc, ConvertWritesTheRateAndTheGivenSkeleton) {
  const fs::path dir = scratch_dir();
  write_file(dir / "body.asf", kAsf);
  write_file(dir / "take1.amc", amc_text());
  const fs::path out = dir / "take1.bvh";
  const RunResult run = run_keyfit({"convert", (dir / "take1.amc").string(), out.string(),
                                    "--skeleton", (dir / "body.asf").string(), "--fps", "60"});
  ASSERT_EQ(run.exit_code, 0) << describe(run);
  Result<Clip> clip = bvh::read_file(out);
  ASSERT_TRUE(clip.ok()) << clip.error().message;
  EXPECT_DOUBLE_EQ(clip->frame_time, 1.0 / 60);
  EXPECT_EQ(clip->frame_count, 12);
  EXPECT_EQ(clip->channel_count(), 9);
  EXPECT_DOUBLE_EQ(clip->channel(1)[11], 42.0);  // root.Yposition on frame 12
}

TEST(CliAsfAmc, ReduceReadsAmc) {
  const fs::path dir = scratch_dir();
  write_file(dir / "walk.asf", kAsf);
  write_file(dir / "walk.amc", amc_text());
  const fs::path keys = dir / "walk.json";
  const RunResult run = run_keyfit({"reduce", (dir / "walk.amc").string(), "-o", keys.string()});
  ASSERT_EQ(run.exit_code, 0) << describe(run);
  EXPECT_TRUE(fs::exists(keys));
  const auto json = nlohmann::json::parse(testing::read_file(keys));
  EXPECT_EQ(json["frame_count"], 12);
}

TEST(CliAsfAmc, NoSkeletonIsAClearFailure) {
  const fs::path dir = scratch_dir();
  write_file(dir / "take2.amc", amc_text());
  const fs::path out = dir / "take2.bvh";
  const RunResult run = run_keyfit({"convert", (dir / "take2.amc").string(), out.string()});
  SCOPED_TRACE(describe(run));
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_EQ(run.err, "keyfit: error: " + (dir / "take2.amc").string() +
                         ": no skeleton file given and none beside it: looked for take2.asf or "
                         "take2.ASF in " +
                         dir.string() + "; name one with --skeleton FILE.asf\n");
  EXPECT_FALSE(fs::exists(out));
  const RunResult missing =
      run_keyfit({"info", (dir / "take2.amc").string(), "--skeleton", (dir / "none.asf").string()});
  EXPECT_EQ(missing.exit_code, 1) << describe(missing);
  EXPECT_NE(missing.err.find((dir / "none.asf").string()), std::string::npos);
}

TEST(CliAsfAmc, OptionsForOtherFormatsAreUsageErrors) {
  const fs::path dir = scratch_dir();
  const std::string bvh = (dir / "a.bvh").string();
  ASSERT_EQ(run_keyfit({"sample", "--duration", "1", bvh}).exit_code, 0);
  write_file(dir / "walk.asf", kAsf);
  write_file(dir / "walk.amc", amc_text());
  const std::string amc = (dir / "walk.amc").string();
  const std::string fps_message = "--fps applies to .amc input, which stores no frame rate; " +
                                  bvh + " is BVH, which stores its own";
  expect_usage_error({"info", bvh, "--fps", "30"}, fps_message);
  expect_usage_error({"convert", bvh, (dir / "b.bvh").string(), "--fps", "30"}, fps_message);
  expect_usage_error({"reduce", bvh, "-o", (dir / "k.json").string(), "--fps", "30"}, fps_message);
  expect_usage_error({"info", bvh, "--skeleton", (dir / "walk.asf").string()},
                     "--skeleton applies to .amc input, which has no skeleton inside; " + bvh +
                         " is BVH, which has its own");
  expect_usage_error(
      {"info", amc, "--skeleton", bvh},
      "--skeleton " + bvh + ": unknown skeleton format '.bvh'; expected a .asf file");
  for (const char* bad : {"0", "-1", "nan", "inf", "fast"}) {
    const RunResult run = run_keyfit({"info", amc, "--fps", bad});
    EXPECT_EQ(run.exit_code, 2) << bad << describe(run);
  }
  EXPECT_FALSE(fs::exists(dir / "b.bvh"));
  EXPECT_FALSE(fs::exists(dir / "k.json"));
}

}  // namespace
}  // namespace keyfit
