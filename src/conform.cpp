#include "keyfit/conform.h"

#include <fmt/format.h>

#include <cmath>

#include "keyfit/kinematics.h"

namespace keyfit {
namespace {

Status check_joints(const Skeleton& layout, const Skeleton& b) {
  if (layout.joints.size() != b.joints.size()) {
    return Error{
        fmt::format("A has {} joints and end sites, B {}", layout.joints.size(), b.joints.size())};
  }
  for (std::size_t j = 0; j < b.joints.size(); ++j) {
    const Joint& x = layout.joints[j];
    const Joint& y = b.joints[j];
    if (x.name != y.name || x.parent != y.parent || x.end_site != y.end_site) {
      return Error{fmt::format("joint {} differs: A {} (parent {}{}), B {} (parent {}{})", j,
                               x.name, x.parent, x.end_site ? ", end site" : "", y.name, y.parent,
                               y.end_site ? ", end site" : "")};
    }
  }
  return {};
}

// Joint j's local rotation and translation on frame `values` (a frame of `skeleton`).
void local_pose(const Skeleton& skeleton, std::size_t j, const std::vector<double>& values,
                Eigen::Matrix3d& rotation, Eigen::Vector3d& translation) {
  const Joint& joint = skeleton.joints[j];
  std::array<double, 3> angles{};
  translation = {joint.offset[0], joint.offset[1], joint.offset[2]};
  for (std::size_t n = 0; n < joint.channels.size(); ++n) {
    const double value = values[static_cast<std::size_t>(joint.channel_offset) + n];
    const ChannelType type = joint.channels[n];
    if (kind_of(type) == ChannelKind::rotation) {
      angles[static_cast<std::size_t>(axis_of(type))] = value;
    } else {
      translation[axis_of(type)] = value;
    }
  }
  rotation = joint.has(ChannelKind::rotation) ? euler_to_matrix(joint.rotation_order, angles)
                                              : Eigen::Matrix3d::Identity();
}

// A joint's rotation channels on one frame, by axis.
std::array<double, 3> angles_of(const Joint& joint, const std::vector<double>& values) {
  std::array<double, 3> angles{};
  for (std::size_t n = 0; n < joint.channels.size(); ++n) {
    if (kind_of(joint.channels[n]) != ChannelKind::rotation) continue;
    angles[static_cast<std::size_t>(axis_of(joint.channels[n]))] =
        values[static_cast<std::size_t>(joint.channel_offset) + n];
  }
  return angles;
}

}  // namespace

Clip scaled_lengths(Clip clip, double factor) {
  for (Joint& joint : clip.skeleton.joints) {
    for (double& x : joint.offset) x *= factor;
  }
  for (int c = 0; c < clip.channel_count(); ++c) {
    if (clip.channel_kind(c) != ChannelKind::translation) continue;
    for (double& x : clip.channel(c)) x *= factor;
  }
  for (double& x : clip.markers.samples) x *= factor;
  return clip;
}

bool same_joints_other_channels(const Skeleton& a, const Skeleton& b) {
  if (!check_joints(a, b)) return false;
  for (std::size_t j = 0; j < a.joints.size(); ++j) {
    if (a.joints[j].channels != b.joints[j].channels) return true;
  }
  return false;
}

Result<Clip> conform_to(const Clip& b, const Clip& like, std::vector<std::string>* dropped) {
  const Skeleton& layout = like.skeleton;
  if (Status same = check_joints(layout, b.skeleton); !same) return same.error();
  const bool near_like = like.frame_count == b.frame_count && !like.samples.empty();
  Clip out = b;
  out.skeleton = layout;
  for (std::size_t j = 0; j < layout.joints.size(); ++j) {
    out.skeleton.joints[j].offset = b.skeleton.joints[j].offset;
  }
  const auto frames = static_cast<std::size_t>(b.frame_count);
  out.samples.assign(static_cast<std::size_t>(layout.channel_count()) * frames, 0.0);
  std::vector<double> values;
  std::vector<double> like_values;
  std::vector<std::array<double, 3>> previous(layout.joints.size());
  std::vector<bool> lost(layout.joints.size(), false);
  for (int f = 0; f < b.frame_count; ++f) {
    gather_frame(b, f, values);
    if (near_like) gather_frame(like, f, like_values);
    for (std::size_t j = 0; j < layout.joints.size(); ++j) {
      const Joint& joint = out.skeleton.joints[j];
      Eigen::Matrix3d rotation;
      Eigen::Vector3d translation;
      local_pose(b.skeleton, j, values, rotation, translation);
      const bool rotates = joint.has(ChannelKind::rotation);
      std::array<double, 3> angles{};
      if (rotates && near_like) {
        angles = nearest_euler(joint.rotation_order, rotation,
                               &(previous[j] = angles_of(joint, like_values)));
      } else if (rotates) {
        angles = nearest_euler(joint.rotation_order, rotation, f == 0 ? nullptr : &previous[j]);
        previous[j] = angles;
      } else if (!rotation.isIdentity(1e-9)) {
        lost[j] = true;
      }
      bool on_channel[3] = {false, false, false};
      for (std::size_t n = 0; n < joint.channels.size(); ++n) {
        const ChannelType type = joint.channels[n];
        const auto axis = static_cast<std::size_t>(axis_of(type));
        const double value = kind_of(type) == ChannelKind::rotation
                                 ? angles[axis]
                                 : translation[static_cast<int>(axis)];
        if (kind_of(type) == ChannelKind::translation) on_channel[axis] = true;
        out.samples[(static_cast<std::size_t>(joint.channel_offset) + n) * frames +
                    static_cast<std::size_t>(f)] = value;
      }
      for (int axis = 0; axis < 3; ++axis) {
        const double off = joint.offset[static_cast<std::size_t>(axis)];
        if (!on_channel[axis] && std::abs(translation[axis] - off) > 1e-9 * (1 + std::abs(off))) {
          lost[j] = true;
        }
      }
    }
  }
  for (std::size_t j = 0; dropped && j < lost.size(); ++j) {
    if (lost[j]) {
      dropped->push_back(
          fmt::format("joint {}: B moves it in ways A has no channels for", layout.joints[j].name));
    }
  }
  return out;
}

}  // namespace keyfit
