#include "keyfit/quaternion_keys.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "keyfit/kinematics.h"
#include "vector_key_checks.h"

namespace keyfit {
namespace {

Status check_rotations(const std::vector<QuaternionKey>& keys, const std::string& what) {
  for (std::size_t k = 0; k < keys.size(); ++k) {
    const auto& v = keys[k].value;
    const double norm = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2] + v[3] * v[3]);
    if (std::abs(norm - 1.0) > 1e-6) {
      return Error{fmt::format("{} key {}: quaternion of norm {}, not 1", what, k, norm)};
    }
  }
  return {};
}

// Keys through every sample, with the slopes of linear interpolation.
template <int N>
std::vector<VectorKey<N>> dense_track(const std::vector<std::array<double, N>>& values) {
  const std::size_t n = values.size();
  std::vector<VectorKey<N>> keys(n);
  for (std::size_t f = 0; f < n; ++f) {
    keys[f].frame = static_cast<double>(f);
    keys[f].value = values[f];
    for (int i = 0; i < N; ++i) {
      const double before = f > 0 ? values[f][i] - values[f - 1][i] : 0.0;
      const double after = f + 1 < n ? values[f + 1][i] - values[f][i] : 0.0;
      keys[f].in_slope[i] = f > 0 ? before : after;
      keys[f].out_slope[i] = f + 1 < n ? after : before;
    }
  }
  return keys;
}

std::vector<std::array<double, 3>> translation_values(const Clip& clip, int j) {
  const Joint& joint = clip.skeleton.joints[j];
  std::vector<std::array<double, 3>> values(clip.frame_count);
  for (int f = 0; f < clip.frame_count; ++f) values[f] = joint.offset;
  for (std::size_t i = 0; i < joint.channels.size(); ++i) {
    if (kind_of(joint.channels[i]) != ChannelKind::translation) continue;
    const int axis = axis_of(joint.channels[i]);
    const std::span<const double> channel =
        clip.channel(joint.channel_offset + static_cast<int>(i));
    for (int f = 0; f < clip.frame_count; ++f) values[f][axis] = channel[f];
  }
  return values;
}

}  // namespace

int QuaternionKeys::key_count() const {
  int count = 0;
  for (const JointKeys& joint : joints) {
    count += static_cast<int>(joint.rotation.size() + joint.translation.size());
  }
  return count;
}

Status validate_quaternion_keys(const QuaternionKeys& keys) {
  if (Status skeleton = validate_skeleton(keys.skeleton); !skeleton) return skeleton;
  if (!(keys.frame_time > 0) || !std::isfinite(keys.frame_time) || keys.frame_count < 1) {
    return Error{"quaternion keys need a positive frame time and at least one frame"};
  }
  if (keys.joints.size() != keys.skeleton.joints.size()) {
    return Error{fmt::format("quaternion keys: {} joint tracks for {} joints", keys.joints.size(),
                             keys.skeleton.joints.size())};
  }
  for (std::size_t j = 0; j < keys.joints.size(); ++j) {
    const Joint& joint = keys.skeleton.joints[j];
    const JointKeys& track = keys.joints[j];
    if (!track.rotation.empty() && !joint.has(ChannelKind::rotation)) {
      return Error{fmt::format("{}: a rotation track on a joint without rotation", joint.name)};
    }
    if (!track.translation.empty() && !joint.has(ChannelKind::translation)) {
      return Error{fmt::format("{}: a translation track on a joint without position", joint.name)};
    }
    const std::string rotation = joint.name + " rotation";
    if (Status ok = check_vector_keys(track.rotation, keys.frame_count, rotation); !ok) return ok;
    if (Status ok = check_rotations(track.rotation, rotation); !ok) return ok;
    if (Status ok =
            check_vector_keys(track.translation, keys.frame_count, joint.name + " translation");
        !ok) {
      return ok;
    }
  }
  return {};
}

std::vector<Eigen::Quaterniond> rotation_track(const Clip& clip, int j) {
  const Joint& joint = clip.skeleton.joints[j];
  std::vector<int> channel_of_axis(3, -1);
  for (std::size_t i = 0; i < joint.channels.size(); ++i) {
    if (kind_of(joint.channels[i]) == ChannelKind::rotation) {
      channel_of_axis[axis_of(joint.channels[i])] = joint.channel_offset + static_cast<int>(i);
    }
  }
  std::vector<Eigen::Quaterniond> track(clip.frame_count);
  for (int f = 0; f < clip.frame_count; ++f) {
    std::array<double, 3> degrees{};
    for (int axis = 0; axis < 3; ++axis) {
      if (channel_of_axis[axis] >= 0) degrees[axis] = clip.channel(channel_of_axis[axis])[f];
    }
    Eigen::Quaterniond q(euler_to_matrix(joint.rotation_order, degrees));
    const bool flip = f == 0 ? q.w() < 0 : q.coeffs().dot(track[f - 1].coeffs()) < 0;
    if (flip) q.coeffs() = -q.coeffs();
    track[f] = q;
  }
  return track;
}

QuaternionKeys dense_quaternion_keys(const Clip& clip) {
  QuaternionKeys keys;
  keys.skeleton = clip.skeleton;
  keys.frame_time = clip.frame_time;
  keys.frame_count = clip.frame_count;
  keys.length_unit = clip.length_unit;
  keys.joints.resize(clip.skeleton.joints.size());
  for (std::size_t j = 0; j < keys.joints.size(); ++j) {
    const Joint& joint = clip.skeleton.joints[j];
    if (joint.has(ChannelKind::rotation)) {
      std::vector<std::array<double, 4>> values;
      for (const Eigen::Quaterniond& q : rotation_track(clip, static_cast<int>(j))) {
        values.push_back({q.x(), q.y(), q.z(), q.w()});
      }
      keys.joints[j].rotation = dense_track<4>(values);
    }
    if (joint.has(ChannelKind::translation)) {
      keys.joints[j].translation = dense_track<3>(translation_values(clip, static_cast<int>(j)));
    }
  }
  return keys;
}

std::array<double, 4> evaluate_components(std::span<const QuaternionKey> keys, double frame) {
  return evaluate_vector<4>(keys, frame);
}

Eigen::Quaterniond evaluate_rotation(std::span<const QuaternionKey> keys, double frame) {
  if (keys.empty()) return Eigen::Quaterniond::Identity();
  const std::array<double, 4> q = evaluate_vector<4>(keys, frame);
  return Eigen::Quaterniond(q[3], q[0], q[1], q[2]).normalized();
}

Eigen::Vector3d evaluate_translation(std::span<const TranslationKey> keys, double frame) {
  const std::array<double, 3> t = evaluate_vector<3>(keys, frame);
  return {t[0], t[1], t[2]};
}

void joint_positions(const QuaternionKeys& keys, double frame,
                     std::vector<Eigen::Vector3d>& world) {
  const std::vector<Joint>& joints = keys.skeleton.joints;
  world.resize(joints.size());
  std::vector<Eigen::Quaterniond> rotation(joints.size());
  for (std::size_t j = 0; j < joints.size(); ++j) {
    const JointKeys& track = keys.joints[j];
    const Eigen::Vector3d local =
        track.translation.empty()
            ? Eigen::Vector3d(joints[j].offset[0], joints[j].offset[1], joints[j].offset[2])
            : evaluate_translation(track.translation, frame);
    const Eigen::Quaterniond turn = evaluate_rotation(track.rotation, frame);
    const int parent = joints[j].parent;
    if (parent < 0) {
      world[j] = local;
      rotation[j] = turn;
    } else {
      world[j] = world[parent] + rotation[parent] * local;
      rotation[j] = rotation[parent] * turn;
    }
  }
}

}  // namespace keyfit
