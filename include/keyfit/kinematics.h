// Forward kinematics: where the joints of a skeleton are in the world at one frame.
//
// BVH convention, as Blender's importer reads it (io_anim_bvh sets the pose location to the
// channels minus the offset) and MotionBuilder writes it: a joint's local transform is
// translate(t) * rotate(its rotation channels), where t is its offset with each axis that has
// a position channel replaced by that channel's value, with the rotation
// R = R_first * R_second * R_third in the order the channels are listed, and
// world = parent_world * local. Angles are in degrees, positions in the clip's length units.
#pragma once

#include <Eigen/Core>
#include <array>
#include <span>
#include <vector>

#include "keyfit/clip.h"

namespace keyfit {

// degrees_by_axis is indexed by axis (0 = x, 1 = y, 2 = z), not by position in `order`.
Eigen::Matrix3d euler_to_matrix(const RotationOrder& order,
                                const std::array<double, 3>& degrees_by_axis);

// The inverse of euler_to_matrix for a proper rotation: angles by axis, in degrees, with the
// middle axis of `order` in [-90, 90] and the other two in (-180, 180]. At gimbal lock (middle
// angle +-90) the last axis of `order` gets 0.
std::array<double, 3> matrix_to_euler(const RotationOrder& order, const Eigen::Matrix3d& rotation);

// The angles of `rotation` (as matrix_to_euler) nearest `previous`, for curves that stay
// continuous from frame to frame: of the two equivalent solutions (a, b, c) and
// (a + 180, 180 - b, c + 180), the one nearest once whole turns are taken off; at gimbal lock
// the last angle keeps its previous value. Null `previous`: matrix_to_euler's.
std::array<double, 3> nearest_euler(const RotationOrder& order, const Eigen::Matrix3d& rotation,
                                    const std::array<double, 3>* previous);

struct JointTransform {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  // joint frame to world
  Eigen::Vector3d position = Eigen::Vector3d::Zero();      // world position, length units
};

// One frame's channel values, indexed by clip channel index: frame_values[c] is channel c.
// This form lets callers run FK on values that are not stored in a Clip (fitted curves).
// frame_values.size() must be at least skeleton.channel_count(). `world` is resized to one
// entry per joint, end sites included, in skeleton order.
void joint_transforms(const Skeleton& skeleton, std::span<const double> frame_values,
                      std::vector<JointTransform>& world);
void joint_positions(const Skeleton& skeleton, std::span<const double> frame_values,
                     std::vector<Eigen::Vector3d>& world);

// Copies the samples of one frame (0 <= frame < clip.frame_count) into values, one per channel.
void gather_frame(const Clip& clip, int frame, std::vector<double>& values);

// The same, reading the frame from the clip.
void joint_positions(const Clip& clip, int frame, std::vector<Eigen::Vector3d>& world);

// The body's size, for thresholds that must serve every unit and scale: the largest extent of
// the rest pose (every joint at its offsets, no rotation, end sites included) along any of the
// three axes, in length units (about the height or the arm span of a T-pose: 175 for the
// built-in sample, in cm). Joints above the one where the body branches (a reference root at
// the origin with the hips as its only child) are left out: they are not the body. 0 for a
// skeleton without joints or whose joints all coincide.
double body_size(const Skeleton& skeleton);

// The same for markers: the median over frames (with at least two markers seen) of the seen
// markers' largest extent along any axis, so that walking across the room does not count.
// 0 without such a frame.
double marker_cloud_size(const Clip& clip);

}  // namespace keyfit
