// keyfit's default method: the fewest keys that keep the curves within a tolerance of the
// data at every original frame, with the jitter averaged out rather than followed.
//
// For fixed key times and time handles the best values and value tangents are a banded
// linear least-squares problem, solved exactly. Key times are chosen by optimisation: a
// greedy pass that makes each segment as long as the tolerance allows, then rounds of key
// removal with refits, and insertion where a refit broke the bound. Jumps and corners get
// keys (a corner with separate in and out slopes); still spans become exact holds, with no
// overshoot into or out of them. With the automatic tolerance the curve is also an estimate
// of the motion without its noise: keys start evenly spaced at the spacing of lowest Mallows'
// Cp and stay where they explain more than noise, holds stay only where a constant does as
// well as the curve, and then the curve follows a smoothing of each channel whose strength
// is chosen by Cp (smoothing.h) to within half of that smoothing's standard error (never
// closer than twice the tolerance floors; with shared key times, the keys stay and only the
// values follow it). The bound is verified on every frame at the end; keys are added until it
// holds, so it always does.
#pragma once

#include <optional>
#include <string_view>
#include <vector>

#include "keyfit/clip.h"
#include "keyfit/keyed_clip.h"

namespace keyfit {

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

// From the names the program's options use ("channel", "joint", "pose"; "weighted",
// "hermite"); unset for any other name.
std::optional<KeySharing> key_sharing_named(std::string_view name);
std::optional<CurveModel> curve_model_named(std::string_view name);

struct ToleranceOptions {
  // Largest allowed difference at every frame, in degrees. Unset: automatic (see below).
  std::optional<double> rotation_tolerance;
  // Largest allowed difference at every frame, in length units. Unset: automatic.
  std::optional<double> translation_tolerance;
  // Largest allowed world-space distance between every joint's and end site's position from
  // the fitted curves and from the data, in length units. Unset: not used.
  std::optional<double> joint_tolerance;
  // The automatic tolerance of a channel is this many times its estimated jitter deviation,
  // so the curve passes through the noise band instead of following it. Unset:
  // sqrt(2 ln N) + 0.5 for N frames (4.3 at 1200 frames), just above the largest excursion
  // that Gaussian noise reaches in N frames, so no key is spent on a noise sample.
  std::optional<double> auto_tolerance_jitter;
  // Lower bounds of the automatic tolerance, in degrees and length units, for clean data
  // whose jitter is below the file's number precision; twice them is the narrowest band in
  // which the curve follows the smoothed estimate. Defaults 0.05 and 0.01.
  double auto_rotation_floor = 0.05;
  double auto_translation_floor = 0.01;
  KeySharing keys = KeySharing::channel;    // Default channel.
  CurveModel curve = CurveModel::weighted;  // Default weighted.
  // Zero-phase Butterworth low-pass applied before fitting, in Hz; tolerances are then
  // measured against the filtered data. Unset: none.
  std::optional<double> lowpass_hz;
  int lowpass_order = 4;  // Butterworth order of the low-pass. Default 4.
  bool despike = false;   // Replace single-frame outliers before fitting. Default false.
  // Channels (or joints, or the pose) fitted at once; 0 = one per hardware thread.
  int threads = 0;
};

struct ToleranceChannelReport {
  double tolerance = 0.0;  // the bound used, in the channel's unit
  double jitter = 0.0;     // estimated noise deviation of the input
  double max_error = 0.0;  // achieved, against `target`, in the channel's unit
  int despiked = 0;        // samples replaced as spikes
};

struct ToleranceFit {
  KeyedClip keyed;
  Clip target;  // what the curves were fitted to: unwrapped, despiked and filtered as asked
  std::vector<ToleranceChannelReport> channels;
  double max_joint_error = 0.0;  // world-space, when joint_tolerance is set
};

// `clip` is the data as read; rotations are unwrapped here.
Result<ToleranceFit> reduce_to_tolerance(const Clip& clip, const ToleranceOptions& options);

}  // namespace keyfit
