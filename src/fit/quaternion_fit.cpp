#include "fit/quaternion_fit.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "fit/data_keys.h"
#include "fit/group_fit.h"
#include "keyfit/fit/signal.h"
#include "keyfit/metrics.h"
#include "parallel.h"

namespace keyfit::fit {
namespace {

constexpr double kRadiansPerDegree = std::numbers::pi / 180.0;

// The largest component error |e| whose angle 2 asin(|e| / (1 - |e|)) stays within `radians`.
double guaranteed_error(double radians) {
  const double s = std::sin(std::min(radians, std::numbers::pi) / 2);
  return s / (1 + s);
}
double guaranteed_angle(double error) {
  return 2 * std::asin(std::min(1.0, error / std::max(1e-12, 1 - error)));
}

// One group of components fitted together: a joint's rotation (4) or translation (3).
struct Track {
  int joint = 0;
  bool rotation = false;
  std::vector<std::vector<double>> data;  // per component, per frame
  std::vector<double> jitter;
  std::vector<double> tolerance;
  std::vector<unsigned char> noisy;
  std::vector<std::vector<double>> slope_prior;
  double bound = 0.0;  // the angle (radians) or component difference held at every frame
  KeyTrack fit;
};

struct State {
  const ClipFitState& clip;
  std::vector<Track> tracks;
  SelectionOptions selection;
};

std::vector<int> channels_of(const Joint& joint, ChannelKind kind) {
  std::vector<int> channels;
  for (std::size_t i = 0; i < joint.channels.size(); ++i) {
    if (kind_of(joint.channels[i]) == kind) {
      channels.push_back(joint.channel_offset + static_cast<int>(i));
    }
  }
  return channels;
}

void add_priors(Track& track) {
  const Kernel slope_kernel = derivative_kernel(gaussian_kernel(2.0));
  for (const std::vector<double>& component : track.data) {
    track.slope_prior.push_back(filter(slope_kernel, component));
  }
}

// The rotation's angle bound of joint j from the user's bounds (radians); unset when automatic.
std::optional<double> rotation_bound(const ClipFitState& state, int j, double reach) {
  const ResolvedBound given =
      bound_for(state.settings, state.result.target.skeleton.joints[j].name, &Bounds::rotation);
  std::optional<double> bound;
  if (given.value) bound = *given.value * kRadiansPerDegree;
  if (const std::optional<double>& budget = state.chain_budget[j].value) {
    // As split_joint_tolerance: the chain's share of the bound, over the joint's reach.
    const double split = *budget / std::max(reach, 1e-9);
    bound = bound ? std::min(*bound, split) : split;
  }
  return bound;
}

Track rotation_track_of(const ClipFitState& state, int j, double reach) {
  const Clip& target = state.result.target;
  Track track;
  track.joint = j;
  track.rotation = true;
  track.data.assign(4, std::vector<double>(target.frame_count));
  const std::vector<Eigen::Quaterniond> turns = rotation_track(target, j);
  for (int f = 0; f < target.frame_count; ++f) {
    for (int i = 0; i < 4; ++i) track.data[i][f] = turns[f].coeffs()[i];  // x, y, z, w
  }
  // A turn of a radians moves the components by about a / 2.
  const double floor = state.rotation_floor * kRadiansPerDegree / 2;
  const std::optional<double> given = rotation_bound(state, j, reach);
  double squares = 0;
  for (int i = 0; i < 4; ++i) {
    const double jitter = estimate_jitter(track.data[i]);
    track.jitter.push_back(jitter);
    const double noise_bound = state.jitter_factor * jitter;
    const double tolerance =
        given ? kTuning.quaternion_start * guaranteed_error(*given) : std::max(floor, noise_bound);
    track.tolerance.push_back(tolerance);
    track.noisy.push_back(!given && noise_bound > floor);
    squares += tolerance * tolerance;
  }
  track.bound = given ? *given : guaranteed_angle(std::sqrt(squares));
  add_priors(track);
  return track;
}

Track translation_track_of(const ClipFitState& state, int j) {
  const Clip& target = state.result.target;
  const Joint& joint = target.skeleton.joints[j];
  Track track;
  track.joint = j;
  track.data.assign(3, std::vector<double>(target.frame_count));
  track.jitter.assign(3, 0.0);
  track.tolerance.assign(3, 0.0);
  track.noisy.assign(3, 0);
  for (int axis = 0; axis < 3; ++axis) {
    std::fill(track.data[axis].begin(), track.data[axis].end(), joint.offset[axis]);
  }
  for (int c : channels_of(joint, ChannelKind::translation)) {
    const int axis = axis_of(target.channel_ref(c).type);
    const std::span<const double> values = target.channel(c);
    std::copy(values.begin(), values.end(), track.data[axis].begin());
    track.jitter[axis] = state.result.channels[c].jitter;
    track.tolerance[axis] = state.tolerance[c];
    track.noisy[axis] = state.noisy[c];
    track.bound = std::max(track.bound, state.tolerance[c]);
  }
  // An axis without a channel holds its offset: any tolerance keeps it exact.
  for (int axis = 0; axis < 3; ++axis) {
    if (track.tolerance[axis] == 0.0) track.tolerance[axis] = track.bound;
  }
  add_priors(track);
  return track;
}

std::vector<ChannelTarget> targets_of(const Track& track, const SelectionOptions& selection) {
  const double band_floor = selection.band_floor_scale *
                            (track.rotation ? kTuning.band_floor_rotation * kRadiansPerDegree / 2
                                            : kTuning.band_floor_translation);
  std::vector<ChannelTarget> targets;
  for (std::size_t i = 0; i < track.data.size(); ++i) {
    targets.push_back({track.data[i],
                       track.tolerance[i],
                       track.jitter[i],
                       track.slope_prior[i],
                       track.noisy[i] != 0,
                       band_floor,
                       {},
                       {}});
  }
  return targets;
}

void refit(State& state, const std::vector<int>& which) {
  const int frames = state.clip.result.target.frame_count;
  parallel_for(static_cast<int>(which.size()), state.clip.settings.threads, [&](int i) {
    Track& track = state.tracks[which[i]];
    track.fit = fit_group(targets_of(track, state.selection), frames, state.selection);
  });
}

// A fitted group as keys; a track that holds one value throughout becomes one key.
template <int N>
std::vector<VectorKey<N>> keys_of(const KeyTrack& fit) {
  std::vector<VectorKey<N>> keys(fit.key_count());
  bool constant = true;
  for (int k = 0; k < fit.key_count(); ++k) {
    keys[k].frame = fit.frame(k);
    for (int i = 0; i < N; ++i) {
      const KeyValues& values = fit.values(i);
      keys[k].value[i] = values.value[k];
      keys[k].in_slope[i] = values.slope_in[k];
      keys[k].out_slope[i] = values.slope_out[k];
      constant = constant && values.slope_in[k] == 0 && values.slope_out[k] == 0 &&
                 values.value[k] == values.value[0];
    }
  }
  if (constant) keys.resize(1);
  return keys;
}

// Unit values at the keys, with the slopes of the normalised curve there: the normalised
// curve is unchanged at the keys and to first order around them.
void normalise(std::vector<QuaternionKey>& keys) {
  for (QuaternionKey& key : keys) {
    const Eigen::Vector4d v(key.value.data());
    const double norm = v.norm();
    const Eigen::Vector4d u = v / norm;
    for (auto* slope : {&key.in_slope, &key.out_slope}) {
      const Eigen::Vector4d m(slope->data());
      const Eigen::Vector4d n = (m - u * u.dot(m)) / norm;
      for (int i = 0; i < 4; ++i) (*slope)[i] = n[i];
    }
    for (int i = 0; i < 4; ++i) key.value[i] = u[i];
  }
}

QuaternionKeys keys_of(const State& state) {
  const Clip& target = state.clip.result.target;
  QuaternionKeys keys;
  keys.skeleton = target.skeleton;
  keys.frame_time = target.frame_time;
  keys.frame_count = target.frame_count;
  keys.length_unit = target.length_unit;
  keys.joints.resize(target.skeleton.joints.size());
  for (const Track& track : state.tracks) {
    JointKeys& joint = keys.joints[track.joint];
    if (track.rotation) {
      joint.rotation = keys_of<4>(track.fit);
      normalise(joint.rotation);
    } else {
      joint.translation = keys_of<3>(track.fit);
    }
  }
  return keys;
}

// With a joint tolerance, tightens the tracks above every joint still too far off; gives the
// tracks to refit. (Each rotation is within its own bound already: checked_keys.)
std::vector<int> tighten(State& state, const QuaternionErrors& errors) {
  const Skeleton& skeleton = state.clip.result.target.skeleton;
  const std::optional<double>& joint_bound = state.clip.settings.bounds.joint;
  if (!joint_bound) return {};
  std::vector<double> factor(state.tracks.size(), 1.0);
  std::vector<std::vector<int>> tracks_of(skeleton.joints.size());
  for (std::size_t t = 0; t < state.tracks.size(); ++t) {
    tracks_of[state.tracks[t].joint].push_back(static_cast<int>(t));
  }
  for (std::size_t j = 0; j < errors.joints.size(); ++j) {
    if (errors.joints[j].max <= *joint_bound) continue;
    const double f = std::clamp(kTuning.joint_aim * *joint_bound / errors.joints[j].max,
                                kTuning.joint_min_factor, kTuning.joint_max_factor);
    for (int a = skeleton.joints[j].parent; a >= 0; a = skeleton.joints[a].parent) {
      for (int t : tracks_of[a]) factor[t] = std::min(factor[t], f);
    }
  }
  std::vector<int> which;
  for (std::size_t t = 0; t < state.tracks.size(); ++t) {
    if (factor[t] >= 1.0) continue;
    for (double& tolerance : state.tracks[t].tolerance) tolerance *= factor[t];
    which.push_back(static_cast<int>(t));
  }
  return which;
}

// The frames where a rotation track's angle is over its bound.
std::vector<int> frames_over(const Track& track, const std::vector<QuaternionKey>& keys) {
  std::vector<int> over;
  for (std::size_t f = 0; f < track.data[0].size(); ++f) {
    const Eigen::Quaterniond data(track.data[3][f], track.data[0][f], track.data[1][f],
                                  track.data[2][f]);
    const double frame = static_cast<double>(f);
    if (rotation_angle_between(data, evaluate_rotation(keys, frame)) * kRadiansPerDegree >
        track.bound) {
      over.push_back(static_cast<int>(f));
    }
  }
  return over;
}

// Where the components' errors added up to more than the angle allows, or normalising the
// keys' values moved a segment that turns fast (a glitch of the capture) over the bound: keys
// on the data at the frames still over it, with the data's slopes, until none is. It ends:
// with a key at every frame the curve is the data. (Measured at 0.5 deg: cmu_01_01 10194 keys
// against 10719 when the whole joint was tightened and refitted instead, bandai1_walk 1098
// against 1102.)
void key_frames_over(const Track& track, std::vector<QuaternionKey>& keys) {
  const int frames = static_cast<int>(track.data[0].size());
  fit::key_frames_over(
      keys, 0, frames - 1,
      [&](const std::vector<QuaternionKey>& current) { return frames_over(track, current); },
      [&](int i, int f) { return track.data[i][f]; });
}

// The keys of the fitted tracks with the last resort applied, as they will be written: what the
// tightening measures.
QuaternionKeys checked_keys(const State& state) {
  QuaternionKeys keys = keys_of(state);
  for (const Track& track : state.tracks) {
    if (track.rotation) key_frames_over(track, keys.joints[track.joint].rotation);
  }
  return keys;
}

}  // namespace

QuaternionReport fit_quaternions(const ClipFitState& clip) {
  const Clip& target = clip.result.target;
  State state{clip, {}, selection_options(target, clip.settings)};
  state.selection.weighted = false;  // glTF's tangents: handles at a third
  const std::vector<double> reach = joint_reach(target.skeleton);
  for (std::size_t j = 0; j < target.skeleton.joints.size(); ++j) {
    const Joint& joint = target.skeleton.joints[j];
    const int index = static_cast<int>(j);
    if (joint.has(ChannelKind::rotation)) {
      state.tracks.push_back(rotation_track_of(clip, index, reach[j]));
    }
    if (joint.has(ChannelKind::translation)) {
      state.tracks.push_back(translation_track_of(clip, index));
    }
  }
  std::vector<int> all(state.tracks.size());
  for (std::size_t t = 0; t < all.size(); ++t) all[t] = static_cast<int>(t);
  refit(state, all);
  QuaternionKeys keys = checked_keys(state);
  for (int round = 0; round < kTuning.joint_rounds && clip.settings.bounds.joint; ++round) {
    const std::vector<int> which = tighten(state, quaternion_errors(target, keys));
    if (which.empty()) break;
    refit(state, which);
    keys = checked_keys(state);
  }
  QuaternionReport fit;
  fit.keys = std::move(keys);
  fit.rotation_tolerance.assign(target.skeleton.joints.size(), 0.0);
  fit.translation_tolerance.assign(target.skeleton.joints.size(), 0.0);
  for (const Track& track : state.tracks) {
    if (track.rotation) {
      fit.rotation_tolerance[track.joint] = track.bound / kRadiansPerDegree;
    } else {
      fit.translation_tolerance[track.joint] = track.bound;
    }
  }
  return fit;
}

}  // namespace keyfit::fit
