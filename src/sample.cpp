#include "keyfit/sample.h"

#include <fmt/format.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "keyfit/kinematics.h"
#include "keyfit/noise.h"

namespace keyfit {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kDegreesPerRadian = 180.0 / kPi;
constexpr long long kMaxFrames = 1'000'000;

// ---- The skeleton --------------------------------------------------------------------------

struct Limbs {
  int shoulder, arm, forearm, hand;
  int up_leg, leg, foot, toe;
};

struct Rig {
  Skeleton skeleton;
  int hips = 0, spine = 0, spine1 = 0, neck = 0, head = 0;
  std::array<Limbs, 2> sides{};  // [0] left (+X), [1] right
};

int add_joint(Skeleton& skeleton, std::string name, int parent, std::array<double, 3> offset) {
  Joint joint;
  joint.name = std::move(name);
  joint.parent = parent;
  joint.offset = offset;
  if (parent < 0) {
    joint.channels = {ChannelType::x_position, ChannelType::y_position, ChannelType::z_position,
                      ChannelType::z_rotation, ChannelType::x_rotation, ChannelType::y_rotation};
  } else {
    joint.channels = {ChannelType::z_rotation, ChannelType::x_rotation, ChannelType::y_rotation};
  }
  skeleton.joints.push_back(std::move(joint));
  return static_cast<int>(skeleton.joints.size()) - 1;
}

void add_end_site(Skeleton& skeleton, int parent, std::array<double, 3> offset) {
  Joint joint;
  joint.name = skeleton.joints[static_cast<std::size_t>(parent)].name + "_End";
  joint.parent = parent;
  joint.offset = offset;
  joint.end_site = true;
  skeleton.joints.push_back(std::move(joint));
}

// Proportions of a 175 cm adult. In the rest pose the legs hang straight (toe joints 2 cm above
// the floor when Hips.Yposition is 101) and the arms are held out sideways (T-pose).
Rig make_rig() {
  Rig rig;
  Skeleton& s = rig.skeleton;
  rig.hips = add_joint(s, "Hips", -1, {0, 0, 0});
  for (int side = 0; side < 2; ++side) {
    const double x = side == 0 ? 1.0 : -1.0;
    const std::string prefix = side == 0 ? "Left" : "Right";
    Limbs& limbs = rig.sides[static_cast<std::size_t>(side)];
    limbs.up_leg = add_joint(s, prefix + "UpLeg", rig.hips, {9 * x, -6, 0});
    limbs.leg = add_joint(s, prefix + "Leg", limbs.up_leg, {0, -44, 0});
    limbs.foot = add_joint(s, prefix + "Foot", limbs.leg, {0, -43, 0});
    limbs.toe = add_joint(s, prefix + "ToeBase", limbs.foot, {0, -6, 13});
    add_end_site(s, limbs.toe, {0, 0, 6});
  }
  rig.spine = add_joint(s, "Spine", rig.hips, {0, 9, 0});
  rig.spine1 = add_joint(s, "Spine1", rig.spine, {0, 13, 0});
  rig.neck = add_joint(s, "Neck", rig.spine1, {0, 23, 0});
  rig.head = add_joint(s, "Head", rig.neck, {0, 10, 1});
  add_end_site(s, rig.head, {0, 18, 0});
  for (int side = 0; side < 2; ++side) {
    const double x = side == 0 ? 1.0 : -1.0;
    const std::string prefix = side == 0 ? "Left" : "Right";
    Limbs& limbs = rig.sides[static_cast<std::size_t>(side)];
    limbs.shoulder = add_joint(s, prefix + "Shoulder", rig.spine1, {3 * x, 20, 0});
    limbs.arm = add_joint(s, prefix + "Arm", limbs.shoulder, {15 * x, 0, 0});
    limbs.forearm = add_joint(s, prefix + "ForeArm", limbs.arm, {29 * x, 0, 0});
    limbs.hand = add_joint(s, prefix + "Hand", limbs.forearm, {25 * x, 0, 0});
    add_end_site(s, limbs.hand, {18 * x, 0, 0});
  }
  finalize_skeleton(s);
  return rig;
}

// ---- Smooth building blocks ----------------------------------------------------------------

// Quintic smoothstep: 0 below 0, 1 above 1, first and second derivatives 0 at both ends (C2).
double smoother(double x) {
  x = std::clamp(x, 0.0, 1.0);
  return x * x * x * (x * (6 * x - 15) + 10);
}
double smoother_slope(double x) {
  if (x <= 0.0 || x >= 1.0) return 0.0;
  return 30 * x * x * (1 - x) * (1 - x);
}
// Integral of smoother from 0 to x, for x in [0, 1].
double smoother_area(double x) {
  x = std::clamp(x, 0.0, 1.0);
  return x * x * x * x * (x * (x - 3) + 2.5);
}

double wave(double phase, double center) {
  return std::cos(2 * kPi * (phase - center));
}

Eigen::Matrix3d axis_angle(int axis, double degrees) {
  return Eigen::AngleAxisd(degrees / kDegreesPerRadian, Eigen::Vector3d::Unit(axis))
      .toRotationMatrix();
}

// A minimum that is smooth: never above the true minimum and within k*log(n) of it.
double soft_min(std::initializer_list<double> values, double k) {
  const double lowest = std::min(values);
  double sum = 0.0;
  for (double v : values) sum += std::exp(-(v - lowest) / k);
  return lowest - k * std::log(sum);
}

// ---- The timeline --------------------------------------------------------------------------

constexpr double kWalkSpeed = 130.0;          // cm/s at full walk
constexpr double kCyclesPerSecond = 1 / 1.1;  // gait cycles per second at full walk
constexpr double kTurnDegrees = 90.0;         // to the left, half way through
constexpr double kGravity = 981.0;            // cm/s^2, for the lean into the turn

// When things happen. For the default 10 s: still until 1 s, speed up until 2.5 s, full walk
// with the turn around 4.5 s, slow down until the body stops at 8 s, the feet close up until
// 9 s, still to the end.
struct Timeline {
  double start = 0;      // end of the first still span: the gait starts
  double ramp = 0;       // length of the speed-up and of the slow-down
  double body_stop = 0;  // the root stops moving; the feet finish their last steps after it
  double turn_start = 0;
  double turn_length = 0;

  explicit Timeline(double duration) {
    const double still = std::min(1.0, 0.1 * duration);
    ramp = std::min(1.5, 0.15 * duration);
    start = still;
    body_stop = duration - 2 * still;
    turn_length = std::min(2.0, 0.2 * duration);
    turn_start = 0.5 * (start + body_stop - turn_length);
  }

  // Share of full walking speed, 0 to 1, C2.
  double speed(double t) const {
    return smoother((t - start) / ramp) - smoother((t - (body_stop - ramp)) / ramp);
  }
  double heading_degrees(double t) const {
    return kTurnDegrees * smoother((t - turn_start) / turn_length);
  }
  double turn_rate_degrees(double t) const {
    return kTurnDegrees * smoother_slope((t - turn_start) / turn_length) / turn_length;
  }
  // Gait cycles since the walk began, 0 before. The cadence reaches its full value quickly
  // and keeps it, so steps start short and grow with the speed; after the body stops the steps
  // have zero length and the feet stay put.
  double gait_phase(double t) const {
    const double rise = std::min(0.3, ramp);
    const double x = (t - start) / rise;
    return kCyclesPerSecond * (rise * smoother_area(x) + std::max(0.0, t - start - rise));
  }
};

// ---- The feet ------------------------------------------------------------------------------

// Leg geometry, in cm, matching make_rig.
constexpr double kThigh = 44.0;
constexpr double kShin = 43.0;
constexpr double kAnkleHeight = 8.0;  // ankle above the floor, foot flat
// What the foot rolls over, in the foot frame (ankle at the origin): the back of the heel's
// sole, and the toe joint, whose sole stays flat on the floor while the heel rises.
const Eigen::Vector3d kHeel(0, -8, -5);
const Eigen::Vector3d kToeJoint(0, -6, 13);

constexpr double kStride = kWalkSpeed / kCyclesPerSecond;  // cm between prints of one foot
constexpr double kToeOff = 0.6;  // share of the gait cycle a foot spends on the floor
// When, after heel strike, the hips pass over the ankle (in gait cycles). Chosen so that the
// leading leg at heel strike and the trailing leg at toe off limit the hips about equally.
constexpr double kOverAnkle = 0.22;
constexpr double kHipDrop = 6.0;  // hip joints below the root, cm, matching make_rig

// Where a foot stands during one stance.
struct Footprint {
  Eigen::Vector3d ground;  // the point under the ankle when the foot is flat
  double yaw = 0;          // degrees, about +Y
};

// The ground path of the root (x, z at y = 0) from the speed and heading, tabulated finely
// and read back with cubic Hermite interpolation, so footprints can be placed at any time.
class GroundPath {
 public:
  GroundPath(const Timeline& timeline, double duration)
      : timeline_(timeline), end_(duration), step_(std::max(1e-3, duration / 200'000)) {
    // Simpson's rule, step by step from the origin; at most 200,000 steps for long clips.
    const auto count = static_cast<std::size_t>(std::ceil(duration / step_)) + 1;
    points_.resize(count, Eigen::Vector3d::Zero());
    for (std::size_t i = 1; i < count; ++i) {
      const double t = static_cast<double>(i - 1) * step_;
      points_[i] =
          points_[i - 1] +
          step_ / 6.0 * (velocity(t) + 4.0 * velocity(t + 0.5 * step_) + velocity(t + step_));
    }
  }

  Eigen::Vector3d velocity(double t) const {
    const double speed = kWalkSpeed * timeline_.speed(t);
    const double h = timeline_.heading_degrees(t) / kDegreesPerRadian;
    return {speed * std::sin(h), 0.0, speed * std::cos(h)};
  }

  Eigen::Vector3d at(double t) const {
    t = std::clamp(t, 0.0, static_cast<double>(points_.size() - 1) * step_);
    const auto i = std::min(static_cast<std::size_t>(t / step_), points_.size() - 2);
    const double t0 = static_cast<double>(i) * step_;
    const double u = (t - t0) / step_;
    const double h10 = u * (1 - u) * (1 - u);
    const double h01 = u * u * (3 - 2 * u);
    const double h11 = u * u * (u - 1);
    // Written so that a path standing still gives exactly the same point at every time.
    return points_[i] + h01 * (points_[i + 1] - points_[i]) + h10 * step_ * velocity(t0) +
           h11 * step_ * velocity(t0 + step_);
  }

  double end() const { return end_; }

 private:
  Timeline timeline_;
  double end_;
  double step_;  // s
  std::vector<Eigen::Vector3d> points_;
};

// The time at which the gait phase reaches `phase`, clamped to the clip.
double time_of_phase(const Timeline& timeline, double phase, double duration) {
  double lo = 0.0;
  double hi = duration;
  if (phase <= timeline.gait_phase(lo)) return lo;
  if (phase >= timeline.gait_phase(hi)) return hi;
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (lo + hi);
    (timeline.gait_phase(mid) < phase ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

// Print k of a foot (side 0 left, 1 right): where the root's path is when the hips pass over
// the ankle, a little to the side. Feet are wider apart standing than walking.
Footprint footprint(const Timeline& timeline, const GroundPath& path, int side, double k) {
  const double leg_offset = side == 0 ? 0.0 : 0.5;
  const double t = time_of_phase(timeline, k - leg_offset + kOverAnkle, path.end());
  const double g = timeline.speed(t);
  const double s = side == 0 ? 1.0 : -1.0;
  const double heading = timeline.heading_degrees(t);
  const double h = heading / kDegreesPerRadian;
  const double lateral = s * (10.0 - 5.0 * g);
  Footprint print;
  print.ground = path.at(t) + lateral * Eigen::Vector3d(std::cos(h), 0, -std::sin(h));
  print.yaw = heading + s * 6.0;  // toes turned out a little
  return print;
}

struct FootPose {
  Eigen::Vector3d ankle;     // world position of the ankle joint
  Eigen::Matrix3d rotation;  // world rotation of the foot
  double toe_degrees = 0;    // toe joint bend, + toes down
};

// One foot at its gait phase p (0 = heel strike): planted on print k from heel strike to toe
// off, rolling over the heel at first and over the toe joint at the end, then swinging to
// print k + 1. The pitch scales with g, the share of a full stride, and the lift with the
// length of the step, so a standing foot (g = 0, steps of zero length) does not move at all.
FootPose foot_pose(const Timeline& timeline, const GroundPath& path, int side, double p, double g) {
  const double k = std::floor(p);
  const double q = p - k;
  const Footprint current = footprint(timeline, path, side, k);
  const Footprint next = footprint(timeline, path, side, k + 1);
  const double leaving = (next.ground - current.ground).norm() / kStride;

  // Pitch of the foot, + toes down: toes up at heel strike, flat from 10% to 30% of the cycle,
  // heel rise to 65 degrees just after toe off, then back to toes up for the next strike.
  constexpr double kStrikePitch = -12.0;
  constexpr double kLiftPitch = 65.0;
  double pitch = 0.0;
  if (q < 0.1) {
    pitch = g * kStrikePitch * (1 - smoother(q / 0.1));
  } else if (q >= 0.3 && q < 0.64) {
    pitch = g * kLiftPitch * smoother((q - 0.3) / 0.34);
  } else if (q >= 0.64) {
    pitch = g * (kLiftPitch + (kStrikePitch - kLiftPitch) * smoother((q - 0.64) / 0.36));
  }

  // What the foot turns about: the heel while the toes are up, the toe joint while they are
  // down. In stance both give the same ankle position when the foot is flat, and the pitch is
  // flat with zero slope there, so the switch is smooth; in the swing the pivot slides from the
  // toe joint (toe off) to the heel (heel strike).
  Eigen::Vector3d pivot = pitch < 0 ? kHeel : kToeJoint;
  // The ground under the ankle: fixed in stance, carried to the next print in the swing, with
  // a lift that peaks early in the swing, while the knee is most bent.
  Eigen::Vector3d ground = current.ground;
  double yaw = current.yaw;
  if (q > kToeOff) {
    const double x = (q - kToeOff) / (1 - kToeOff);
    const double carry = smoother(x);
    pivot = kToeJoint + carry * (kHeel - kToeJoint);
    ground += carry * (next.ground - current.ground);
    yaw += carry * (next.yaw - current.yaw);
    // With the stride while walking and with the step for the closing steps after the stop.
    constexpr double kLift = 10.0;                               // cm at full stride
    const double lift = 119.2 * x * x * x * std::pow(1 - x, 4);  // C2 at both ends, peak 1
    ground.y() += std::sqrt(0.5 * (g * g + leaving * leaving)) * kLift * lift;
  }

  FootPose pose;
  const Eigen::Matrix3d heading = axis_angle(1, yaw);
  pose.rotation = heading * axis_angle(0, pitch);
  const Eigen::Vector3d flat_ankle(0, kAnkleHeight, 0);
  // Grouped so that a flat foot's ankle does not depend on the pivot, not even in the last bit.
  pose.ankle = ground + heading * flat_ankle + (heading - pose.rotation) * pivot;
  // The toes stay flat on the floor while the heel rises, then straighten during the swing
  // (the window is 0 wherever the pitch is negative).
  const double flat_toes = smoother((q - 0.25) / 0.1) * (1 - smoother((q - 0.68) / 0.16));
  pose.toe_degrees = -pitch * flat_toes;
  return pose;
}

// ---- The pose ------------------------------------------------------------------------------

struct Values {
  std::vector<double>& v;
  const Skeleton& skeleton;
  // Sets a joint's channels of one kind from values by axis (x, y, z), whatever the file order.
  void set(int joint, ChannelKind kind, const std::array<double, 3>& by_axis) const {
    const Joint& j = skeleton.joints[static_cast<std::size_t>(joint)];
    for (std::size_t n = 0; n < j.channels.size(); ++n) {
      if (kind_of(j.channels[n]) == kind) {
        v[static_cast<std::size_t>(j.channel_offset) + n] =
            by_axis[static_cast<std::size_t>(axis_of(j.channels[n]))];
      }
    }
  }
  void rotate(int joint, double x, double y, double z) const {
    set(joint, ChannelKind::rotation, {x, y, z});
  }
  void rotate(int joint, const Eigen::Matrix3d& rotation) const {
    const Joint& j = skeleton.joints[static_cast<std::size_t>(joint)];
    set(joint, ChannelKind::rotation, matrix_to_euler(j.rotation_order, rotation));
  }
};

// Hip and knee rotations that put the ankle at `ankle` (pelvis frame, from the hip joint),
// with the knee bending forward and the thigh twisted by twist_degrees.
struct LegAngles {
  Eigen::Matrix3d hip;
  double knee_degrees = 0;
};

LegAngles solve_leg(const Eigen::Vector3d& ankle, double twist_degrees) {
  const double reach = std::min(ankle.norm(), (kThigh + kShin) * 0.99999);
  const double cos_knee = std::clamp(
      (reach * reach - kThigh * kThigh - kShin * kShin) / (2 * kThigh * kShin), -1.0, 1.0);
  const double knee = std::acos(cos_knee);  // radians, + bends the shin backwards
  // The ankle before the hip turns: straight down the thigh, then the bent shin.
  const Eigen::Vector3d bent(0, -kThigh - kShin * std::cos(knee), -kShin * std::sin(knee));
  const Eigen::Vector3d twisted = axis_angle(1, twist_degrees) * bent;
  // Hip = Rz(z) Rx(x) Ry(twist): Rx keeps the x component, so z is set by matching it.
  const double side = std::hypot(ankle.x(), ankle.y());
  const double alpha = std::atan2(ankle.y(), ankle.x());
  const double z = alpha + std::acos(std::clamp(twisted.x() / side, -1.0, 1.0));
  const Eigen::Vector3d unrolled = axis_angle(2, -z * kDegreesPerRadian) * ankle;
  const double x = std::atan2(unrolled.z(), unrolled.y()) - std::atan2(twisted.z(), twisted.y());
  LegAngles angles;
  angles.hip = axis_angle(2, z * kDegreesPerRadian) * axis_angle(0, x * kDegreesPerRadian) *
               axis_angle(1, twist_degrees);
  angles.knee_degrees = knee * kDegreesPerRadian;
  return angles;
}

// Hip to ankle with the knee bent by kMinKnee: the legs never straighten fully, because near
// full extension the knee angle changes too fast with the distance to move smoothly.
constexpr double kMinKnee = 5.0;  // degrees
const double kLegReach = std::sqrt(kThigh * kThigh + kShin * kShin +
                                   2 * kThigh * kShin * std::cos(kMinKnee / kDegreesPerRadian));
// Softness of the minimum that sets the hip height, cm: small when standing, so the knees stay
// nearly straight, larger when walking, so the hips ride smoothly from one leg to the other.
constexpr double kStandingSoftness = 0.3;
constexpr double kWalkingSoftness = 1.5;

class Walker {
 public:
  Walker(const Rig& rig, double duration)
      : rig_(rig), timeline_(duration), path_(timeline_, duration) {}

  // Every channel at time t. Each walking term of the upper body is scaled by `g`, the share
  // of a full stride, so that at g = 0 the pose is exactly the standing pose; the legs reach
  // for the feet.
  void pose(double t, std::vector<double>& values) const {
    const Values out{values, rig_.skeleton};
    const double g = timeline_.speed(t);  // share of a full stride: the cadence is constant
    const double phase = timeline_.gait_phase(t);  // 0 = left heel strike
    const double heading = timeline_.heading_degrees(t);
    const double turn_rate = timeline_.turn_rate_degrees(t);

    // Pelvis: rotation towards the leading leg, drop of the swing side, a little anterior
    // tilt twice a cycle, sway over the stance foot.
    const double pelvis_yaw = -5 * g * wave(phase, 0);
    const double pelvis_roll = 4 * g * wave(phase, 0.2);
    const double pelvis_pitch = g * (3 + 1.5 * wave(2 * phase, 0.15));
    // Lean into the turn, about half of what balance would ask for.
    const double lean = -0.5 *
                        std::atan(kWalkSpeed * g * turn_rate / kDegreesPerRadian / kGravity) *
                        kDegreesPerRadian;
    const Eigen::Matrix3d root = axis_angle(1, heading + pelvis_yaw) * axis_angle(0, pelvis_pitch) *
                                 axis_angle(2, pelvis_roll + lean);
    out.rotate(rig_.hips, root);
    const double h = heading / kDegreesPerRadian;
    const double sway = 2.0 * g * std::sin(2 * kPi * phase);
    Eigen::Vector3d hips = path_.at(t) + sway * Eigen::Vector3d(std::cos(h), 0, -std::sin(h));

    // The feet, and the highest the hips can be with both ankles in reach: that makes the
    // vertical bob of walking. A soft minimum keeps it smooth.
    std::array<FootPose, 2> feet;
    std::array<Eigen::Vector3d, 2> hip_offset;
    std::array<double, 3> highest{};
    for (int side = 0; side < 2; ++side) {
      const auto i = static_cast<std::size_t>(side);
      const Limbs& limb = rig_.sides[i];
      feet[i] = foot_pose(timeline_, path_, side, phase + (side == 0 ? 0.0 : 0.5), g);
      const auto& offset = rig_.skeleton.joints[static_cast<std::size_t>(limb.up_leg)].offset;
      hip_offset[i] = root * Eigen::Vector3d(offset[0], offset[1], offset[2]);
      const Eigen::Vector3d to_ankle = feet[i].ankle - (hips + hip_offset[i]);
      const double across = std::hypot(to_ankle.x(), to_ankle.z());
      highest[i] = feet[i].ankle.y() +
                   std::sqrt(std::max(kLegReach * kLegReach - across * across, 1.0)) -
                   hip_offset[i].y();
    }
    // Knees a little bent when standing, more when walking.
    highest[2] = kAnkleHeight + kLegReach + kHipDrop - 3.0 * g;
    hips.y() = soft_min({highest[0], highest[1], highest[2]},
                        kStandingSoftness + (kWalkingSoftness - kStandingSoftness) * g);
    out.set(rig_.hips, ChannelKind::translation, {hips.x(), hips.y(), hips.z()});

    // Spine: leans forward a little when walking, counter-rotates the pelvis so the chest turns
    // the other way, and bends against the pelvis roll.
    const double spine_pitch = g * (1.5 - 0.4 * wave(2 * phase, 0.15));
    const double spine_yaw = 4 * g * wave(phase, 0.02);
    const double spine_roll = -0.4 * pelvis_roll;
    out.rotate(rig_.spine, 1 + spine_pitch, spine_yaw, spine_roll);
    out.rotate(rig_.spine1, -1 + spine_pitch, spine_yaw, spine_roll);

    // Neck and head: undo most of the chest's sway so the gaze stays level, and look into the
    // turn before the body gets there.
    const double chest_pitch = pelvis_pitch + 2 * spine_pitch;
    const double chest_yaw = pelvis_yaw + 2 * spine_yaw;
    const double chest_roll = pelvis_roll + lean + 2 * spine_roll;
    const double look_ahead = timeline_.heading_degrees(t + 0.4) - heading;
    for (int joint : {rig_.neck, rig_.head}) {
      const double rest_pitch = joint == rig_.neck ? 4.0 : -4.0;
      out.rotate(joint, rest_pitch - 0.45 * chest_pitch, -0.45 * chest_yaw + 0.3 * look_ahead,
                 -0.45 * chest_roll);
    }

    for (int side = 0; side < 2; ++side) {
      const auto i = static_cast<std::size_t>(side);
      const Limbs& limb = rig_.sides[i];
      const double s = side == 0 ? 1.0 : -1.0;           // mirrors angles about the YZ plane
      const double p = phase + (side == 0 ? 0.0 : 0.5);  // this leg's gait phase

      // Arms hang down from the T-pose (Z), swing against the leg of the same side (Y, the
      // swing axis once the arm hangs), and the elbow bends more as the arm comes forward.
      const double arm_swing = -16 * wave(p, 0.98);  // + is forward
      const double arm_forward = g * (-3 + arm_swing);
      const double elbow = 10 + g * (10 + 0.5 * arm_swing);
      out.rotate(limb.shoulder, 0, s * 0.15 * arm_forward, s * g * wave(2 * phase, 0.1));
      out.rotate(limb.arm, 0, -s * arm_forward, -s * (86 - 4 * g));
      out.rotate(limb.forearm, 0, -s * elbow, 0);
      out.rotate(limb.hand, 0, -s * (5 + 4 * g * wave(p, 0.05)), 0);

      // Legs: reach for the foot, the knee pointing the way the foot points.
      const FootPose& foot = feet[i];
      const Eigen::Vector3d to_ankle = root.transpose() * (foot.ankle - (hips + hip_offset[i]));
      const Eigen::Vector3d foot_forward = root.transpose() * foot.rotation.col(2);
      const double twist = std::atan2(foot_forward.x(), foot_forward.z()) * kDegreesPerRadian;
      const LegAngles leg = solve_leg(to_ankle, twist);
      out.rotate(limb.up_leg, leg.hip);
      out.rotate(limb.leg, leg.knee_degrees, 0, 0);
      const Eigen::Matrix3d shin = root * leg.hip * axis_angle(0, leg.knee_degrees);
      out.rotate(limb.foot, shin.transpose() * foot.rotation);
      out.rotate(limb.toe, foot.toe_degrees, 0, 0);
    }
  }

  // How far the ankle ([0]) and the toe joint ([1]) of one foot are at time t from where the
  // foot's current or next print holds them while the foot is flat: 0 exactly while the
  // generator plants them.
  std::array<double, 2> off_print(double t, int side) const {
    const double p = timeline_.gait_phase(t) + (side == 0 ? 0.0 : 0.5);
    const FootPose pose = foot_pose(timeline_, path_, side, p, timeline_.speed(t));
    const Eigen::Vector3d toe = pose.ankle + pose.rotation * kToeJoint;
    std::array<double, 2> off = {std::numeric_limits<double>::infinity(),
                                 std::numeric_limits<double>::infinity()};
    for (const double k : {std::floor(p), std::floor(p) + 1}) {
      const Footprint print = footprint(timeline_, path_, side, k);
      const Eigen::Matrix3d heading = axis_angle(1, print.yaw);
      const Eigen::Vector3d ankle = print.ground + heading * Eigen::Vector3d(0, kAnkleHeight, 0);
      off[0] = std::min(off[0], (pose.ankle - ankle).norm());
      off[1] = std::min(off[1], (toe - (ankle + heading * kToeJoint)).norm());
    }
    return off;
  }

 private:
  const Rig& rig_;
  Timeline timeline_;
  GroundPath path_;
};

// ---- Jitter --------------------------------------------------------------------------------

bool finite_positive(double x) {
  return std::isfinite(x) && x > 0.0;
}

}  // namespace

Status validate_sample_options(const SampleOptions& options) {
  if (!finite_positive(options.duration_seconds)) {
    return Error{fmt::format("sample duration_seconds must be a positive number, got {}",
                             options.duration_seconds)};
  }
  if (!finite_positive(options.frames_per_second)) {
    return Error{fmt::format("sample frames_per_second must be a positive number, got {}",
                             options.frames_per_second)};
  }
  const double frames = std::round(options.duration_seconds * options.frames_per_second);
  if (frames < 1.0 || frames > static_cast<double>(kMaxFrames)) {
    return Error{fmt::format("a sample of {} s at {} fps has {} frames; expected 1 to {}",
                             options.duration_seconds, options.frames_per_second, frames,
                             kMaxFrames)};
  }
  if (!std::isfinite(options.jitter_degrees) || options.jitter_degrees < 0.0) {
    return Error{
        fmt::format("sample jitter_degrees must be 0 or more, got {}", options.jitter_degrees)};
  }
  if (!std::isfinite(options.jitter_units) || options.jitter_units < 0.0) {
    return Error{
        fmt::format("sample jitter_units must be 0 or more, got {}", options.jitter_units)};
  }
  return {};
}

Skeleton make_sample_skeleton() {
  return make_rig().skeleton;
}

Clip make_sample_clip(const SampleOptions& requested) {
  assert(validate_sample_options(requested).ok());
  // Release builds: bring bad values into range rather than fail (see the header).
  SampleOptions options = requested;
  const auto sane = [](double x, double fallback) { return std::isfinite(x) ? x : fallback; };
  options.frames_per_second = std::clamp(sane(options.frames_per_second, 120.0), 1e-3, 1e6);
  options.duration_seconds =
      std::clamp(sane(options.duration_seconds, 10.0), 1.0 / options.frames_per_second,
                 static_cast<double>(kMaxFrames) / options.frames_per_second);
  options.jitter_degrees = std::max(0.0, sane(options.jitter_degrees, 0.0));
  options.jitter_units = std::max(0.0, sane(options.jitter_units, 0.0));

  const Rig rig = make_rig();
  Clip clip;
  clip.skeleton = rig.skeleton;
  clip.frame_time = 1.0 / options.frames_per_second;
  clip.length_unit = LengthUnit::centimetre;  // declared: a BVH file cannot say it
  clip.frame_count = static_cast<int>(std::clamp(
      std::llround(options.duration_seconds * options.frames_per_second), 1LL, kMaxFrames));
  const int channels = clip.channel_count();
  const auto frames = static_cast<std::size_t>(clip.frame_count);
  clip.samples.assign(static_cast<std::size_t>(channels) * frames, 0.0);

  const Walker walker(rig, clip.frame_count * clip.frame_time);
  std::vector<double> values(static_cast<std::size_t>(channels), 0.0);
  for (std::size_t f = 0; f < frames; ++f) {
    walker.pose(static_cast<double>(f) * clip.frame_time, values);
    for (std::size_t c = 0; c < values.size(); ++c) clip.samples[c * frames + f] = values[c];
  }

  add_jitter(clip, options.jitter_degrees, options.jitter_units, options.seed);
  return clip;
}

std::vector<ContactSpan> sample_contacts(const SampleOptions& options, double within) {
  assert(validate_sample_options(options).ok());
  const Rig rig = make_rig();
  const double frame_time = 1.0 / options.frames_per_second;
  const auto frames = static_cast<int>(std::clamp(
      std::llround(options.duration_seconds * options.frames_per_second), 1LL, kMaxFrames));
  const Walker walker(rig, frames * frame_time);
  std::vector<ContactSpan> spans;
  for (int side = 0; side < 2; ++side) {
    const Limbs& limb = rig.sides[static_cast<std::size_t>(side)];
    const std::array<int, 2> joints = {limb.foot, limb.toe};
    std::array<int, 2> first = {-1, -1};
    for (int f = 0; f <= frames; ++f) {
      const std::array<double, 2> off =
          f < frames ? walker.off_print(f * frame_time, side) : std::array<double, 2>{1e300, 1e300};
      for (std::size_t i = 0; i < 2; ++i) {
        const bool planted = off[i] <= within;
        if (planted && first[i] < 0) first[i] = f;
        if (!planted && first[i] >= 0) {
          spans.push_back({joints[i], first[i], f - 1});
          first[i] = -1;
        }
      }
    }
  }
  std::sort(spans.begin(), spans.end(), [](const ContactSpan& a, const ContactSpan& b) {
    return a.joint != b.joint ? a.joint < b.joint : a.first < b.first;
  });
  return spans;
}

}  // namespace keyfit
