// Ground contacts: where a foot (or toe, or hand) rests on the floor, found from the data in
// world space, and how far it slides there (foot skating). The default method keeps every
// contact joint within a tolerance of the data at every frame of its contacts
// (ReduceSettings::contacts), so that per-channel errors cannot add up along the leg into a
// sliding foot.
//
// Sizes are relative to the body (body_size in kinematics.h), speeds per second, so that one
// set of defaults serves centimetres and metres, 30 fps and 120 fps. docs/contacts.md.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "keyfit/clip.h"
#include "keyfit/result.h"

namespace keyfit {

// One contact: joint `joint` (an index into the skeleton's joints, end sites included) rests
// from frame `first` to frame `last`, both included.
struct ContactSpan {
  int joint = 0;
  int first = 0;
  int last = 0;

  friend bool operator==(const ContactSpan&, const ContactSpan&) = default;
};

// How contacts are found. Every threshold is documented in docs/contacts.md with how it was
// chosen.
struct ContactDetection {
  // The joints that may touch the floor, as names or patterns with * and ? (any case). Empty
  // (default): the feet and toes found by name (contact_joint_patterns()).
  std::vector<std::string> joints;
  // A joint is slow below this speed, in body sizes per second, > 0 (15 cm/s for a 175 cm
  // body; measured on the built-in sample, docs/contacts.md).
  double speed = 0.085;
  // ... and low within this height above its lowest height over the clip, in body sizes, > 0
  // (5 cm for a 175 cm body).
  double height = 0.03;
  // Hysteresis: a contact ends only when the joint is faster or higher than this many times
  // the thresholds above, >= 1.
  double hysteresis = 1.5;
  // Contacts shorter than this are dropped, in seconds, >= 0.
  double min_seconds = 0.1;
  // The up axis: 0 = x, 1 = y, 2 = z. Unset (default): from the rest pose, the axis along
  // which the contact joints lie farthest from the root.
  std::optional<int> up_axis;

  Status validate() const;
};

// The name patterns used when ContactDetection::joints is empty (feet, toes; no end sites
// unless they are the only ones under a foot).
const std::vector<std::string>& contact_joint_patterns();

// The skeleton's joints that match `patterns` (any case, * and ?), in skeleton order. A
// pattern that matches no joint is an error naming it.
Result<std::vector<int>> contact_joints(const Skeleton& skeleton,
                                        const std::vector<std::string>& patterns);

// The up axis detection.up_axis gives, or the one found from the rest pose.
int up_axis(const Skeleton& skeleton, const std::vector<int>& joints,
            const ContactDetection& detection);

// The contacts of every contact joint in `clip` (joints, in world space), sorted by joint
// then first frame; no span overlaps another of the same joint.
Result<std::vector<ContactSpan>> detect_contacts(const Clip& clip,
                                                 const ContactDetection& detection);

// Foot skating of one contact joint: the horizontal distance (perpendicular to the up axis)
// it travels from frame to frame within its contacts, summed, in length units.
struct Skating {
  int joint = 0;
  int contacts = 0;       // spans
  int frames = 0;         // frames in them
  double distance = 0.0;  // length units
};

// Per contact joint that has a span (in skeleton order), for `clip`'s motion over `spans`.
std::vector<Skating> foot_skating(const Clip& clip, const std::vector<ContactSpan>& spans, int up);

// What the default method keeps (ReduceSettings::contacts).
struct ContactSettings {
  // Keep contacts: every contact joint's world position from the curves within `tolerance` of
  // the data's at every frame of its contacts. Default on; the program's --no-contacts.
  bool keep = true;
  // In length units, > 0. Unset (default): 0.0025 body sizes (4.4 mm for a 175 cm body)
  // (tolerance_for), or where larger, reduce() takes the automatic tolerance's multiple of the
  // contact joints' world-space jitter (sqrt(2 ln N) + 0.5 deviations), so that on noisy data
  // the curves are not made to follow the noise.
  std::optional<double> tolerance;
  ContactDetection detection;
  // Given: these contacts instead of those detected (a contacts file, a tool's own).
  std::optional<std::vector<ContactSpan>> spans;

  // The tolerance for `skeleton`.
  double tolerance_for(const Skeleton& skeleton) const;
  Status validate() const;
};

}  // namespace keyfit
