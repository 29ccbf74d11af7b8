#include "reduce_contacts.h"

#include <fmt/format.h>

#include <algorithm>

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
  return std::optional<ContactPlan>{std::move(plan)};
}

ContactFigures measure_contacts(const Clip& target, const Clip& fitted, const ContactPlan& plan,
                                const ReduceSettings& settings) {
  ContactFigures figures;
  figures.spans = plan.spans;
  figures.up_axis = plan.up_axis;
  figures.kept = settings.contacts.keep && settings.method == Method::tolerance;
  figures.tolerance = settings.contacts.tolerance_for(target.skeleton);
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
