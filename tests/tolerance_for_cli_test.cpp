// `keyfit reduce --tolerance-for PATTERN:KEY=VALUE,...` and per-joint rules in batch settings
// files, run as a user would: the rules reach the matched channels, the printed summary and
// the summary file say which tolerance each channel used, bad words are usage errors.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "test_support.h"

namespace keyfit {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using testing::describe;
using testing::read_file;
using testing::run_keyfit;
using testing::RunResult;
using testing::scratch_dir;
using testing::write_file;

fs::path sample(const fs::path& path, int seed = 1) {
  fs::create_directories(path.parent_path());
  const RunResult run = run_keyfit(
      {"sample", path.string(), "--seed", std::to_string(seed), "--duration", "1", "--fps", "30"});
  EXPECT_EQ(run.exit_code, 0) << describe(run);
  return path;
}

// The channel of `joint` named `channel` ("Zrotation") in a keyfit.summary document.
json channel_of(const json& summary, const std::string& joint, const std::string& channel) {
  for (const json& c : summary.at("channels")) {
    if (c.at("joint") == joint && c.at("channel") == channel) return c;
  }
  ADD_FAILURE() << joint << " " << channel << " not in the summary";
  return json::object();
}

TEST(ToleranceForCli, RulesReachTheMatchedChannelsAndTheSummarySaysSo) {
  const fs::path dir = scratch_dir();
  const fs::path input = sample(dir / "walk.bvh");
  const fs::path summary = dir / "walk.summary.json";
  const RunResult run = run_keyfit({"reduce", input.string(), "-o", (dir / "walk.json").string(),
                                    "--summary", summary.string(), "--rotation-tolerance", "1",
                                    "--tolerance-for", "*Foot*:rotation=0.25", "--tolerance-for",
                                    "Left*:rotation=0.1,translation=0.05"});
  SCOPED_TRACE(describe(run));
  ASSERT_EQ(run.exit_code, 0);
  const json s = json::parse(read_file(summary));
  EXPECT_EQ(s.at("settings").at("joint_bounds"),
            json::parse(R"([{"pattern": "*Foot*", "rotation": 0.25},
                            {"pattern": "Left*", "rotation": 0.1, "translation": 0.05}])"));
  const json right = channel_of(s, "RightFoot", "Xrotation");
  EXPECT_EQ(right.at("tolerance"), 0.25);
  EXPECT_EQ(right.at("tolerance_source"), "given");
  EXPECT_EQ(right.at("tolerance_rule"), "*Foot*");
  EXPECT_LE(right.at("max").get<double>(), 0.25 + 1e-9);
  const json left = channel_of(s, "LeftFoot", "Xrotation");  // the later rule wins
  EXPECT_EQ(left.at("tolerance"), 0.1);
  EXPECT_EQ(left.at("tolerance_rule"), "Left*");
  EXPECT_LE(left.at("max").get<double>(), 0.1 + 1e-9);
  const json hips = channel_of(s, "Hips", "Xrotation");
  EXPECT_EQ(hips.at("tolerance"), 1.0);
  EXPECT_EQ(hips.at("tolerance_source"), "given");
  EXPECT_EQ(hips.at("tolerance_rule"), nullptr);
  const json hips_x = channel_of(s, "Hips", "Xposition");
  EXPECT_EQ(hips_x.at("tolerance_source"), "automatic");
  int left_rotations = 0;
  for (const json& c : s.at("channels")) {
    left_rotations += c.at("tolerance_rule") == "Left*" && c.at("kind") == "rotation";
  }
  // Printed: a source column, and a line per rule with what it set where.
  EXPECT_NE(run.out.find("source"), std::string::npos);
  EXPECT_NE(run.out.find("tolerance for *Foot*: rotation 0.25 deg on 3 channels\n"),
            std::string::npos);
  EXPECT_NE(run.out.find(fmt::format("tolerance for Left*: rotation 0.1 deg on {} channels\n",
                                     left_rotations)),
            std::string::npos);
}

TEST(ToleranceForCli, AJointRuleIsHeldAndReported) {
  const fs::path dir = scratch_dir();
  const fs::path input = sample(dir / "walk.bvh");
  const fs::path summary = dir / "walk.summary.json";
  const RunResult run =
      run_keyfit({"reduce", input.string(), "-o", (dir / "walk.json").string(), "--summary",
                  summary.string(), "-q", "--tolerance-for", "LeftHand:joint=0.3"});
  SCOPED_TRACE(describe(run));
  ASSERT_EQ(run.exit_code, 0);
  const json s = json::parse(read_file(summary));
  for (const json& joint : s.at("joints")) {
    if (joint.at("joint") == "LeftHand") {
      EXPECT_LE(joint.at("max").get<double>(), 0.3);
    }
  }
  EXPECT_EQ(channel_of(s, "LeftForeArm", "Zrotation").at("tolerance_source"), "joint");
  EXPECT_EQ(channel_of(s, "LeftForeArm", "Zrotation").at("tolerance_rule"), "LeftHand");
  EXPECT_EQ(channel_of(s, "RightForeArm", "Zrotation").at("tolerance_source"), "automatic");
  EXPECT_NE(run.out.find("tolerance for LeftHand: joint 0.3 units on 1 joint (max "),
            std::string::npos);
}

TEST(ToleranceForCli, QuaternionKeysHoldTheRuleToo) {
  const fs::path dir = scratch_dir();
  const fs::path input = sample(dir / "walk.bvh");
  const fs::path summary = dir / "walk.summary.json";
  const RunResult run =
      run_keyfit({"reduce", input.string(), "-o", (dir / "walk.glb").string(), "--summary",
                  summary.string(), "-q", "--tolerance-for", "*Foot*:rotation=0.25"});
  SCOPED_TRACE(describe(run));
  ASSERT_EQ(run.exit_code, 0);
  const json s = json::parse(read_file(summary));
  int feet = 0;
  for (const json& track : s.at("quaternion").at("tracks")) {
    const std::string joint = track.at("joint");
    if (track.at("kind") != "rotation") continue;
    if (joint == "LeftFoot" || joint == "RightFoot") {
      ++feet;
      EXPECT_EQ(track.at("tolerance"), 0.25) << joint;
      EXPECT_LE(track.at("max").get<double>(), 0.25 + 1e-9) << joint;
    } else {
      EXPECT_GT(track.at("tolerance").get<double>(), 0.25) << joint;  // automatic: looser
    }
  }
  EXPECT_EQ(feet, 2);
}

TEST(ToleranceForCli, BadWordsAreUsageErrorsNamingThem) {
  const fs::path dir = scratch_dir();
  const fs::path input = sample(dir / "walk.bvh");
  const fs::path output = dir / "walk.json";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"*Foot*", "'*Foot*' is not PATTERN:KEY=VALUE,..."},
      {":rotation=1", "':rotation=1' is not PATTERN:KEY=VALUE,..."},
      {"*Foot*:", "'*Foot*:' sets no tolerance"},
      {"*Foot*:rotaton=0.1",
       "'*Foot*:rotaton=0.1': unknown key 'rotaton'; expected rotation, "
       "translation, joint, marker or contact"},
      {"*Foot*:rotation=-1",
       "'*Foot*:rotation=-1': rotation: expected a positive number, got '-1'"},
      {"*Foot*:rotation=0.1x", "rotation: expected a positive number, got '0.1x'"},
      {"*Foot*:rotation", "'*Foot*:rotation': 'rotation' is not KEY=VALUE"},
      {"*Foot*:rotation=1,rotation=2", "'rotation' is given twice"},
  };
  for (const auto& [word, message] : cases) {
    const RunResult run =
        run_keyfit({"reduce", input.string(), "-o", output.string(), "--tolerance-for", word});
    EXPECT_EQ(run.exit_code, 2) << word << describe(run);
    EXPECT_NE(run.err.find(message), std::string::npos) << word << describe(run);
    EXPECT_FALSE(fs::exists(output)) << word;
  }
  const RunResult paper = run_keyfit({"reduce", input.string(), "-o", output.string(), "--method",
                                      "paper", "--tolerance-for", "*Foot*:rotation=1"});
  EXPECT_EQ(paper.exit_code, 2) << describe(paper);
  EXPECT_NE(paper.err.find("--tolerance-for applies to the default method"), std::string::npos);
}

TEST(ToleranceForCli, APatternThatMatchesNothingFailsTheRun) {
  const fs::path dir = scratch_dir();
  const fs::path input = sample(dir / "walk.bvh");
  const fs::path output = dir / "walk.json";
  // Everything before the last ':' is the pattern: namespaced names work.
  const RunResult run = run_keyfit({"reduce", input.string(), "-o", output.string(),
                                    "--tolerance-for", "mixamorig:*Foot*:rotation=0.2"});
  EXPECT_EQ(run.exit_code, 1) << describe(run);
  EXPECT_NE(run.err.find("joint_bounds[0] (\"mixamorig:*Foot*\"): the pattern matches no joint "
                         "and no marker of the clip"),
            std::string::npos)
      << describe(run);
  EXPECT_FALSE(fs::exists(output));
}

TEST(ToleranceForCli, BatchSettingsFilesAddRulesTheLaterWinning) {
  const fs::path dir = scratch_dir();
  const fs::path lib = dir / "lib";
  sample(lib / "a.bvh", 1);
  sample(lib / "b.bvh", 2);
  sample(lib / "sub" / "c.bvh", 3);
  const fs::path all = dir / "all.json";
  write_file(all, R"({"rotation-tolerance": 1,
                      "joints": {"*Foot*": {"rotation": 0.3}, "Hips": {"translation": 0.4}}})");
  write_file(lib / "b.keyfit-settings.json", R"({"tolerance-for": ["RightFoot:rotation=0.2"]})");
  write_file(lib / "sub" / "c.keyfit-settings.json", R"({"joints": {"*Foot*": {"rotaton": 0.1}}})");
  const fs::path summary = dir / "batch.json";
  const RunResult run = run_keyfit({"reduce", lib.string(), "-o", (dir / "out").string() + "/",
                                    "--settings", all.string(), "--tolerance-for",
                                    "LeftFoot:rotation=0.15", "--summary", summary.string(), "-q"});
  SCOPED_TRACE(describe(run));
  EXPECT_EQ(run.exit_code, 1);  // c's settings file has a bad key
  const json document = json::parse(read_file(summary));
  const auto file = [&](const std::string& name) {
    for (const json& entry : document.at("files")) {
      if (entry.at("input").get<std::string>().ends_with(name)) return entry;
    }
    ADD_FAILURE() << name;
    return json::object();
  };
  const json a = file("a.bvh").at("summary");
  const json b = file("b.bvh").at("summary");
  // --settings, then the command line, then the file beside the input: in that order.
  EXPECT_EQ(a.at("settings").at("joint_bounds"),
            json::parse(R"([{"pattern": "*Foot*", "rotation": 0.3},
                            {"pattern": "Hips", "translation": 0.4},
                            {"pattern": "LeftFoot", "rotation": 0.15}])"));
  EXPECT_EQ(b.at("settings").at("joint_bounds").size(), 4u);
  EXPECT_EQ(channel_of(a, "RightFoot", "Zrotation").at("tolerance"), 0.3);
  EXPECT_EQ(channel_of(a, "LeftFoot", "Zrotation").at("tolerance"), 0.15);
  EXPECT_EQ(channel_of(b, "RightFoot", "Zrotation").at("tolerance"), 0.2);
  EXPECT_EQ(channel_of(b, "RightFoot", "Zrotation").at("tolerance_rule"), "RightFoot");
  EXPECT_EQ(channel_of(b, "Hips", "Xposition").at("tolerance"), 0.4);
  EXPECT_EQ(channel_of(b, "Hips", "Zrotation").at("tolerance"), 1.0);
  const json c = file("c.bvh");
  EXPECT_EQ(c.at("status"), "failed");
  EXPECT_EQ(c.at("error"), (lib / "sub" / "c.keyfit-settings.json").string() +
                               ": \"joints\": '*Foot*:rotaton=0.1': unknown key 'rotaton'; "
                               "expected rotation, translation, joint, marker or contact");
}

}  // namespace
}  // namespace keyfit
