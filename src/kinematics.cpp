#include "keyfit/kinematics.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <numbers>

namespace keyfit {
namespace {

constexpr double kRadiansPerDegree = std::numbers::pi / 180.0;

Eigen::Matrix3d axis_rotation(int axis, double degrees) {
  const double radians = degrees * kRadiansPerDegree;
  const double c = std::cos(radians);
  const double s = std::sin(radians);
  Eigen::Matrix3d r;
  switch (axis) {
    case 0:
      r << 1, 0, 0, 0, c, -s, 0, s, c;
      break;
    case 1:
      r << c, 0, s, 0, 1, 0, -s, 0, c;
      break;
    default:
      r << c, -s, 0, s, c, 0, 0, 0, 1;
      break;
  }
  return r;
}

}  // namespace

Eigen::Matrix3d euler_to_matrix(const RotationOrder& order,
                                const std::array<double, 3>& degrees_by_axis) {
  return axis_rotation(order[0], degrees_by_axis[order[0]]) *
         axis_rotation(order[1], degrees_by_axis[order[1]]) *
         axis_rotation(order[2], degrees_by_axis[order[2]]);
}

std::array<double, 3> matrix_to_euler(const RotationOrder& order, const Eigen::Matrix3d& rotation) {
  const int i = order[0];
  const int j = order[1];
  const int k = order[2];
  // For a cyclic order (XYZ, YZX, ZXY) R(i,k) = sin(b); the other three orders flip signs.
  const double s = (j - i + 3) % 3 == 1 ? 1.0 : -1.0;
  const auto& r = rotation;
  const double sin_b = std::clamp(s * r(i, k), -1.0, 1.0);
  double a = 0.0;
  double b = std::asin(sin_b);
  double c = 0.0;
  if (std::abs(sin_b) < 1.0 - 1e-12) {
    a = std::atan2(-s * r(j, k), r(k, k));
    c = std::atan2(-s * r(i, j), r(i, i));
  } else {
    // Gimbal lock: only a +- c is defined; put it all on the first axis.
    a = std::atan2(s * r(k, j), r(j, j));
  }
  std::array<double, 3> degrees{};
  degrees[i] = a / kRadiansPerDegree;
  degrees[j] = b / kRadiansPerDegree;
  degrees[k] = c / kRadiansPerDegree;
  return degrees;
}

std::array<double, 3> nearest_euler(const RotationOrder& order, const Eigen::Matrix3d& rotation,
                                    const std::array<double, 3>* previous) {
  std::array<double, 3> a = matrix_to_euler(order, rotation);
  if (!previous) return a;
  const int first = order[0];
  const int middle = order[1];
  const int last = order[2];
  if (std::abs(std::cos(a[middle] * kRadiansPerDegree)) < 1e-9) {
    // Gimbal lock: the last angle keeps its previous value, the first takes the rest.
    const double kept = (*previous)[last];
    a = matrix_to_euler(order, rotation * axis_rotation(last, -kept));
    a[last] += kept;
  }
  std::array<double, 3> b = a;
  b[first] += 180.0;
  b[middle] = 180.0 - b[middle];
  b[last] += 180.0;
  double best_distance = 0.0;
  std::array<double, 3> best{};
  for (int candidate = 0; candidate < 2; ++candidate) {
    std::array<double, 3> angles = candidate == 0 ? a : b;
    double distance = 0.0;
    for (int axis = 0; axis < 3; ++axis) {
      const double turns = std::round(((*previous)[axis] - angles[axis]) / 360.0);
      angles[axis] += 360.0 * turns;
      distance += std::abs(angles[axis] - (*previous)[axis]);
    }
    if (candidate == 0 || distance < best_distance) {
      best = angles;
      best_distance = distance;
    }
  }
  return best;
}

void joint_transforms(const Skeleton& skeleton, std::span<const double> frame_values,
                      std::vector<JointTransform>& world) {
  assert(frame_values.size() >= static_cast<std::size_t>(skeleton.channel_count()));
  const auto& joints = skeleton.joints;
  world.resize(joints.size());
  for (std::size_t j = 0; j < joints.size(); ++j) {
    const Joint& joint = joints[j];
    Eigen::Vector3d translation(joint.offset[0], joint.offset[1], joint.offset[2]);
    std::array<double, 3> degrees{};
    bool rotates = false;
    for (std::size_t n = 0; n < joint.channels.size(); ++n) {
      const ChannelType type = joint.channels[n];
      const double value = frame_values[static_cast<std::size_t>(joint.channel_offset) + n];
      if (kind_of(type) == ChannelKind::translation) {
        translation[axis_of(type)] = value;  // replaces the offset on its axis
      } else {
        degrees[static_cast<std::size_t>(axis_of(type))] = value;
        rotates = true;
      }
    }
    const Eigen::Matrix3d local =
        rotates ? euler_to_matrix(joint.rotation_order, degrees) : Eigen::Matrix3d::Identity();
    JointTransform& out = world[j];
    if (joint.parent < 0) {
      out.rotation = local;
      out.position = translation;
    } else {
      const JointTransform& parent = world[static_cast<std::size_t>(joint.parent)];
      out.position = parent.position + parent.rotation * translation;
      out.rotation = parent.rotation * local;
    }
  }
}

void joint_positions(const Skeleton& skeleton, std::span<const double> frame_values,
                     std::vector<Eigen::Vector3d>& world) {
  std::vector<JointTransform> transforms;
  joint_transforms(skeleton, frame_values, transforms);
  world.resize(transforms.size());
  for (std::size_t j = 0; j < transforms.size(); ++j) world[j] = transforms[j].position;
}

void gather_frame(const Clip& clip, int frame, std::vector<double>& values) {
  assert(frame >= 0 && frame < clip.frame_count);
  const int channels = clip.channel_count();
  values.resize(static_cast<std::size_t>(channels));
  for (int c = 0; c < channels; ++c) {
    values[static_cast<std::size_t>(c)] = clip.channel(c)[static_cast<std::size_t>(frame)];
  }
}

void joint_positions(const Clip& clip, int frame, std::vector<Eigen::Vector3d>& world) {
  std::vector<double> values;
  gather_frame(clip, frame, values);
  joint_positions(clip.skeleton, values, world);
}

namespace {

// The joint where the body branches: from a single root down through joints with one child
// (a reference root at the origin above the hips, as some exporters write), the first with
// more; -1 with several roots.
int branching_joint(const Skeleton& skeleton) {
  const int n = static_cast<int>(skeleton.joints.size());
  std::vector<int> children(n, 0);
  std::vector<int> only_child(n, -1);
  int roots = 0;
  for (int j = 0; j < n; ++j) {
    const int parent = skeleton.joints[j].parent;
    if (parent < 0) {
      ++roots;
      continue;
    }
    ++children[parent];
    only_child[parent] = j;
  }
  if (roots != 1) return -1;
  int joint = 0;
  while (children[joint] == 1) joint = only_child[joint];
  return children[joint] == 0 ? 0 : joint;  // a plain chain: all of it
}

}  // namespace

double body_size(const Skeleton& skeleton) {
  const std::size_t n = skeleton.joints.size();
  if (n == 0) return 0.0;
  const int body = branching_joint(skeleton);
  std::vector<Eigen::Vector3d> rest(n);
  std::vector<unsigned char> inside(n, static_cast<unsigned char>(body < 0));
  Eigen::Vector3d low = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d high = -low;
  for (std::size_t j = 0; j < n; ++j) {  // parents come before their children
    const Joint& joint = skeleton.joints[j];
    const Eigen::Vector3d offset(joint.offset[0], joint.offset[1], joint.offset[2]);
    rest[j] = joint.parent < 0 ? offset : rest[joint.parent] + offset;
    if (static_cast<int>(j) == body || (joint.parent >= 0 && inside[joint.parent])) inside[j] = 1;
    if (!inside[j]) continue;
    low = low.cwiseMin(rest[j]);
    high = high.cwiseMax(rest[j]);
  }
  return (high - low).maxCoeff();
}

double marker_cloud_size(const Clip& clip) {
  const Markers& markers = clip.markers;
  std::vector<double> extents;
  for (int f = 0; f < clip.frame_count; ++f) {
    Eigen::Vector3d low = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
    Eigen::Vector3d high = -low;
    int seen = 0;
    for (int m = 0; m < markers.count(); ++m) {
      if (!clip.marker_valid(m)[f]) continue;
      const Eigen::Vector3d p(clip.marker_channel(m, 0)[f], clip.marker_channel(m, 1)[f],
                              clip.marker_channel(m, 2)[f]);
      low = low.cwiseMin(p);
      high = high.cwiseMax(p);
      ++seen;
    }
    if (seen >= 2) extents.push_back((high - low).maxCoeff());
  }
  if (extents.empty()) return 0.0;
  const auto middle = extents.begin() + static_cast<std::ptrdiff_t>(extents.size() / 2);
  std::nth_element(extents.begin(), middle, extents.end());
  return *middle;
}

}  // namespace keyfit
