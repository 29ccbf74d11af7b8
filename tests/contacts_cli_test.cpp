// Contacts in a reduction: the figures reduce() fills, the summary, the options and the contacts
// file.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "keyfit/contacts.h"
#include "keyfit/kinematics.h"
#include "keyfit/reduce.h"
#include "keyfit/sample.h"
#include "test_support.h"

namespace keyfit {
namespace {

using testing::describe;
using testing::run_keyfit;

void expect_same(const std::vector<Skating>& a, const std::vector<Skating>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].joint, b[i].joint);
    EXPECT_EQ(a[i].contacts, b[i].contacts);
    EXPECT_EQ(a[i].frames, b[i].frames);
    EXPECT_DOUBLE_EQ(a[i].distance, b[i].distance);
  }
}

SampleOptions short_sample() {
  SampleOptions options;
  options.duration_seconds = 4;
  options.frames_per_second = 30;
  return options;
}

TEST(ReduceContacts, FindsMeasuresAndHandsOverTheContacts) {
  const Clip clip = make_sample_clip(short_sample());
  ReduceSettings settings;
  settings.bounds.rotation = 0.5;
  settings.bounds.translation = 0.5;
  Result<Reduction> reduction = reduce(clip, settings);
  ASSERT_TRUE(reduction.ok()) << reduction.error().message;
  ASSERT_TRUE(reduction->contacts.has_value());
  const ContactFigures& contacts = *reduction->contacts;
  Result<std::vector<ContactSpan>> detected = detect_contacts(clip, {});
  ASSERT_TRUE(detected.ok());
  EXPECT_EQ(contacts.spans, *detected);
  EXPECT_FALSE(contacts.spans.empty());
  EXPECT_EQ(contacts.up_axis, 1);
  EXPECT_TRUE(contacts.kept);
  // The sample's jitter (0.25 deg a channel) moves its feet by more than 0.0025 body sizes: the
  // tolerance is then the jitter bound, above that default.
  EXPECT_GT(contacts.tolerance, 0.0025 * body_size(clip.skeleton));
  EXPECT_LT(contacts.tolerance, 0.05 * body_size(clip.skeleton));
  ASSERT_EQ(contacts.input.size(), 4u);  // both feet and both toe joints
  ASSERT_EQ(contacts.output.size(), 4u);
  expect_same(contacts.input, foot_skating(reduction->target, contacts.spans, 1));
  expect_same(contacts.output, foot_skating(sample_reduction(*reduction), contacts.spans, 1));
  EXPECT_GT(contacts.max_error, 0.0);
  EXPECT_LE(contacts.max_error, reduction->max_joint_error);
}

TEST(ReduceContacts, NoContactsKeepsThemUnkeptAndThePaperNeverKeeps) {
  const Clip clip = make_sample_clip(short_sample());
  ReduceSettings settings;
  settings.contacts.keep = false;
  Result<Reduction> reduction = reduce(clip, settings);
  ASSERT_TRUE(reduction.ok());
  ASSERT_TRUE(reduction->contacts.has_value());
  EXPECT_FALSE(reduction->contacts->kept);
  EXPECT_FALSE(reduction->contacts->spans.empty());
}

TEST(ReduceContacts, NoneWithoutContactJointsAndAnErrorForAnUnmatchedPattern) {
  Clip clip = make_sample_clip(short_sample());
  int n = 0;
  for (Joint& joint : clip.skeleton.joints) joint.name = "bone" + std::to_string(n++);
  Result<Reduction> reduction = reduce(clip, {});
  ASSERT_TRUE(reduction.ok()) << reduction.error().message;
  EXPECT_FALSE(reduction->contacts.has_value());
  ReduceSettings settings;
  settings.contacts.detection.joints = {"LeftFoot"};
  Result<Reduction> refused = reduce(clip, settings);
  ASSERT_FALSE(refused.ok());
  EXPECT_NE(refused.error().message.find("'LeftFoot'"), std::string::npos);
}

TEST(ReduceContacts, GivenSpansAreCheckedAgainstTheClip) {
  const Clip clip = make_sample_clip(short_sample());
  ReduceSettings settings;
  settings.contacts.spans = std::vector<ContactSpan>{{3, 0, clip.frame_count}};
  Result<Reduction> refused = reduce(clip, settings);
  ASSERT_FALSE(refused.ok());
  EXPECT_NE(refused.error().message.find("outside the clip"), std::string::npos);
  settings.contacts.spans = std::vector<ContactSpan>{{3, 10, 20}};
  Result<Reduction> given = reduce(clip, settings);
  ASSERT_TRUE(given.ok());
  EXPECT_EQ(given->contacts->spans, *settings.contacts.spans);
}

std::filesystem::path sample_file(const std::filesystem::path& dir) {
  const std::filesystem::path path = dir / "walk.bvh";
  const testing::RunResult run =
      run_keyfit({"sample", "--duration", "4", "--fps", "30", path.string()});
  EXPECT_EQ(run.exit_code, 0) << describe(run);
  return path;
}

TEST(ContactsCli, SummaryListsContactsAndTheFilesHoldThem) {
  const std::filesystem::path dir = testing::scratch_dir();
  const std::filesystem::path input = sample_file(dir);
  const std::string contacts = (dir / "walk.contacts.json").string();
  const std::string keys = (dir / "walk.json").string();
  const std::string summary = (dir / "summary.json").string();
  const testing::RunResult run =
      run_keyfit({"reduce", input.string(), "-o", contacts, "-o", keys, "--summary", summary, "-q",
                  "--rotation-tolerance", "0.5", "--translation-tolerance", "0.5"});
  ASSERT_EQ(run.exit_code, 0) << describe(run);
  EXPECT_NE(run.out.find("contacts:      up y, tolerance "), std::string::npos) << run.out;
  EXPECT_NE(run.out.find(" units, kept\n"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("  LeftFoot:"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("contact error: max"), std::string::npos) << run.out;

  const nlohmann::json file = nlohmann::json::parse(testing::read_file(contacts));
  EXPECT_EQ(file["format"], "keyfit.contacts");
  EXPECT_EQ(file["version"], 1);
  EXPECT_EQ(file["up_axis"], "y");
  ASSERT_TRUE(file["joints"].contains("RightToeBase"));
  const nlohmann::json& first = file["joints"]["RightToeBase"][0];
  EXPECT_LE(first["frames"][0].get<int>(), 2);  // standing at the start
  EXPECT_DOUBLE_EQ(first["seconds"][1].get<double>(), first["frames"][1].get<int>() / 30.0);
  // The key file is still the key file.
  EXPECT_EQ(nlohmann::json::parse(testing::read_file(keys))["format"], "keyfit.keys");

  const nlohmann::json figures = nlohmann::json::parse(testing::read_file(summary))["contacts"];
  EXPECT_EQ(figures["kept"], true);
  EXPECT_EQ(figures["joints"]["RightToeBase"]["spans"][0][1], first["frames"][1]);
  EXPECT_TRUE(figures["joints"]["LeftFoot"]["skating_output"].is_number());
  EXPECT_TRUE(figures["max_error"].is_number());
}

TEST(ContactsCli, OptionsReachTheDetection) {
  const std::filesystem::path dir = testing::scratch_dir();
  const std::filesystem::path input = sample_file(dir);
  const std::string summary = (dir / "summary.json").string();
  const testing::RunResult run = run_keyfit({"reduce",
                                             input.string(),
                                             "-o",
                                             (dir / "k.json").string(),
                                             "--summary",
                                             summary,
                                             "-q",
                                             "--contact-joints",
                                             "lefttoeb?se,RightFoot",
                                             "--no-contacts",
                                             "--contact-tolerance",
                                             "0.3",
                                             "--contact-speed",
                                             "0.1",
                                             "--contact-height",
                                             "0.05",
                                             "--contact-hysteresis",
                                             "1.2",
                                             "--contact-min-duration",
                                             "0.2",
                                             "--up-axis",
                                             "y"});
  ASSERT_EQ(run.exit_code, 0) << describe(run);
  const nlohmann::json figures = nlohmann::json::parse(testing::read_file(summary))["contacts"];
  EXPECT_EQ(figures["kept"], false);
  EXPECT_EQ(figures["tolerance"], 0.3);
  std::vector<std::string> joints;
  for (const auto& [name, value] : figures["joints"].items()) joints.push_back(name);
  EXPECT_EQ(joints, (std::vector<std::string>{"LeftToeBase", "RightFoot"}));
}

TEST(ContactsCli, BadContactOptionsAreErrors) {
  const std::filesystem::path dir = testing::scratch_dir();
  const std::filesystem::path input = sample_file(dir);
  const std::string out = (dir / "k.json").string();
  for (const std::vector<std::string>& extra : {std::vector<std::string>{"--up-axis", "w"},
                                                {"--contact-speed", "0"},
                                                {"--contact-hysteresis", "0.5"},
                                                {"--contact-min-duration", "-1"}}) {
    std::vector<std::string> arguments = {"reduce", input.string(), "-o", out};
    arguments.insert(arguments.end(), extra.begin(), extra.end());
    const testing::RunResult run = run_keyfit(arguments);
    EXPECT_EQ(run.exit_code, 2) << describe(run);
  }
  const testing::RunResult unmatched =
      run_keyfit({"reduce", input.string(), "-o", out, "--contact-joints", "Paw"});
  EXPECT_EQ(unmatched.exit_code, 1) << describe(unmatched);
  EXPECT_NE(unmatched.err.find("'Paw'"), std::string::npos) << unmatched.err;
  EXPECT_FALSE(std::filesystem::exists(out));
}

}  // namespace
}  // namespace keyfit
