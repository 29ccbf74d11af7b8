// Per-joint bounds (ReduceSettings::joint_bounds): which channels, joints and markers a rule
// reaches, the precedence of rules, what the reduction reports and holds, and the checks.
#include "keyfit/joint_bounds.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <string>

#include "keyfit/io/bvh.h"
#include "keyfit/reduce.h"
#include "keyfit/sample.h"
#include "test_support.h"

namespace keyfit {
namespace {

const std::string& joint_of(const Reduction& fit, int c) {
  return fit.target.skeleton.joints[fit.target.channel_ref(c).joint].name;
}

bool is_foot(const std::string& name) {
  return name == "LeftFoot" || name == "RightFoot";
}

Clip short_sample() {
  SampleOptions options;
  options.duration_seconds = 4.0;
  return make_sample_clip(options);
}

Reduction reduced(const Clip& clip, const ReduceSettings& settings) {
  Result<Reduction> fit = reduce(clip, settings);
  EXPECT_TRUE(fit.ok()) << fit.error().message;
  return fit.ok() ? std::move(*fit) : Reduction{};
}

JointBoundsRule rule(std::string pattern) {
  JointBoundsRule r;
  r.pattern = std::move(pattern);
  return r;
}

TEST(JointBounds, RuleTightensExactlyTheMatchedChannels) {
  const Clip clip = short_sample();
  ReduceSettings base;
  base.bounds.rotation = 1.0;
  base.contacts.keep = false;  // contact keeping would tighten the legs above the feet too
  ReduceSettings feet = base;
  feet.joint_bounds.push_back(rule("*foot"));
  feet.joint_bounds.back().bounds.rotation = 0.25;
  const Reduction before = reduced(clip, base);
  const Reduction after = reduced(clip, feet);
  ASSERT_EQ(after.channels.size(), before.channels.size());
  int matched = 0;
  int foot_keys_before = 0;
  int foot_keys_after = 0;
  for (std::size_t c = 0; c < after.channels.size(); ++c) {
    const ChannelFigures& a = after.channels[c];
    const ChannelFigures& b = before.channels[c];
    if (is_foot(joint_of(after, static_cast<int>(c))) && a.kind == ChannelKind::rotation) {
      ++matched;
      EXPECT_EQ(a.tolerance, 0.25);
      EXPECT_EQ(a.tolerance_origin, (ToleranceOrigin{ToleranceSource::given, 0}));
      EXPECT_LE(a.max, 0.25 * (1 + 1e-9));
      foot_keys_before += b.keys;
      foot_keys_after += a.keys;
    } else {
      // Untouched: the same tolerance from the same place, so the same keys (keys per channel).
      EXPECT_EQ(a.tolerance, b.tolerance) << c;
      const ToleranceSource source =
          a.kind == ChannelKind::rotation ? ToleranceSource::given : ToleranceSource::automatic;
      EXPECT_EQ(a.tolerance_origin, (ToleranceOrigin{source, -1})) << c;
      EXPECT_EQ(a.keys, b.keys) << c;
      EXPECT_EQ(a.max, b.max) << c;
    }
  }
  EXPECT_EQ(matched, 6);  // three rotations on each foot
  EXPECT_GT(foot_keys_after, foot_keys_before);
}

TEST(JointBounds, JointsWithoutARuleKeepTheAutomaticTolerance) {
  const Clip clip = short_sample();
  ReduceSettings rules;
  rules.joint_bounds.push_back(rule("LeftFoot"));
  rules.joint_bounds.back().bounds.rotation = 0.3;
  const Reduction automatic = reduced(clip, {});
  const Reduction ruled = reduced(clip, rules);
  for (std::size_t c = 0; c < ruled.channels.size(); ++c) {
    const ChannelFigures& a = ruled.channels[c];
    if (joint_of(ruled, static_cast<int>(c)) == "LeftFoot" && a.kind == ChannelKind::rotation) {
      EXPECT_EQ(a.tolerance, 0.3);
      EXPECT_EQ(a.tolerance_origin, (ToleranceOrigin{ToleranceSource::given, 0}));
      EXPECT_LE(a.max, 0.3 * (1 + 1e-9));
      continue;
    }
    // The statistical selection of the automatic channels is not switched off by the rule.
    EXPECT_EQ(a.tolerance_origin, (ToleranceOrigin{ToleranceSource::automatic, -1})) << c;
    EXPECT_EQ(a.tolerance, automatic.channels[c].tolerance) << c;
    EXPECT_EQ(a.keys, automatic.channels[c].keys) << c;
  }
}

TEST(JointBounds, TheLastMatchingRuleWinsFieldByField) {
  ReduceSettings settings;
  settings.bounds.rotation = 2.0;
  settings.joint_bounds = {rule("*Foot*"), rule("Left*"), rule("*")};
  settings.joint_bounds[0].bounds.rotation = 0.5;
  settings.joint_bounds[1].bounds.rotation = 0.2;
  settings.joint_bounds[2].bounds.translation = 0.3;  // sets no rotation: leaves those alone
  const auto rotation = [&](std::string_view name) {
    return bound_for(settings, name, &Bounds::rotation);
  };
  EXPECT_EQ(rotation("LeftFoot").value, 0.2);
  EXPECT_EQ(rotation("LeftFoot").rule, 1);
  EXPECT_EQ(rotation("RightFoot").value, 0.5);
  EXPECT_EQ(rotation("RightFoot").rule, 0);
  EXPECT_EQ(rotation("leftarm").value, 0.2);  // any case
  EXPECT_EQ(rotation("Hips").value, 2.0);
  EXPECT_EQ(rotation("Hips").rule, -1);
  EXPECT_EQ(bound_for(settings, "Hips", &Bounds::translation).value, 0.3);
  EXPECT_EQ(bound_for(settings, "Hips", &Bounds::translation).rule, 2);
  EXPECT_FALSE(bound_for(settings, "Hips", &Bounds::joint).value);
}

TEST(JointBounds, AJointRuleBoundsOnlyTheMatchedJoints) {
  const Clip clip = short_sample();
  ReduceSettings settings;
  settings.joint_bounds.push_back(rule("LeftHand"));
  settings.joint_bounds.back().bounds.joint = 0.5;
  const Reduction automatic = reduced(clip, {});
  const Reduction fit = reduced(clip, settings);
  const std::vector<Joint>& joints = fit.target.skeleton.joints;
  std::map<std::string, double> error;
  for (std::size_t j = 0; j < joints.size(); ++j) error[joints[j].name] = fit.joints[j].max;
  EXPECT_LE(error.at("LeftHand"), 0.5);
  // Not bounded: the right hand keeps the automatic tolerances' larger error.
  EXPECT_GT(error.at("RightHand"), 0.5);
  // The channels on the left hand's chain hold their share of its bound; the others are as
  // without the rule.
  std::vector<bool> on_chain(joints.size(), false);
  for (int j = 0; j < static_cast<int>(joints.size()); ++j) {
    if (joints[j].name == "LeftHand") {
      for (int a = j; a >= 0; a = joints[a].parent) on_chain[a] = true;
    }
  }
  int chain_channels = 0;
  for (std::size_t c = 0; c < fit.channels.size(); ++c) {
    const ChannelFigures& figures = fit.channels[c];
    if (on_chain[figures.joint]) {
      ++chain_channels;
      EXPECT_EQ(figures.tolerance_origin, (ToleranceOrigin{ToleranceSource::joint, 0})) << c;
    } else {
      EXPECT_EQ(figures.tolerance_origin, (ToleranceOrigin{ToleranceSource::automatic, -1}));
      EXPECT_EQ(figures.tolerance, automatic.channels[c].tolerance) << c;
      EXPECT_EQ(figures.keys, automatic.channels[c].keys) << c;
    }
  }
  EXPECT_GT(chain_channels, 6);
}

TEST(JointBounds, ContactToleranceByJoint) {
  const Skeleton skeleton = make_sample_skeleton();
  ReduceSettings settings;
  settings.joint_bounds.push_back(rule("*Foot"));
  settings.joint_bounds.back().contact_tolerance = 0.3;
  int left_foot = -1;
  int left_toe = -1;
  for (std::size_t j = 0; j < skeleton.joints.size(); ++j) {
    if (skeleton.joints[j].name == "LeftFoot") left_foot = static_cast<int>(j);
    if (skeleton.joints[j].name == "LeftToeBase") left_toe = static_cast<int>(j);
  }
  ASSERT_GE(left_foot, 0);
  ASSERT_GE(left_toe, 0);
  EXPECT_EQ(contact_tolerance_for(settings, skeleton, left_foot), 0.3);
  EXPECT_EQ(contact_tolerance_for(settings, skeleton, left_toe),
            settings.contacts.tolerance_for(skeleton));
}

TEST(JointBounds, ChecksNameTheRule) {
  ReduceSettings settings;
  settings.joint_bounds = {rule("Hips"), rule("*Foot*")};
  settings.joint_bounds[0].bounds.translation = 0.2;
  settings.joint_bounds[1].bounds.rotation = -1;
  Status status = settings.validate();
  ASSERT_FALSE(status.ok());
  EXPECT_EQ(status.error().message,
            "joint_bounds[1] (\"*Foot*\"): bounds.rotation must be a positive number of degrees, "
            "got -1");
  settings.joint_bounds[1].bounds.rotation.reset();
  status = settings.validate();
  ASSERT_FALSE(status.ok());
  EXPECT_EQ(status.error().message, "joint_bounds[1] (\"*Foot*\"): sets no tolerance");
  settings.joint_bounds[1].contact_tolerance = 0;
  status = settings.validate();
  ASSERT_FALSE(status.ok());
  EXPECT_EQ(status.error().message,
            "joint_bounds[1] (\"*Foot*\"): contact_tolerance must be a positive number of length "
            "units, got 0");
  settings.joint_bounds[1] = rule("");
  settings.joint_bounds[1].bounds.joint = 1;
  status = settings.validate();
  ASSERT_FALSE(status.ok());
  EXPECT_EQ(status.error().message, "joint_bounds[1] (\"\"): the pattern is empty");
}

TEST(JointBounds, APatternMustMatchAJointOrAMarker) {
  Clip clip = short_sample();
  ReduceSettings settings;
  settings.joint_bounds = {rule("*Foot*"), rule("*Tail*")};
  settings.joint_bounds[0].bounds.rotation = 0.5;
  settings.joint_bounds[1].bounds.rotation = 0.5;
  Result<Reduction> fit = reduce(clip, settings);
  ASSERT_FALSE(fit.ok());
  EXPECT_EQ(fit.error().message,
            "joint_bounds[1] (\"*Tail*\"): the pattern matches no joint and no marker of the "
            "clip");
  clip.markers.names = {"TAIL1"};  // a marker's name is enough
  EXPECT_TRUE(check_joint_bounds(settings, clip).ok());
}

// Two markers on a smooth path, 2 s at 120 fps, all seen.
Clip two_markers() {
  Clip clip;
  clip.frame_time = 1.0 / 120;
  clip.frame_count = 240;
  clip.markers.names = {"LASI", "RASI"};
  for (int m = 0; m < 2; ++m) {
    for (int axis = 0; axis < 3; ++axis) {
      for (int f = 0; f < clip.frame_count; ++f) {
        const double t = f * clip.frame_time;
        clip.markers.samples.push_back(10 * std::sin(2.0 * t + axis + m) + 3 * t * t);
      }
    }
  }
  clip.markers.valid.assign(2 * clip.frame_count, 1);
  return clip;
}

TEST(JointBounds, AMarkerRuleSetsTheMatchedMarkersTolerance) {
  const Clip clip = two_markers();
  ASSERT_TRUE(validate_clip(clip).ok());
  ReduceSettings settings;
  settings.joint_bounds.push_back(rule("l*"));
  settings.joint_bounds.back().bounds.marker = 0.05;
  const Reduction fit = reduced(clip, settings);
  ASSERT_EQ(fit.markers.size(), 2u);
  EXPECT_EQ(fit.markers[0].tolerance, 0.05);
  EXPECT_EQ(fit.markers[0].tolerance_origin, (ToleranceOrigin{ToleranceSource::given, 0}));
  EXPECT_LE(fit.markers[0].max, 0.05 * (1 + 1e-9));
  EXPECT_EQ(fit.markers[1].tolerance_origin, (ToleranceOrigin{ToleranceSource::automatic, -1}));
  EXPECT_NE(fit.markers[1].tolerance, 0.05);
}

// A real capture: the feet and toes at a quarter of the rest's rotation tolerance.
TEST(JointBounds, FeetAndToesOfARealCapture) {
  KEYFIT_REQUIRE_MOCAP("bvh");
  Result<Clip> clip = bvh::read_file(testing::mocap_dir("bvh") / "cmu_01_01.bvh");
  ASSERT_TRUE(clip.ok()) << clip.error().message;
  ReduceSettings base;
  base.bounds.rotation = 1.0;
  base.contacts.keep = false;  // contact keeping would tighten the legs above the feet too
  ReduceSettings feet = base;
  feet.joint_bounds = {rule("*Foot*"), rule("*Toe*")};
  feet.joint_bounds[0].bounds.rotation = 0.25;
  feet.joint_bounds[1].bounds.rotation = 0.25;
  const Reduction before = reduced(*clip, base);
  const Reduction after = reduced(*clip, feet);
  int matched = 0;
  for (std::size_t c = 0; c < after.channels.size(); ++c) {
    const ChannelFigures& a = after.channels[c];
    const std::string& name = joint_of(after, static_cast<int>(c));
    const bool foot = name.find("Foot") != std::string::npos;
    const bool toe = name.find("Toe") != std::string::npos;
    if ((foot || toe) && a.kind == ChannelKind::rotation) {
      ++matched;
      EXPECT_EQ(a.tolerance_origin.rule, toe ? 1 : 0) << name;
      EXPECT_LE(a.max, 0.25 * (1 + 1e-9)) << name;
      EXPECT_GE(a.keys, before.channels[c].keys) << name;
    } else {
      EXPECT_EQ(a.keys, before.channels[c].keys) << name;
      EXPECT_LE(a.max, 1.0 * (1 + 1e-9)) << name;
    }
  }
  EXPECT_EQ(matched, 12);  // LeftFoot, LeftToeBase, RightFoot, RightToeBase: 3 each
  EXPECT_GT(after.total.keys, before.total.keys);
}

}  // namespace
}  // namespace keyfit
