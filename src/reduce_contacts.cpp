#include "reduce_contacts.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>

#include "keyfit/fit/signal.h"
#include "keyfit/kinematics.h"

namespace keyfit {
namespace {

Status check_spans(const Clip& clip, const std::vector<ContactSpan>& spans) {
  const auto joints = static_cast<int>(clip.skeleton.joints.size());
  for (const ContactSpan& span : spans) {
    if (span.joint >= joints || span.last >= clip.frame_count) {
      return Error{fmt::format(
          "contacts.spans: joint {} frames {} to {} is outside the clip ({} joints, {} frames)",
          span.joint, span.first, span.last, joints, clip.frame_count)};
    }
  }
  return {};
}

// The largest world-space jitter (the three axes' deviations together) of the joints in `spans`.
double contact_jitter(const Clip& clip, const std::vector<ContactSpan>& spans) {
  std::vector<int> joints;
  for (const ContactSpan& span : spans) joints.push_back(span.joint);
  std::sort(joints.begin(), joints.end());
  joints.erase(std::unique(joints.begin(), joints.end()), joints.end());
  std::vector<std::array<std::vector<double>, 3>> paths(joints.size());
  std::vector<Eigen::Vector3d> world;
  for (int f = 0; f < clip.frame_count; ++f) {
    joint_positions(clip, f, world);
    for (std::size_t i = 0; i < joints.size(); ++i) {
      for (int axis = 0; axis < 3; ++axis) paths[i][axis].push_back(world[joints[i]][axis]);
    }
  }
  double worst = 0;
  for (const auto& path : paths) {
    double squares = 0;
    for (const std::vector<double>& axis : path) squares += std::pow(estimate_jitter(axis), 2);
    worst = std::max(worst, std::sqrt(squares));
  }
  return worst;
}

double contact_tolerance(const Clip& clip, const ContactSettings& settings,
                         const std::vector<ContactSpan>& spans) {
  if (settings.tolerance) return *settings.tolerance;
  const double factor = std::sqrt(2 * std::log(std::max(clip.frame_count, 2))) + 0.5;
  return std::max(settings.tolerance_for(clip.skeleton), factor * contact_jitter(clip, spans));
}

}  // namespace

Result<std::optional<ContactPlan>> plan_contacts(const Clip& clip,
                                                 const ContactSettings& settings) {
  const ContactDetection& detection = settings.detection;
  Result<std::vector<int>> joints = contact_joints(clip.skeleton, detection.joints);
  if (!joints) return joints.error();
  if (joints->empty() && !settings.spans) return std::optional<ContactPlan>{};
  ContactPlan plan;
  plan.up_axis = up_axis(clip.skeleton, *joints, detection);
  if (settings.spans) {
    if (Status valid = check_spans(clip, *settings.spans); !valid) return valid.error();
    plan.spans = *settings.spans;
    std::sort(plan.spans.begin(), plan.spans.end(), [](const ContactSpan& a, const ContactSpan& b) {
      return a.joint != b.joint ? a.joint < b.joint : a.first < b.first;
    });
  } else {
    Result<std::vector<ContactSpan>> found = detect_contacts(clip, detection);
    if (!found) return found.error();
    plan.spans = std::move(*found);
  }
  plan.tolerance = contact_tolerance(clip, settings, plan.spans);
  return std::optional<ContactPlan>{std::move(plan)};
}

ContactFigures measure_contacts(const Clip& target, const Clip& fitted, const ContactPlan& plan,
                                const ReduceSettings& settings) {
  ContactFigures figures;
  figures.spans = plan.spans;
  figures.up_axis = plan.up_axis;
  figures.kept = settings.contacts.keep && settings.method == Method::tolerance;
  figures.tolerance = plan.tolerance;
  figures.input = foot_skating(target, plan.spans, plan.up_axis);
  // Without Euler keys (glTF outputs only) the curves have no samples to measure.
  if (!settings.forms.euler || fitted.samples.size() != target.samples.size() ||
      target.channel_count() == 0) {
    return figures;
  }
  figures.output = foot_skating(fitted, plan.spans, plan.up_axis);
  std::vector<Eigen::Vector3d> data;
  std::vector<Eigen::Vector3d> curves;
  for (const ContactSpan& span : plan.spans) {
    for (int f = span.first; f <= span.last; ++f) {
      joint_positions(target, f, data);
      joint_positions(fitted, f, curves);
      const auto j = static_cast<std::size_t>(span.joint);
      const double distance = (curves[j] - data[j]).norm();
      if (distance > figures.max_error) {
        figures.max_error = distance;
        figures.max_error_frame = f;
      }
    }
  }
  return figures;
}

}  // namespace keyfit
