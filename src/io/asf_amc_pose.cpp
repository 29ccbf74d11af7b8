// From ASF/AMC's pose convention to keyfit's BVH-style skeleton and clip (see asf_amc.h).
#include <fmt/format.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <set>
#include <string>
#include <vector>

#include "keyfit/io/asf_amc.h"
#include "keyfit/kinematics.h"

namespace keyfit::asf_amc {
namespace {

using Order = std::array<std::uint8_t, 3>;

constexpr double kDegreesPerRadian = 180.0 / std::numbers::pi;

double radians(double value, AngleUnit unit) {
  return unit == AngleUnit::radians ? value : value / kDegreesPerRadian;
}

Eigen::Matrix3d about(int axis, double radians) {
  return Eigen::AngleAxisd(radians, Eigen::Vector3d::Unit(axis)).toRotationMatrix();
}

// Turns about fixed axes in `order`, the first first: XYZ gives Rz * Ry * Rx.
Eigen::Matrix3d fixed_axes(const Order& order, const std::array<double, 3>& radians_by_axis) {
  Eigen::Matrix3d r = Eigen::Matrix3d::Identity();
  for (std::uint8_t axis : order) r = about(axis, radians_by_axis[axis]) * r;
  return r;
}

// The axes of the rotation dofs in file order, the missing ones after them in x, y, z order.
Order rotation_sequence(const std::vector<Dof>& dofs) {
  Order order{};
  bool used[3] = {false, false, false};
  std::size_t n = 0;
  for (Dof dof : dofs) {
    if (!is_rotation(dof)) continue;
    const int axis = axis_of(dof);
    used[axis] = true;
    order[n++] = static_cast<std::uint8_t>(axis);
  }
  for (std::uint8_t axis = 0; axis < 3; ++axis) {
    if (!used[axis]) order[n++] = axis;
  }
  return order;
}

bool any_rotation(const std::vector<Dof>& dofs) {
  return std::any_of(dofs.begin(), dofs.end(), is_rotation);
}

bool any_translation(const std::vector<Dof>& dofs) {
  return std::any_of(dofs.begin(), dofs.end(), [](Dof dof) { return !is_rotation(dof); });
}

// BVH channels for a rotation that turns about `sequence` (fixed axes, first first): the
// reverse order, since R = R_first * R_second * R_third of BVH is then the same product.
void add_rotation_channels(Joint& joint, const Order& sequence) {
  static constexpr ChannelType kTypes[] = {ChannelType::x_rotation, ChannelType::y_rotation,
                                           ChannelType::z_rotation};
  for (int k = 2; k >= 0; --k)
    joint.channels.push_back(kTypes[sequence[static_cast<std::size_t>(k)]]);
}

bool root_rotates(const AsfSkeleton& asf) {
  const auto& o = asf.root_orientation;
  return any_rotation(asf.root_order) || o[0] != 0.0 || o[1] != 0.0 || o[2] != 0.0;
}

std::array<double, 3> scaled(const std::array<double, 3>& v, double factor) {
  return {v[0] * factor, v[1] * factor, v[2] * factor};
}

struct Layout {
  Skeleton skeleton;
  std::vector<int> joint_of_bone;  // index into skeleton.joints per bone
};

Layout layout(const AsfSkeleton& asf) {
  Layout out;
  auto& joints = out.skeleton.joints;
  const double inches = 1.0 / asf.length;
  Joint root;
  root.name = "root";
  root.offset = scaled(asf.root_position, inches);
  if (any_translation(asf.root_order)) {
    root.channels = {ChannelType::x_position, ChannelType::y_position, ChannelType::z_position};
  }
  if (root_rotates(asf)) add_rotation_channels(root, rotation_sequence(asf.root_order));
  joints.push_back(std::move(root));

  std::set<std::string> taken;
  for (const AsfBone& bone : asf.bones) taken.insert(bone.name);
  taken.insert("root");
  out.joint_of_bone.assign(asf.bones.size(), -1);
  // Depth first, children in :hierarchy order: (bone, joint of its parent).
  std::vector<std::pair<int, int>> stack;
  for (auto it = asf.root_children.rbegin(); it != asf.root_children.rend(); ++it) {
    stack.emplace_back(*it, 0);
  }
  while (!stack.empty()) {
    const auto [b, parent_joint] = stack.back();
    stack.pop_back();
    const AsfBone& bone = asf.bones[static_cast<std::size_t>(b)];
    Joint joint;
    joint.name = bone.name;
    joint.parent = parent_joint;
    if (bone.parent >= 0) {
      const AsfBone& parent = asf.bones[static_cast<std::size_t>(bone.parent)];
      joint.offset = scaled(parent.direction, parent.length * inches);
    }
    if (any_rotation(bone.dofs)) add_rotation_channels(joint, rotation_sequence(bone.dofs));
    const int index = static_cast<int>(joints.size());
    out.joint_of_bone[static_cast<std::size_t>(b)] = index;
    joints.push_back(std::move(joint));
    if (bone.children.empty()) {
      Joint end;
      const std::string base = bone.name + "_End";
      end.name = base;
      for (int suffix = 2; taken.count(end.name) != 0; ++suffix) {
        end.name = base + std::to_string(suffix);
      }
      taken.insert(end.name);
      end.parent = index;
      end.end_site = true;
      end.offset = scaled(bone.direction, bone.length * inches);
      joints.push_back(std::move(end));
    }
    for (auto it = bone.children.rbegin(); it != bone.children.rend(); ++it) {
      stack.emplace_back(*it, index);
    }
  }
  finalize_skeleton(out.skeleton);
  return out;
}

// Writes one joint's rotation channels of every frame; `rotation(f)` is its matrix on frame f.
template <class RotationOf>
void write_rotations(const Joint& joint, int frames, std::vector<double>& samples,
                     RotationOf rotation) {
  std::size_t first_rotation = 0;
  while (first_rotation < joint.channels.size() &&
         kind_of(joint.channels[first_rotation]) != ChannelKind::rotation) {
    ++first_rotation;
  }
  const std::size_t frame_count = static_cast<std::size_t>(frames);
  std::array<double, 3> previous{};
  for (int f = 0; f < frames; ++f) {
    const std::array<double, 3> angles =
        nearest_euler(joint.rotation_order, rotation(f), f == 0 ? nullptr : &previous);
    previous = angles;
    for (std::size_t n = 0; n < 3; ++n) {
      const ChannelType type = joint.channels[first_rotation + n];
      const std::size_t channel =
          static_cast<std::size_t>(joint.channel_offset) + first_rotation + n;
      samples[channel * frame_count + static_cast<std::size_t>(f)] = angles[axis_of(type)];
    }
  }
}

Status check_motion(const AsfSkeleton& asf, const AmcMotion& motion) {
  if (motion.frame_count < 1) return Error{"the motion has no frames"};
  const std::size_t frames = static_cast<std::size_t>(motion.frame_count);
  bool fits = motion.root.size() == frames * asf.root_order.size() &&
              motion.bones.size() == asf.bones.size();
  for (std::size_t b = 0; fits && b < asf.bones.size(); ++b) {
    fits = motion.bones[b].size() == frames * asf.bones[b].dofs.size();
  }
  if (!fits) return Error{"the motion does not fit the skeleton (values per frame differ)"};
  return {};
}

}  // namespace

Skeleton to_skeleton(const AsfSkeleton& asf) {
  return layout(asf).skeleton;
}

Result<Clip> to_clip(const AsfSkeleton& asf, const AmcMotion& motion, double fps) {
  if (!(fps > 0.0) || !std::isfinite(fps) || !std::isfinite(1.0 / fps)) {
    return Error{
        fmt::format("the frame rate must be a positive number of frames a second, got {}", fps)};
  }
  if (Status fits = check_motion(asf, motion); !fits) return fits.error();
  const Layout shape = layout(asf);
  const Skeleton& skeleton = shape.skeleton;
  const int frames = motion.frame_count;
  const std::size_t frame_count = static_cast<std::size_t>(frames);
  std::vector<double> samples(static_cast<std::size_t>(skeleton.channel_count()) * frame_count,
                              0.0);
  const double inches = 1.0 / asf.length;

  // The root: position + the translations of its order; Q = O * M.
  const Joint& root = skeleton.joints[0];
  const std::size_t root_values = asf.root_order.size();
  if (root.has(ChannelKind::translation)) {
    for (int f = 0; f < frames; ++f) {
      std::array<double, 3> position = asf.root_position;
      for (std::size_t k = 0; k < root_values; ++k) {
        const Dof dof = asf.root_order[k];
        if (!is_rotation(dof)) {
          position[static_cast<std::size_t>(axis_of(dof))] +=
              motion.root[static_cast<std::size_t>(f) * root_values + k];
        }
      }
      for (std::size_t axis = 0; axis < 3; ++axis) {
        samples[(static_cast<std::size_t>(root.channel_offset) + axis) * frame_count +
                static_cast<std::size_t>(f)] = position[axis] * inches;
      }
    }
  }
  if (root.has(ChannelKind::rotation)) {
    std::array<double, 3> offset{};
    for (std::size_t axis = 0; axis < 3; ++axis) {
      offset[axis] = radians(asf.root_orientation[axis], asf.angle);
    }
    const Eigen::Matrix3d orientation = fixed_axes(asf.root_axis, offset);
    const Order sequence = rotation_sequence(asf.root_order);
    write_rotations(root, frames, samples, [&](int f) {
      std::array<double, 3> angles{};
      for (std::size_t k = 0; k < root_values; ++k) {
        const Dof dof = asf.root_order[k];
        if (is_rotation(dof)) {
          angles[static_cast<std::size_t>(axis_of(dof))] =
              radians(motion.root[static_cast<std::size_t>(f) * root_values + k], motion.angle);
        }
      }
      return Eigen::Matrix3d(orientation * fixed_axes(sequence, angles));
    });
  }

  // The bones: L = C * M * C^-1.
  for (std::size_t b = 0; b < asf.bones.size(); ++b) {
    const AsfBone& bone = asf.bones[b];
    if (bone.dofs.empty()) continue;
    const Joint& joint = skeleton.joints[static_cast<std::size_t>(shape.joint_of_bone[b])];
    std::array<double, 3> axis{};
    for (std::size_t k = 0; k < 3; ++k) axis[k] = radians(bone.axis[k], asf.angle);
    const Eigen::Matrix3d c = fixed_axes(bone.axis_order, axis);
    const Eigen::Matrix3d c_inverse = c.transpose();
    const Order sequence = rotation_sequence(bone.dofs);
    const std::size_t count = bone.dofs.size();
    const std::vector<double>& values = motion.bones[b];
    write_rotations(joint, frames, samples, [&](int f) {
      std::array<double, 3> angles{};
      for (std::size_t k = 0; k < count; ++k) {
        angles[static_cast<std::size_t>(axis_of(bone.dofs[k]))] =
            radians(values[static_cast<std::size_t>(f) * count + k], motion.angle);
      }
      return Eigen::Matrix3d(c * fixed_axes(sequence, angles) * c_inverse);
    });
  }

  Result<Clip> clip = make_clip(skeleton, 1.0 / fps, frames, std::move(samples));
  if (!clip) return clip;
  // As CMU states: file lengths are inches times the length factor, divided out above.
  clip->length_unit = LengthUnit::inch;
  return clip;
}

}  // namespace keyfit::asf_amc
