// What a reduction produced: the keys and typed figures about them. The program's table, the
// summary file (io/summary_json.h) and, later, the HTML report and batch tables are all views
// of this one struct; none of them measures anything itself.
//
// Units: rotations in degrees (errors taken modulo 360), translations and world positions in
// the file's length units. Errors are against `target`, what the curves were fitted to.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "keyfit/clip.h"
#include "keyfit/contacts.h"
#include "keyfit/joint_bounds.h"
#include "keyfit/keyed_clip.h"
#include "keyfit/metrics.h"
#include "keyfit/quaternion_keys.h"
#include "keyfit/settings.h"

namespace keyfit {

struct ChannelFigures {
  int joint = 0;  // index into the skeleton's joints
  ChannelType type = ChannelType::x_position;
  ChannelKind kind = ChannelKind::translation;
  double jitter = 0.0;     // estimated noise deviation of the input, in the channel's unit
  double tolerance = 0.0;  // the bound used (default method); 0 for the paper's, which has none
  // Where `tolerance` came from: automatic, given (the settings' bounds, or the rule of
  // settings.joint_bounds it names) or a joint tolerance's share; none for the paper's.
  ToleranceOrigin tolerance_origin;
  int keys = 0;
  double rms = 0.0;      // root mean square error over every frame
  double max = 0.0;      // largest error at any frame
  int max_frame = 0;     // a frame where `max` occurs
  int despiked = 0;      // samples replaced as spikes (Prefilter::despike)
  int initial_keys = 0;  // the paper's method: keys of its initial estimate
  int iterations = 0;    // the paper's method: search iterations
};

// One marker's curve against its data: distances in length units, at the frames it was seen.
struct MarkerFigures {
  int marker = 0;                    // index into the clip's markers
  std::array<double, 3> jitter{};    // estimated noise deviation per axis
  double tolerance = 0.0;            // the 3D distance held at every seen frame
  ToleranceOrigin tolerance_origin;  // automatic or given (by the settings or a rule)
  int keys = 0;                      // over every span; a key holds x, y and z
  int seen = 0;                      // frames with data
  double rms = 0.0;
  double max = 0.0;
  int max_frame = 0;      // a frame where `max` occurs
  int gaps = 0;           // gaps between seen frames
  int bridged = 0;        // of them, filled by the curve (GapFilling)
  int filled_frames = 0;  // frames the curve filled
};

// One channel kind, or all channels.
// For markers: channels = markers, samples = seen frames, keys as MarkerFigures count them.
struct KindFigures {
  int channels = 0;
  int keys = 0;
  long long samples = 0;  // channels x frames
  double rms = 0.0;       // over every channel and frame of the kind
  double max = 0.0;
};

// One track of the quaternion keys: a joint's rotation (errors are angles, in degrees) or its
// translation (errors are the largest component difference, in length units).
struct TrackFigures {
  int joint = 0;
  int keys = 0;
  double tolerance = 0.0;  // the bound held at every frame
  double rms = 0.0;
  double max = 0.0;
  int max_frame = 0;
};

// The quaternion keys (KeyForms::quaternion) and their figures, measured on the keys as
// written, against the same target as the Euler keys.
struct QuaternionReduction {
  QuaternionKeys keys;
  std::vector<TrackFigures> rotations;     // per joint with rotation channels
  std::vector<TrackFigures> translations;  // per joint with position channels
  KindFigures rotation;                    // channels = tracks; samples = tracks x frames
  KindFigures translation;
  KindFigures total;
  std::vector<JointError> joints;  // world-space, per skeleton joint
  double max_joint_error = 0.0;
};

// Ground contacts (ContactSettings): found in the target (or given), the skating of the target
// and of the curves over them, and how close the curves kept the contact joints.
struct ContactFigures {
  std::vector<ContactSpan> spans;  // sorted by joint, then first frame
  int up_axis = 1;                 // 0 = x, 1 = y, 2 = z
  bool kept = false;               // the fit held `tolerance` (ContactSettings::keep)
  double tolerance = 0.0;          // length units
  std::vector<Skating> input;      // the target's motion over the spans
  std::vector<Skating> output;     // the curves' (Euler keys)
  // The largest world distance between a contact joint from the curves and from the target at
  // any frame of its contacts, and a frame where it occurs.
  double max_error = 0.0;
  int max_error_frame = 0;
};

// A key budget's search (KeyBudget): the budget in keys and the common scale of every
// tolerance that met it with the least error.
struct BudgetFigures {
  long long max_keys = 0;
  double tolerance_scale = 1.0;
  int fits = 0;  // reductions tried, at most 16
};

struct Reduction {
  KeyedClip keyed;  // the Euler keys (KeyForms::euler); no channels when not asked
  std::optional<QuaternionReduction> quaternion;  // when KeyForms::quaternion
  Clip target;  // what the curves were fitted to: unwrapped, despiked and filtered as asked
  ReduceSettings settings;
  std::vector<ChannelFigures> channels;  // in the clip's channel order
  KindFigures rotation;
  KindFigures translation;
  std::vector<MarkerFigures> markers;  // in the clip's marker order
  KindFigures marker;
  KindFigures total;  // channels and markers
  // World-space position error of each skeleton joint, in its order (metrics.h); empty for a
  // clip without joints.
  std::vector<JointError> joints;
  double max_joint_error = 0.0;  // the largest of joints[].max
  // When the skeleton has contact joints (by name or ContactDetection::joints).
  std::optional<ContactFigures> contacts;
  // With a key budget (ReduceSettings::budget).
  std::optional<BudgetFigures> budget;
  // The paper's method.
  int initial_keys = 0;
  double mean_iterations = 0.0;
  int max_iterations = 0;
  // The default method with Prefilter::despike.
  int despiked = 0;
  // Wall time of the fit (of every fit of a key budget), without reading and measuring.
  double seconds = 0.0;
};

}  // namespace keyfit
