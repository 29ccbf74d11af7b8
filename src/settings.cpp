#include "keyfit/settings.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "fit/tuning.h"

namespace keyfit {
namespace {

bool positive(double value) {
  return value > 0 && std::isfinite(value);
}

// An error naming the field, or success when `valid`.
Status check(bool valid, std::string_view field, std::string_view expected, double value) {
  if (valid) return {};
  return Error{fmt::format("{} must be {}, got {}", field, expected, value)};
}

Status check_optional_positive(const std::optional<double>& value, std::string_view field,
                               std::string_view unit) {
  if (!value) return {};
  return check(positive(*value), field, fmt::format("a positive number of {}", unit), *value);
}

bool within(double value, double low, double high) {
  return value >= low && value <= high;
}

// Each rule's own checks, its messages naming it: joint_bounds[2] ("*Foot*"): bounds.rotation ...
Status validate_joint_bounds(const std::vector<JointBoundsRule>& rules) {
  for (std::size_t i = 0; i < rules.size(); ++i) {
    const JointBoundsRule& rule = rules[i];
    const std::string name = fmt::format("joint_bounds[{}] (\"{}\")", i, rule.pattern);
    if (rule.pattern.empty()) return Error{fmt::format("{}: the pattern is empty", name)};
    Status s = rule.bounds.validate();
    if (s) s = check_optional_positive(rule.contact_tolerance, "contact_tolerance", "length units");
    if (!s) return Error{fmt::format("{}: {}", name, s.error().message)};
    const Bounds& b = rule.bounds;
    if (!b.rotation && !b.translation && !b.joint && !b.marker && !rule.contact_tolerance) {
      return Error{fmt::format("{}: sets no tolerance", name)};
    }
  }
  return {};
}

}  // namespace

std::string_view method_name(Method method) {
  return method == Method::paper ? "paper" : "default";
}

std::string_view key_sharing_name(KeySharing sharing) {
  switch (sharing) {
    case KeySharing::channel:
      return "channel";
    case KeySharing::joint:
      return "joint";
    case KeySharing::pose:
      return "pose";
  }
  return "?";
}

std::string_view curve_model_name(CurveModel curve) {
  return curve == CurveModel::hermite ? "hermite" : "weighted";
}

std::optional<Method> method_named(std::string_view name) {
  if (name == "default") return Method::tolerance;
  if (name == "paper") return Method::paper;
  return std::nullopt;
}

std::optional<KeySharing> key_sharing_named(std::string_view name) {
  if (name == "channel") return KeySharing::channel;
  if (name == "joint") return KeySharing::joint;
  if (name == "pose") return KeySharing::pose;
  return std::nullopt;
}

std::optional<CurveModel> curve_model_named(std::string_view name) {
  if (name == "weighted") return CurveModel::weighted;
  if (name == "hermite") return CurveModel::hermite;
  return std::nullopt;
}

Status Bounds::validate() const {
  if (Status s = check_optional_positive(rotation, "bounds.rotation", "degrees"); !s) return s;
  if (Status s = check_optional_positive(translation, "bounds.translation", "length units"); !s)
    return s;
  if (Status s = check_optional_positive(joint, "bounds.joint", "length units"); !s) return s;
  if (Status s = check_optional_positive(shell, "bounds.shell", "length units"); !s) return s;
  if (shell && !joint) {
    return Error{
        "bounds.shell (a shell distance, --shell-distance) needs bounds.joint (a joint "
        "tolerance, --joint-tolerance), the bound its points are held to"};
  }
  return check_optional_positive(marker, "bounds.marker", "length units");
}

int GapFilling::max_frames_at(double frame_time) const {
  if (max_frames) return *max_frames;
  return static_cast<int>(std::lround(0.25 / frame_time));
}

Status GapFilling::validate() const {
  if (!max_frames) return {};
  return check(within(*max_frames, 0, 1000000), "gaps.max_frames", "0 to 1000000", *max_frames);
}

double AutomaticTolerance::jitter_factor_at(int frames) const {
  if (jitter_factor) return *jitter_factor;
  return std::sqrt(2 * std::log(std::max(frames, 2))) + fit::kTuning.jitter_factor_margin;
}

long long KeyBudget::keys_for(long long samples) const {
  if (max_keys) return *max_keys;
  return static_cast<long long>(std::floor(share.value_or(1.0) * static_cast<double>(samples)));
}

Status KeyBudget::validate() const {
  if (max_keys && share) return Error{"budget: give max_keys or share, not both"};
  if (max_keys) return check(*max_keys >= 1, "budget.max_keys", "at least 1", *max_keys);
  if (!share) return {};
  return check(*share > 0 && *share <= 1, "budget.share", "above 0 and at most 1", *share);
}

Status AutomaticTolerance::validate() const {
  if (Status s = check_optional_positive(jitter_factor, "automatic.jitter_factor", "deviations");
      !s)
    return s;
  if (Status s = check(positive(rotation_floor), "automatic.rotation_floor",
                       "a positive number of degrees", rotation_floor);
      !s)
    return s;
  if (translation_floor && !positive(*translation_floor)) {
    return check(false, "automatic.translation_floor", "a positive number of length units",
                 *translation_floor);
  }
  if (Status s = check(positive(translation_floor_share) && translation_floor_share <= 0.1,
                       "automatic.translation_floor_share", "above 0 and at most 0.1 body sizes",
                       translation_floor_share);
      !s)
    return s;
  return check(positive(noise_scale), "automatic.noise_scale", "a positive number", noise_scale);
}

double AutomaticTolerance::translation_floor_for(double size) const {
  if (translation_floor) return *translation_floor;
  return size > 0 ? translation_floor_share * size : 0.01;
}

Status Prefilter::validate() const {
  if (Status s = check_optional_positive(lowpass_hz, "prefilter.lowpass_hz", "Hz"); !s) return s;
  return check(lowpass_order >= 1 && lowpass_order <= 8, "prefilter.lowpass_order", "1 to 8",
               lowpass_order);
}

Status validate_paper_options(const PaperOptions& options) {
  const auto& smoothing = options.initial.smoothing_frames;
  const struct {
    bool valid;
    std::string_view field;
    std::string_view expected;
    double value;
  } checks[] = {
      {!smoothing || within(*smoothing, 0, 1000), "paper.initial.smoothing_frames",
       "unset or 0 to 1000 frames", smoothing.value_or(0)},
      {within(options.initial.hysteresis, 0, 100), "paper.initial.hysteresis",
       "0 to 100 deviations", options.initial.hysteresis},
      {within(options.initial.jump_ratio, 0, 1e6), "paper.initial.jump_ratio", "0 to 1e6",
       options.initial.jump_ratio},
      {within(options.frame_step, 0, 1e6), "paper.frame_step", "0 to 1e6 frames",
       options.frame_step},
      {within(options.value_step, 0, 1e9), "paper.value_step", "0 to 1e9", options.value_step},
      {within(options.tangent_frame_step, 0, 1e6), "paper.tangent_frame_step", "0 to 1e6",
       options.tangent_frame_step},
      {within(options.tangent_value_step, 0, 1e9), "paper.tangent_value_step", "0 to 1e9",
       options.tangent_value_step},
      {within(options.accuracy, 1e-9, 1e6), "paper.accuracy", "1e-9 to 1e6 frames",
       options.accuracy},
      {within(options.max_iterations, 0, 100000), "paper.max_iterations", "0 to 100000",
       static_cast<double>(options.max_iterations)},
      {within(options.refine_below, 0, 1), "paper.refine_below", "0 to 1", options.refine_below},
      {within(options.subdivision_tolerance, 1e-12, 1), "paper.subdivision_tolerance",
       "1e-12 to 1 frames", options.subdivision_tolerance},
  };
  for (const auto& c : checks) {
    if (Status s = check(c.valid, c.field, c.expected, c.value); !s) return s;
  }
  return {};
}

Status ReduceSettings::validate() const {
  if (Status s = bounds.validate(); !s) return s;
  if (Status s = validate_joint_bounds(joint_bounds); !s) return s;
  if (Status s = automatic.validate(); !s) return s;
  if (Status s = prefilter.validate(); !s) return s;
  if (Status s = gaps.validate(); !s) return s;
  if (Status s = contacts.validate(); !s) return s;
  if (Status s = budget.validate(); !s) return s;
  if (budget.active() && method == Method::paper) {
    return Error{"budget needs the default method: the paper's has no tolerance to scale"};
  }
  if (Status s = validate_paper_options(paper); !s) return s;
  if (!forms.euler && !forms.quaternion) {
    return Error{"forms must ask for Euler keys, quaternion keys or both"};
  }
  if (forms.quaternion && method == Method::paper) {
    return Error{
        "forms.quaternion needs the default method: the paper's fits Euler channels "
        "with free time handles, which glTF cannot hold"};
  }
  return check(within(threads, 0, 1024), "threads", "0 to 1024", threads);
}

}  // namespace keyfit
