// Key budgets (KeyBudget): every tolerance scaled together until the keys fit the budget.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "keyfit/io/bvh.h"
#include "keyfit/reduce.h"
#include "keyfit/sample.h"
#include "test_support.h"

namespace keyfit {
namespace {

Clip walk() {
  SampleOptions options;
  options.duration_seconds = 1.5;
  return make_sample_clip(options);
}

// Without contact keeping, whose keys no scale removes (a test below keeps them).
ReduceSettings without_contacts() {
  ReduceSettings settings;
  settings.contacts.keep = false;
  return settings;
}

ReduceSettings with_share(double share, KeySharing keys = KeySharing::channel) {
  ReduceSettings settings = without_contacts();
  settings.keys = keys;
  settings.budget.share = share;
  return settings;
}

// The budget is met, said, and its scale is the ratio of every channel's tolerance to the
// tolerance without a budget.
void expect_budget_met(const Clip& clip, const ReduceSettings& settings) {
  const Result<Reduction> done = reduce(clip, settings);
  ASSERT_TRUE(done) << done.error().message;
  ASSERT_TRUE(done->budget);
  const long long allowed = settings.budget.keys_for(done->total.samples);
  EXPECT_EQ(done->budget->max_keys, allowed);
  EXPECT_LE(done->total.keys, allowed);
  EXPECT_LE(done->budget->fits, 16);
  ReduceSettings unbudgeted = settings;
  unbudgeted.budget = {};
  const Result<Reduction> plain = reduce(clip, unbudgeted);
  ASSERT_TRUE(plain);
  const double scale = done->budget->tolerance_scale;
  for (std::size_t c = 0; c < done->channels.size(); ++c) {
    EXPECT_NEAR(done->channels[c].tolerance, scale * plain->channels[c].tolerance,
                1e-9 * done->channels[c].tolerance)
        << "channel " << c;
  }
}

TEST(KeyBudget, MetOnTheSampleInEveryKeyMode) {
  const Clip clip = walk();
  for (KeySharing keys : {KeySharing::channel, KeySharing::joint, KeySharing::pose}) {
    SCOPED_TRACE(std::string(key_sharing_name(keys)));
    expect_budget_met(clip, with_share(0.05, keys));
    ReduceSettings settings = without_contacts();
    settings.keys = keys;
    settings.budget.max_keys = 2000;
    expect_budget_met(clip, settings);
  }
}

TEST(KeyBudget, MetOnASharedBvhInEveryKeyMode) {
  KEYFIT_REQUIRE_MOCAP("bvh");
  const Result<Clip> clip =
      bvh::read_file(testing::mocap_dir("bvh") / "bandai1_walk_normal_001.bvh");
  ASSERT_TRUE(clip) << clip.error().message;
  for (KeySharing keys : {KeySharing::channel, KeySharing::joint, KeySharing::pose}) {
    SCOPED_TRACE(std::string(key_sharing_name(keys)));
    expect_budget_met(*clip, with_share(0.05, keys));
  }
}

TEST(KeyBudget, ALargerBudgetHasTighterTolerancesAndNoLargerError) {
  const Clip clip = walk();
  const Result<Reduction> small = reduce(clip, with_share(0.03));
  const Result<Reduction> large = reduce(clip, with_share(0.06));
  ASSERT_TRUE(small && large);
  EXPECT_GT(large->total.keys, small->total.keys);
  EXPECT_LT(large->budget->tolerance_scale, small->budget->tolerance_scale);
  EXPECT_LE(large->rotation.max, small->rotation.max);
  EXPECT_LE(large->max_joint_error, small->max_joint_error);
}

TEST(KeyBudget, IsDeterministic) {
  const Clip clip = walk();
  const Result<Reduction> first = reduce(clip, with_share(0.04, KeySharing::pose));
  const Result<Reduction> second = reduce(clip, with_share(0.04, KeySharing::pose));
  ASSERT_TRUE(first && second);
  EXPECT_EQ(first->budget->tolerance_scale, second->budget->tolerance_scale);
  ASSERT_EQ(first->keyed.channels.size(), second->keyed.channels.size());
  for (std::size_t c = 0; c < first->keyed.channels.size(); ++c) {
    ASSERT_EQ(first->keyed.channels[c].keys.size(), second->keyed.channels[c].keys.size());
    for (std::size_t k = 0; k < first->keyed.channels[c].keys.size(); ++k) {
      EXPECT_EQ(first->keyed.channels[c].keys[k].frame, second->keyed.channels[c].keys[k].frame);
      EXPECT_EQ(first->keyed.channels[c].keys[k].value, second->keyed.channels[c].keys[k].value);
    }
  }
}

// Contacts still hold within a budget: their tolerance is not scaled.
TEST(KeyBudget, ContactsStillHold) {
  const Clip clip = walk();
  const Result<Reduction> plain = reduce(clip, ReduceSettings{});
  ASSERT_TRUE(plain) << plain.error().message;
  ReduceSettings settings;
  settings.budget.max_keys = plain->total.keys * 9 / 10;
  const Result<Reduction> done = reduce(clip, settings);
  ASSERT_TRUE(done) << done.error().message;
  ASSERT_TRUE(done->budget && done->contacts);
  EXPECT_LE(done->total.keys, done->budget->max_keys);
  EXPECT_GT(done->budget->tolerance_scale, 1.0);
  ASSERT_FALSE(done->contacts->spans.empty());
  EXPECT_LE(done->contacts->max_error, done->contacts->tolerance * (1 + 1e-9));
}

TEST(KeyBudget, CountsQuaternionKeysWhenOnlyThoseAreFitted) {
  ReduceSettings settings = with_share(0.05);
  settings.forms = {false, true};
  const Result<Reduction> done = reduce(walk(), settings);
  ASSERT_TRUE(done) << done.error().message;
  ASSERT_TRUE(done->quaternion && done->budget);
  EXPECT_LE(done->quaternion->total.keys, done->budget->max_keys);
  EXPECT_EQ(done->budget->max_keys,
            static_cast<long long>(0.05 * static_cast<double>(done->quaternion->total.samples)));
}

TEST(KeyBudget, BadValuesAreRefusedByName) {
  const auto message = [](const ReduceSettings& settings) {
    const Status valid = settings.validate();
    return valid ? std::string() : valid.error().message;
  };
  EXPECT_NE(message(with_share(0)).find("budget.share"), std::string::npos);
  EXPECT_NE(message(with_share(1.5)).find("budget.share"), std::string::npos);
  EXPECT_EQ(message(with_share(1.0)), "");
  ReduceSettings settings;
  settings.budget.max_keys = 0;
  EXPECT_NE(message(settings).find("budget.max_keys"), std::string::npos);
  settings.budget.max_keys = 10;
  settings.budget.share = 0.1;
  EXPECT_NE(message(settings).find("not both"), std::string::npos);
  settings.budget.share.reset();
  settings.method = Method::paper;
  EXPECT_NE(message(settings).find("default method"), std::string::npos);
}

TEST(KeyBudget, BelowTheFewestKeysIsAnErrorNamingThem) {
  ReduceSettings settings = without_contacts();
  settings.keys = KeySharing::pose;
  settings.budget.max_keys = 10;
  const Clip clip = walk();
  const Result<Reduction> done = reduce(clip, settings);
  ASSERT_FALSE(done);
  // Pose keys can go no lower than a first and a last key on every channel.
  const std::string fewest = std::to_string(2 * clip.channel_count());
  EXPECT_NE(done.error().message.find("below the fewest keys this clip can have: " + fewest),
            std::string::npos)
      << done.error().message;
}

TEST(KeyBudgetCli, ReportsTheScaleInTheSummaryAndItsJson) {
  const std::filesystem::path dir = testing::scratch_dir();
  const std::string input = (dir / "budget_walk.bvh").string();
  ASSERT_EQ(testing::run_keyfit({"sample", input, "--duration", "1.5"}).exit_code, 0);
  const std::string summary = (dir / "budget_summary.json").string();
  const testing::RunResult run =
      testing::run_keyfit({"reduce", input, "-o", (dir / "budget_keys.json").string(),
                           "--key-share", "0.05", "--no-contacts", "--summary", summary, "-q"});
  ASSERT_EQ(run.exit_code, 0) << testing::describe(run);
  EXPECT_NE(run.out.find("key budget:"), std::string::npos) << run.out;
  const nlohmann::json json = nlohmann::json::parse(testing::read_file(summary));
  ASSERT_TRUE(json.contains("budget"));
  EXPECT_EQ(json["budget"]["share"], 0.05);
  EXPECT_GT(json["budget"]["tolerance_scale"].get<double>(), 0.0);
  EXPECT_LE(json["totals"]["keys"].get<long long>(),
            json["budget"]["allowed_keys"].get<long long>());
}

TEST(KeyBudgetCli, RefusesBadBudgetsWithoutOutput) {
  const std::filesystem::path dir = testing::scratch_dir();
  const std::string input = (dir / "budget_bad.bvh").string();
  ASSERT_EQ(testing::run_keyfit({"sample", input, "--duration", "1"}).exit_code, 0);
  const std::filesystem::path output = dir / "budget_bad_keys.json";
  for (const std::vector<std::string>& extra :
       std::vector<std::vector<std::string>>{{"--key-share", "0"},
                                             {"--key-share", "1.5"},
                                             {"--max-keys", "0"},
                                             {"--max-keys", "10", "--key-share", "0.1"},
                                             {"--max-keys", "1000", "--method", "paper"}}) {
    std::vector<std::string> arguments = {"reduce", input, "-o", output.string()};
    arguments.insert(arguments.end(), extra.begin(), extra.end());
    const testing::RunResult run = testing::run_keyfit(arguments);
    EXPECT_EQ(run.exit_code, 2) << testing::describe(run);
    EXPECT_FALSE(std::filesystem::exists(output));
  }
  const testing::RunResult low = testing::run_keyfit(
      {"reduce", input, "-o", output.string(), "--max-keys", "3", "--keys", "pose"});
  EXPECT_EQ(low.exit_code, 1) << testing::describe(low);
  EXPECT_NE(low.err.find("below the fewest keys"), std::string::npos) << low.err;
  EXPECT_FALSE(std::filesystem::exists(output));
}

}  // namespace
}  // namespace keyfit
