// The contacts benchmark: on every shared BVH, keys without and with contact keeping at 0.5 and
// 1.0 degrees (0.5 and 1.0 units), the largest contact error and the time; and a joint
// tolerance with and without a shell distance: keys and the largest end-joint rotation error.
// The contacts are keyfit's own (detect_contacts, default settings), the skating summed over
// the contact joints: of the input, of the curves without and with keeping.
// Run: build/bench/keyfit_contacts [mocap bvh folder]
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <numbers>

#include "keyfit/io/formats.h"
#include "keyfit/kinematics.h"
#include "keyfit/reduce.h"

namespace {

using namespace keyfit;

// The skating summed over the contact joints (input or curves), 0 without contacts.
double skating(const std::optional<ContactFigures>& contacts, bool output) {
  double sum = 0;
  if (!contacts) return sum;
  for (const Skating& joint : output ? contacts->output : contacts->input) sum += joint.distance;
  return sum;
}

double contact_error(const Reduction& reduction, const std::vector<ContactSpan>& spans) {
  const Clip fitted = sample_keyed_clip(reduction.keyed);
  std::vector<Eigen::Vector3d> a;
  std::vector<Eigen::Vector3d> b;
  double worst = 0;
  for (const ContactSpan& span : spans) {
    for (int f = span.first; f <= span.last; ++f) {
      joint_positions(reduction.target, f, a);
      joint_positions(fitted, f, b);
      worst = std::max(worst, (a[span.joint] - b[span.joint]).norm());
    }
  }
  return worst;
}

// Degrees, over the joints with rotation channels and no child with channels.
double end_joint_rotation_error(const Reduction& reduction) {
  const Skeleton& skeleton = reduction.target.skeleton;
  std::vector<unsigned char> end(skeleton.joints.size(), 0);
  for (std::size_t j = 0; j < skeleton.joints.size(); ++j) {
    end[j] = skeleton.joints[j].has(ChannelKind::rotation);
  }
  for (const Joint& joint : skeleton.joints) {
    if (joint.parent >= 0 && !joint.channels.empty()) end[joint.parent] = 0;
  }
  const Clip fitted = sample_keyed_clip(reduction.keyed);
  std::vector<double> values;
  std::vector<JointTransform> a;
  std::vector<JointTransform> b;
  double worst = 0;
  for (int f = 0; f < reduction.target.frame_count; ++f) {
    gather_frame(reduction.target, f, values);
    joint_transforms(skeleton, values, a);
    gather_frame(fitted, f, values);
    joint_transforms(skeleton, values, b);
    for (std::size_t j = 0; j < end.size(); ++j) {
      if (!end[j]) continue;
      const double cosine = ((a[j].rotation.transpose() * b[j].rotation).trace() - 1) / 2;
      worst = std::max(worst, std::acos(std::clamp(cosine, -1.0, 1.0)));
    }
  }
  return worst * 180 / std::numbers::pi;
}

struct Timed {
  Reduction reduction;
  double seconds = 0;
};

Timed timed_reduce(const Clip& clip, const ReduceSettings& settings) {
  const auto start = std::chrono::steady_clock::now();
  Result<Reduction> done = reduce(clip, settings);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!done) throw std::runtime_error(done.error().message);
  return {std::move(*done), seconds};
}

}  // namespace

int main(int argc, char** argv) {
  const std::filesystem::path folder =
      argc > 1 ? std::filesystem::path(argv[1]) : std::filesystem::path(KEYFIT_MOCAP_DIR) / "bvh";
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::directory_iterator(folder)) {
    if (entry.path().extension() == ".bvh") files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  fmt::print("{:<42} {:>4} {:>5} {:>7} {:>7} {:>6} {:>8} {:>8} {:>6} {:>6} {:>8} {:>8} {:>8}\n",
             "file", "deg", "spans", "keys", "+cont", "+%", "err", "tol", "s", "+s", "skate in",
             "skate", "+cont");
  std::vector<std::pair<std::string, Clip>> clips;
  int sums[2][2] = {{0, 0}, {0, 0}};
  for (const auto& path : files) {
    Result<Clip> clip = read_clip(path);
    if (!clip) continue;
    for (int t = 0; t < 2; ++t) {
      const double degrees = t == 0 ? 0.5 : 1.0;
      ReduceSettings settings;
      settings.bounds.rotation = degrees;
      settings.bounds.translation = degrees;
      settings.contacts.keep = false;
      const Timed free = timed_reduce(*clip, settings);
      settings.contacts.keep = true;
      const Timed kept = timed_reduce(*clip, settings);
      const std::optional<ContactFigures>& contacts = kept.reduction.contacts;
      const std::vector<ContactSpan> spans =
          contacts ? contacts->spans : std::vector<ContactSpan>{};
      sums[t][0] += free.reduction.total.keys;
      sums[t][1] += kept.reduction.total.keys;
      fmt::print(
          "{:<42} {:>4} {:>5} {:>7} {:>7} {:>5.1f}% {:>8.4f} {:>8.4f} {:>6.2f} {:>6.2f} {:>8.3g} "
          "{:>8.3g} {:>8.3g}\n",
          path.filename().string(), degrees, spans.size(), free.reduction.total.keys,
          kept.reduction.total.keys,
          100.0 * (kept.reduction.total.keys - free.reduction.total.keys) /
              std::max(free.reduction.total.keys, 1),
          contact_error(kept.reduction, spans), contacts ? contacts->tolerance : 0.0, free.seconds,
          kept.seconds, skating(contacts, false), skating(free.reduction.contacts, true),
          skating(contacts, true));
    }
    clips.emplace_back(path.filename().string(), std::move(*clip));
  }
  for (int t = 0; t < 2; ++t) {
    fmt::print("all at {} deg: {} keys, {} with contacts ({:+.1f}%)\n", t == 0 ? 0.5 : 1.0,
               sums[t][0], sums[t][1], 100.0 * (sums[t][1] - sums[t][0]) / std::max(sums[t][0], 1));
  }
  fmt::print("\njoint tolerance 0.005 body sizes, shell 0.017 body sizes (contacts off)\n");
  fmt::print("{:<42} {:>7} {:>7} {:>9} {:>9}\n", "file", "keys", "+shell", "end deg", "+shell");
  for (const auto& [name, clip] : clips) {
    const double body = body_size(clip.skeleton);
    ReduceSettings settings;
    settings.contacts.keep = false;
    settings.bounds.joint = 0.005 * body;
    const Timed joint = timed_reduce(clip, settings);
    settings.bounds.shell = 0.017 * body;
    const Timed shell = timed_reduce(clip, settings);
    fmt::print("{:<42} {:>7} {:>7} {:>9.3f} {:>9.3f}\n", name, joint.reduction.total.keys,
               shell.reduction.total.keys, end_joint_rotation_error(joint.reduction),
               end_joint_rotation_error(shell.reduction));
  }
  return 0;
}
