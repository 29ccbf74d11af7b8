// Contact joints by name, the up axis, contact detection and foot skating (contacts.h,
// docs/contacts.md).
#include "keyfit/contacts.h"

#include <fmt/format.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>

#include "keyfit/kinematics.h"
#include "name_pattern.h"

namespace keyfit {
namespace {

// Positions are averaged over about this long either side of a frame before speeds and heights
// are taken (5 frames at 120 fps, 1 at 30 fps): a 0.25 degree jitter on every joint of the
// leg moves the foot by about 8 mm a frame, 70 cm/s in raw central differences, far above the
// speed threshold; averaged over 11 frames and differenced across them it is about 4 cm/s.
constexpr double kSmoothingSeconds = 0.04;
// The lowest height of a joint over the clip is this quantile of its heights, so that a few
// frames of noise or a stumble below the floor do not lift the whole band.
constexpr double kLowestQuantile = 0.02;

bool any_match(const std::vector<std::string>& patterns, const std::string& name) {
  return std::any_of(patterns.begin(), patterns.end(),
                     [&](const std::string& p) { return name_matches(p, name); });
}

// The default joints: every joint (not end site) a default pattern names, and the end site
// under a foot that has no matched joint above or below it (a skeleton whose feet end at the
// ankle, such as "LeftAnkle" with "LeftAnkle_End").
std::vector<int> default_joints(const Skeleton& skeleton) {
  const std::vector<std::string>& patterns = contact_joint_patterns();
  const std::size_t n = skeleton.joints.size();
  std::vector<char> matched(n, 0);
  std::vector<char> matched_above(n, 0);  // a matched joint is a proper ancestor
  std::vector<char> matched_below(n, 0);  // a matched joint (not end site) is a descendant
  for (std::size_t j = 0; j < n; ++j) {
    const Joint& joint = skeleton.joints[j];
    matched[j] = !joint.end_site && any_match(patterns, joint.name);
    if (joint.parent >= 0) {
      const auto p = static_cast<std::size_t>(joint.parent);
      matched_above[j] = matched_above[p] || matched[p];
    }
  }
  for (std::size_t j = n; j-- > 0;) {  // children come after their parents
    const int parent = skeleton.joints[j].parent;
    if (parent >= 0 && (matched[j] || matched_below[j])) {
      matched_below[static_cast<std::size_t>(parent)] = 1;
    }
  }
  std::vector<int> joints;
  for (std::size_t j = 0; j < n; ++j) {
    const Joint& joint = skeleton.joints[j];
    bool take = matched[j];
    if (joint.end_site && joint.parent >= 0) {
      const auto p = static_cast<std::size_t>(joint.parent);
      take = matched[p] && !matched_above[p] && !matched_below[p];
    }
    if (take) joints.push_back(static_cast<int>(j));
  }
  return joints;
}

// The rest pose's world positions (offsets only), as body_size takes them.
std::vector<Eigen::Vector3d> rest_positions(const Skeleton& skeleton) {
  std::vector<Eigen::Vector3d> rest(skeleton.joints.size());
  for (std::size_t j = 0; j < rest.size(); ++j) {
    const Joint& joint = skeleton.joints[j];
    const Eigen::Vector3d offset(joint.offset[0], joint.offset[1], joint.offset[2]);
    rest[j] = joint.parent < 0 ? offset : rest[static_cast<std::size_t>(joint.parent)] + offset;
  }
  return rest;
}

std::size_t root_of(const Skeleton& skeleton, int joint) {
  while (skeleton.joints[static_cast<std::size_t>(joint)].parent >= 0) {
    joint = skeleton.joints[static_cast<std::size_t>(joint)].parent;
  }
  return static_cast<std::size_t>(joint);
}

// +1 when the contact joints lie on the negative side of the root along `up` in the rest pose
// (heights grow along +up), -1 otherwise.
double up_sign(const Skeleton& skeleton, const std::vector<int>& joints, int up) {
  const std::vector<Eigen::Vector3d> rest = rest_positions(skeleton);
  double sum = 0;
  for (int j : joints) {
    sum += rest[static_cast<std::size_t>(j)][up] - rest[root_of(skeleton, j)][up];
  }
  return sum > 0 ? -1.0 : 1.0;
}

// A centred moving average of `values` over 2 * half + 1 frames, shorter at the ends; linear
// time by prefix sums.
std::vector<Eigen::Vector3d> smoothed(const std::vector<Eigen::Vector3d>& values, int half) {
  const int n = static_cast<int>(values.size());
  std::vector<Eigen::Vector3d> sums(values.size() + 1, Eigen::Vector3d::Zero());
  for (int f = 0; f < n; ++f) sums[f + 1] = sums[f] + values[f];
  std::vector<Eigen::Vector3d> out(values.size());
  for (int f = 0; f < n; ++f) {
    const int lo = std::max(0, f - half);
    const int hi = std::min(n - 1, f + half);
    out[f] = (sums[hi + 1] - sums[lo]) / static_cast<double>(hi - lo + 1);
  }
  return out;
}

// Speeds (length units a second) by central differences across 2 * half frames, one-sided at
// the ends.
std::vector<double> speeds(const std::vector<Eigen::Vector3d>& positions, int half,
                           double frame_time) {
  const int n = static_cast<int>(positions.size());
  std::vector<double> out(positions.size(), 0.0);
  for (int f = 0; f < n; ++f) {
    const int lo = std::max(0, f - half);
    const int hi = std::min(n - 1, f + half);
    if (hi > lo) out[f] = (positions[hi] - positions[lo]).norm() / ((hi - lo) * frame_time);
  }
  return out;
}

double quantile(std::vector<double> values, double q) {
  if (values.empty()) return 0.0;
  const auto k = static_cast<std::size_t>(q * static_cast<double>(values.size() - 1));
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(k), values.end());
  return values[k];
}

struct Thresholds {
  double speed = 0;   // length units a second
  double height = 0;  // length units above the lowest height
  double hysteresis = 1;
  int min_frames = 1;
};

// One joint's spans from its speeds and heights above its lowest: a contact starts where the
// joint is slow and low and lasts while it stays within hysteresis times both thresholds.
void find_spans(int joint, const std::vector<double>& speed, const std::vector<double>& height,
                const Thresholds& t, std::vector<ContactSpan>& spans) {
  const int n = static_cast<int>(speed.size());
  int first = -1;
  const auto close = [&](int last) {
    if (last - first + 1 >= t.min_frames) spans.push_back({joint, first, last});
    first = -1;
  };
  for (int f = 0; f < n; ++f) {
    const double scale = first >= 0 ? t.hysteresis : 1.0;
    const bool in = speed[f] < scale * t.speed && height[f] < scale * t.height;
    if (in && first < 0) first = f;
    if (!in && first >= 0) close(f - 1);
  }
  if (first >= 0) close(n - 1);
}

}  // namespace

const std::vector<std::string>& contact_joint_patterns() {
  // "LeftFoot", "Foot_L", "lfoot", "mixamorig:LeftFoot", "L_Foot"; "LeftToeBase", "LeftToe",
  // "Toes_L", "ltoes"; "LeftAnkle", "l_ankle". End sites only by the rule in default_joints.
  static const std::vector<std::string> patterns = {"*foot*", "*toe*", "*ankle*"};
  return patterns;
}

Result<std::vector<int>> contact_joints(const Skeleton& skeleton,
                                        const std::vector<std::string>& patterns) {
  if (patterns.empty()) return default_joints(skeleton);
  std::vector<int> joints;
  for (std::size_t j = 0; j < skeleton.joints.size(); ++j) {
    if (any_match(patterns, skeleton.joints[j].name)) joints.push_back(static_cast<int>(j));
  }
  for (const std::string& pattern : patterns) {
    const bool found = std::any_of(skeleton.joints.begin(), skeleton.joints.end(),
                                   [&](const Joint& j) { return name_matches(pattern, j.name); });
    if (!found) {
      return Error{fmt::format("contact joint '{}' matches no joint of the skeleton", pattern)};
    }
  }
  return joints;
}

int up_axis(const Skeleton& skeleton, const std::vector<int>& joints,
            const ContactDetection& detection) {
  if (detection.up_axis) return *detection.up_axis;
  if (joints.empty()) return 1;
  const std::vector<Eigen::Vector3d> rest = rest_positions(skeleton);
  Eigen::Vector3d extent = Eigen::Vector3d::Zero();
  for (int j : joints) {
    extent += (rest[static_cast<std::size_t>(j)] - rest[root_of(skeleton, j)]).cwiseAbs();
  }
  int axis = 1;
  if (extent[0] > extent[axis]) axis = 0;
  if (extent[2] > extent[axis]) axis = 2;
  return axis;
}

Result<std::vector<ContactSpan>> detect_contacts(const Clip& clip,
                                                 const ContactDetection& detection) {
  if (Status valid = detection.validate(); !valid) return valid.error();
  Result<std::vector<int>> joints = contact_joints(clip.skeleton, detection.joints);
  if (!joints) return joints.error();
  std::vector<ContactSpan> spans;
  if (joints->empty() || clip.frame_count <= 0) return spans;
  const int up = up_axis(clip.skeleton, *joints, detection);
  const double sign = up_sign(clip.skeleton, *joints, up);
  const double size = body_size(clip.skeleton) > 0 ? body_size(clip.skeleton) : 1.0;
  const int half = std::max(1, static_cast<int>(std::lround(kSmoothingSeconds / clip.frame_time)));
  Thresholds thresholds;
  thresholds.speed = detection.speed * size;
  thresholds.height = detection.height * size;
  thresholds.hysteresis = detection.hysteresis;
  thresholds.min_frames =
      std::max(1, static_cast<int>(std::ceil(detection.min_seconds / clip.frame_time - 1e-9)));

  std::vector<std::vector<Eigen::Vector3d>> paths(joints->size());
  for (auto& path : paths) path.resize(static_cast<std::size_t>(clip.frame_count));
  std::vector<Eigen::Vector3d> world;
  for (int f = 0; f < clip.frame_count; ++f) {
    joint_positions(clip, f, world);
    for (std::size_t i = 0; i < joints->size(); ++i) paths[i][f] = world[(*joints)[i]];
  }
  for (std::size_t i = 0; i < joints->size(); ++i) {
    const std::vector<Eigen::Vector3d> smooth = smoothed(paths[i], half);
    const std::vector<double> speed = speeds(smooth, half, clip.frame_time);
    std::vector<double> height(smooth.size());
    for (std::size_t f = 0; f < smooth.size(); ++f) height[f] = sign * smooth[f][up];
    const double lowest = quantile(height, kLowestQuantile);
    for (double& h : height) h -= lowest;
    find_spans((*joints)[i], speed, height, thresholds, spans);
  }
  return spans;
}

std::vector<Skating> foot_skating(const Clip& clip, const std::vector<ContactSpan>& spans, int up) {
  std::vector<Skating> out;
  std::vector<ContactSpan> sorted = spans;
  std::sort(sorted.begin(), sorted.end(), [](const ContactSpan& a, const ContactSpan& b) {
    return a.joint != b.joint ? a.joint < b.joint : a.first < b.first;
  });
  std::vector<Eigen::Vector3d> world;
  std::vector<Eigen::Vector3d> previous;
  for (const ContactSpan& span : sorted) {
    if (out.empty() || out.back().joint != span.joint) out.push_back({span.joint});
    Skating& skating = out.back();
    const int last = std::min(span.last, clip.frame_count - 1);
    if (span.first > last) continue;
    ++skating.contacts;
    skating.frames += last - span.first + 1;
    for (int f = span.first; f <= last; ++f) {
      joint_positions(clip, f, world);
      Eigen::Vector3d here = world[static_cast<std::size_t>(span.joint)];
      here[up] = 0;
      if (f > span.first) skating.distance += (here - previous[0]).norm();
      previous.assign(1, here);
    }
  }
  return out;
}

}  // namespace keyfit
