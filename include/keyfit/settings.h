// What a reduction is asked to do: one ReduceSettings for both methods, built from small
// nested structs. Every field gives its default, unit and range; every struct's validate()
// names the field that is out of range ("bounds.rotation must be ..."), so a caller (the
// program, a script, a pipeline) gets the same checks the library relies on.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "keyfit/contacts.h"
#include "keyfit/fit/paper.h"
#include "keyfit/result.h"

namespace keyfit {

enum class Method {
  tolerance,  // the default method: the fewest keys within a tolerance at every frame
  paper,      // Önder et al. 2006, as the paper gives it (fit/paper.h); no error bound
};

// Which channels share key times.
enum class KeySharing {
  channel,  // every channel its own keys
  joint,    // the channels of a joint share key times
  pose,     // all channels share key times (pose-to-pose keys, as animators block)
};

enum class CurveModel {
  weighted,  // free time handles (Maya weighted tangents, Blender handles, the paper)
  hermite,   // time handles at a third of the key interval (glTF, Unity, Unreal)
};

// The names the program's options and the summary use: "default", "paper"; "channel",
// "joint", "pose"; "weighted", "hermite". The *_named functions are unset for other names.
std::string_view method_name(Method method);
std::string_view key_sharing_name(KeySharing sharing);
std::string_view curve_model_name(CurveModel curve);
std::optional<Method> method_named(std::string_view name);
std::optional<KeySharing> key_sharing_named(std::string_view name);
std::optional<CurveModel> curve_model_named(std::string_view name);

// Error bounds of the default method, held at every original frame.
struct Bounds {
  // Rotation channels, in degrees, > 0. Unset (default): automatic, from each channel's jitter.
  std::optional<double> rotation;
  // Translation channels, in the file's length units, > 0. Unset (default): automatic.
  std::optional<double> translation;
  // World-space distance between every joint's (and end site's) position from the curves and
  // from the data, in length units, > 0. Unset (default): not used.
  std::optional<double> joint;
  // With `joint`: the same bound also holds for the points at this distance from every joint
  // along its three axes (ACL's virtual vertices), so that a joint's own rotation counts, an
  // end joint's too, in world space at the scale of the body part; in length units, > 0 (3 cm
  // for a human). Unset (default): not used. Without `joint` it is an error.
  std::optional<double> shell;
  // Markers: the 3D distance between a marker's curve and its data at every frame it was seen,
  // in length units, > 0. Unset (default): automatic, from the jitter of each axis.
  std::optional<double> marker;

  Status validate() const;
};

// Per-joint bounds (as ozz-animation's per-joint optimizer settings): the bounds it sets
// replace ReduceSettings::bounds for the joints (and markers) whose names match `pattern`
// (name_matches: * and ?, any case), field by field. Where several rules match and set a
// field, the last one wins. joint_bounds.h resolves them; docs/user-guide.md.
struct JointBoundsRule {
  std::string pattern;
  // rotation, translation: the matched joints' channels; joint: the world-space distance of
  // the matched joints (and end sites); marker: the matched markers.
  Bounds bounds;
  // The contact tolerance of the matched contact joints (ContactSettings::tolerance), in
  // length units, > 0. Unset (default): the contacts' own.
  std::optional<double> contact_tolerance;
};

// The automatic tolerance, used for a channel kind whose bound is unset.
struct AutomaticTolerance {
  // A channel's tolerance is this many times its estimated jitter deviation, > 0. Unset
  // (default): sqrt(2 ln N) + 0.5 for N frames (4.3 at 1200 frames), just above the largest
  // excursion Gaussian noise reaches in N frames, so no key is spent on a noise sample.
  std::optional<double> jitter_factor;
  // Lower bounds of the automatic tolerance: what is invisible at the body's scale, so that a
  // clean capture is not keyed to the last bit of its numbers (docs/default-method.md; measured
  // in bench/README.md, "Default floors"). Below them a channel's jitter is not modelled; the
  // bound alone is kept. Rotations: degrees, > 0, default 0.2. Translations and markers: length
  // units, > 0; unset (default): translation_floor_share of the body's size (body_size in
  // kinematics.h; for markers the marker cloud's, marker_cloud_size), 0.01 when that is 0.
  double rotation_floor = 0.2;
  std::optional<double> translation_floor;
  double translation_floor_share = 0.001;  // > 0, at most 0.1; 1.75 mm for a 175 cm body

  // The translation floor for a body of `size` length units (0: unknown).
  double translation_floor_for(double size) const;
  // With every tolerance automatic, keys and holds are model selection against the noise
  // (kept where they explain more than the noise); this scales the noise they are weighed
  // against, and the narrowest band of the estimate refinement (docs/default-method.md), > 0,
  // default 1. A key budget scales it with the tolerances, so that a loose budget is not held
  // to the keys the noise alone would justify.
  double noise_scale = 1.0;

  // The jitter factor used for a clip of `frames` frames: jitter_factor, or the default.
  double jitter_factor_at(int frames) const;
  Status validate() const;
};

// Filtering before the default method fits; tolerances are then measured against the
// filtered data.
struct Prefilter {
  // Cutoff of a zero-phase Butterworth low-pass, in Hz, > 0 and below half the frame rate.
  // Unset (default): none.
  std::optional<double> lowpass_hz;
  int lowpass_order = 4;  // Butterworth order of the low-pass, 1 to 8. Default 4.
  bool despike = false;   // Replace single-frame outliers (marker swaps). Default false.

  Status validate() const;
};

// Gaps in marker data (frames where a marker was not seen).
struct GapFilling {
  // Gaps of at most this many frames between two seen frames are bridged by the fitted curve
  // (filled); longer gaps stay gaps, with keys either side. Gaps before a marker's first seen
  // frame or after its last are never filled. 0 to 1,000,000; 0 bridges none. Unset
  // (default): 0.25 s worth of frames (max_frames_at).
  std::optional<int> max_frames;

  // The limit for a clip of `frame_time` seconds a frame.
  int max_frames_at(double frame_time) const;
  Status validate() const;
};

// The paper's search (fit/paper.h); checked in the ranges the program accepts.
Status validate_paper_options(const PaperOptions& options);

// The keys a reduction fits; each output gets the form its format needs.
struct KeyForms {
  // Euler channels with `curve` tangents: the key file, Maya .anim, BVH. Default on.
  bool euler = true;
  // Per joint a unit quaternion and a translation whose components share key times, with
  // glTF's tangents (the hermite curve model), under the same bounds: a rotation's error is
  // the angle between the normalised interpolated quaternion and the data's rotation. Only the
  // default method fits them. Default off.
  bool quaternion = false;
};

// A key budget for the default method: the least error within that many keys, found by
// scaling every tolerance together (the channel, joint and marker bounds, given or automatic;
// not the contact tolerance). Keys are counted as the summary counts them: the Euler keys and
// the markers' (the quaternion keys and the markers' when only those are fitted). At most one
// of the two is set; neither (default): no budget.
struct KeyBudget {
  // At most this many keys, >= 1. A budget below the fewest keys the clip can have (every
  // channel's first and last key, the holds and contacts) is an error naming that count.
  std::optional<int> max_keys;
  // At most this share of the samples (channels x frames, and the markers' seen frames) as
  // keys, > 0 and <= 1.
  std::optional<double> share;

  bool active() const { return max_keys || share; }
  // The budget for `samples` samples: max_keys, or the share of them rounded down.
  long long keys_for(long long samples) const;
  Status validate() const;
};

struct ReduceSettings {
  Method method = Method::tolerance;  // Default: the default method.
  // The default method's settings.
  Bounds bounds;
  // Per-joint overrides of `bounds` (and of the contact tolerance), the last matching rule
  // winning; each must match a joint or a marker of the clip. Default: none.
  std::vector<JointBoundsRule> joint_bounds;
  KeySharing keys = KeySharing::channel;    // Default channel.
  CurveModel curve = CurveModel::weighted;  // Default weighted.
  Prefilter prefilter;
  AutomaticTolerance automatic;
  // The paper's method's settings; its `threads` is ignored (the one below serves both).
  PaperOptions paper;
  // Channels (or joints, or the pose) fitted at once, 0 to 1024; 0 (default) = one per
  // hardware thread. The result does not depend on it.
  int threads = 0;
  KeyForms forms;  // At least one.
  GapFilling gaps;
  KeyBudget budget;  // Default: none.
  // Ground contacts (contacts.h): found in the target and kept by the default method.
  ContactSettings contacts;
  // Called with the share of the fit done, 0 to 1, for a progress display: by the paper's
  // method after each channel, by the default method after each stage. It may be called from
  // several fitting threads at once, so it must be thread safe. The result does not depend on
  // it. Empty (default): not called.
  std::function<void(double done)> progress;

  Status validate() const;
};

}  // namespace keyfit
