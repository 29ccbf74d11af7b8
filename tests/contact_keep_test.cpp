// Contact keeping (ContactSettings::keep): with the contacts given, every contact joint's world
// position from the Euler keys' curves stays within the contact tolerance of the target's at
// every frame of its contacts, checked here by forward kinematics of sample_keyed_clip, apart
// from the fitter's own bookkeeping.
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <string>

#include "keyfit/io/formats.h"
#include "keyfit/kinematics.h"
#include "keyfit/reduce.h"
#include "keyfit/sample.h"
#include "test_support.h"

namespace keyfit {
namespace {

bool is_foot(const std::string& name) {
  std::string lower(name);
  std::transform(lower.begin(), lower.end(), lower.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return lower.find("foot") != std::string::npos || lower.find("toe") != std::string::npos;
}

// Slow and low: the feet and toes where they move slower than 0.1 body sizes a second (over
// 0.1 s, so that jitter does not count) within 0.05 body sizes of their lowest height (y up),
// for at least 6 frames.
std::vector<ContactSpan> slow_and_low(const Clip& clip) {
  const double body = body_size(clip.skeleton);
  std::vector<std::vector<Eigen::Vector3d>> world(clip.frame_count);
  for (int f = 0; f < clip.frame_count; ++f) joint_positions(clip, f, world[f]);
  std::vector<ContactSpan> spans;
  for (std::size_t j = 0; j < clip.skeleton.joints.size(); ++j) {
    if (!is_foot(clip.skeleton.joints[j].name)) continue;
    double lowest = 1e300;
    for (const auto& frame : world) lowest = std::min(lowest, frame[j].y());
    int first = -1;
    for (int f = 0; f <= clip.frame_count; ++f) {
      bool in = false;
      if (f < clip.frame_count) {
        const int half = std::max(1, static_cast<int>(std::lround(0.05 / clip.frame_time)));
        const int a = std::max(f - half, 0);
        const int b = std::min(f + half, clip.frame_count - 1);
        const double speed =
            (world[b][j] - world[a][j]).norm() / (std::max(b - a, 1) * clip.frame_time);
        in = speed < 0.1 * body && world[f][j].y() < lowest + 0.05 * body;
      }
      if (in && first < 0) first = f;
      if (!in && first >= 0) {
        if (f - first >= 6) spans.push_back({static_cast<int>(j), first, f - 1});
        first = -1;
      }
    }
  }
  return spans;
}

// The largest distance between a contact joint from the curves and from the target over the
// frames of its contacts.
double contact_error(const Reduction& reduction, const std::vector<ContactSpan>& spans) {
  const Clip fitted = sample_keyed_clip(reduction.keyed);
  std::vector<Eigen::Vector3d> a;
  std::vector<Eigen::Vector3d> b;
  double worst = 0;
  for (const ContactSpan& span : spans) {
    for (int f = span.first; f <= span.last; ++f) {
      joint_positions(reduction.target, f, a);
      joint_positions(fitted, f, b);
      worst = std::max(worst, (a[span.joint] - b[span.joint]).norm());
    }
  }
  return worst;
}

struct Case {
  KeySharing keys;
  CurveModel curve;
  double degrees;
};

std::vector<Case> every_case() {
  std::vector<Case> cases;
  for (KeySharing keys : {KeySharing::channel, KeySharing::joint, KeySharing::pose}) {
    for (CurveModel curve : {CurveModel::weighted, CurveModel::hermite}) {
      for (double degrees : {0.5, 1.0}) cases.push_back({keys, curve, degrees});
    }
  }
  return cases;
}

ReduceSettings settings_for(const Case& c, double units) {
  ReduceSettings settings;
  settings.keys = c.keys;
  settings.curve = c.curve;
  settings.bounds.rotation = c.degrees;
  settings.bounds.translation = units * c.degrees;
  return settings;
}

// Every case keeps every contact, at a cost of at most `share` more keys than without.
void expect_contacts_kept(const Clip& clip, double units, double share) {
  const std::vector<ContactSpan> spans = slow_and_low(clip);
  ASSERT_GE(spans.size(), 4u);
  for (const Case& c : every_case()) {
    SCOPED_TRACE(::testing::Message() << key_sharing_name(c.keys) << " "
                                      << curve_model_name(c.curve) << " " << c.degrees << " deg");
    ReduceSettings without = settings_for(c, units);
    without.contacts.keep = false;
    ReduceSettings with = settings_for(c, units);
    with.contacts.spans = spans;
    const Result<Reduction> free = reduce(clip, without);
    const Result<Reduction> kept = reduce(clip, with);
    ASSERT_TRUE(free && kept);
    const double tolerance = with.contacts.tolerance_for(clip.skeleton);
    // Not kept by the channel bounds alone (pose keys are dense enough to keep them by chance).
    if (c.keys == KeySharing::channel) {
      EXPECT_GT(contact_error(*free, spans), tolerance);
    }
    EXPECT_LE(contact_error(*kept, spans), tolerance);
    EXPECT_LE(kept->total.keys, (1 + share) * free->total.keys);
    EXPECT_LE(kept->rotation.max, c.degrees * (1 + 1e-9));  // the channel bounds still hold
  }
}

TEST(ContactKeep, SampleKeepsEveryContactInEveryCase) {
  SampleOptions options;
  options.duration_seconds = 5;
  options.jitter_degrees = 0;
  options.jitter_units = 0;
  expect_contacts_kept(make_sample_clip(options), 1.0, 1.0);
}

TEST(ContactKeep, RealWalkKeepsEveryContactInEveryCase) {
  KEYFIT_REQUIRE_MOCAP("bvh");
  const Result<Clip> clip = read_clip(testing::mocap_dir("bvh") / "cmu_131_01.bvh");
  ASSERT_TRUE(clip) << clip.error().message;
  expect_contacts_kept(*clip, 1.0, 1.0);
}

// A contact the data hold exactly (the sample without jitter) stays within the tolerance, with
// the automatic tolerance too.
TEST(ContactKeep, ExactContactStaysWithinTolerance) {
  SampleOptions options;
  options.duration_seconds = 4;
  options.jitter_degrees = 0;
  options.jitter_units = 0;
  const Clip clip = make_sample_clip(options);
  const std::vector<ContactSpan> spans = slow_and_low(clip);
  ASSERT_FALSE(spans.empty());
  ReduceSettings settings;
  settings.contacts.spans = spans;
  const Result<Reduction> kept = reduce(clip, settings);
  ASSERT_TRUE(kept);
  EXPECT_LE(contact_error(*kept, spans), settings.contacts.tolerance_for(clip.skeleton));
}

// With the automatic tolerance (noise-driven keys and the estimate refinement) on a noisy
// sample, and with a tight given tolerance where the fallback (keys on the data) must serve.
TEST(ContactKeep, AutomaticAndTightTolerances) {
  SampleOptions options;
  options.duration_seconds = 4;
  const Clip clip = make_sample_clip(options);
  const std::vector<ContactSpan> spans = slow_and_low(clip);
  for (double tolerance : {0.0, 0.01}) {
    ReduceSettings settings;
    settings.contacts.spans = spans;
    if (tolerance > 0) settings.contacts.tolerance = tolerance;  // 0.1 mm
    const Result<Reduction> kept = reduce(clip, settings);
    ASSERT_TRUE(kept);
    ASSERT_TRUE(kept->contacts);
    // Unset, the tolerance is the body's default or, on this noisy sample, the contact joints'
    // jitter bound; given, exactly that.
    const double held = kept->contacts->tolerance;
    if (tolerance > 0) {
      EXPECT_EQ(held, tolerance);
    } else {
      EXPECT_GE(held, settings.contacts.tolerance_for(clip.skeleton));
    }
    EXPECT_LE(contact_error(*kept, spans), held * (1 + 1e-9));
  }
}

}  // namespace
}  // namespace keyfit
