// The glTF reader's tracks (gltf_tracks.h): samplers read and checked, key times on a frame
// grid, and STEP, LINEAR (slerp) and CUBICSPLINE evaluation.
#include "gltf_tracks.h"

#include <fmt/format.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace keyfit::gltf {
namespace {

using nlohmann::json;

Result<Track> read_track(const Source& source, const json& animation, std::size_t c) {
  const std::string where = fmt::format("animations[0].channels[{}]", c);
  const json& channel = animation["channels"][c];
  const json& target = channel.value("target", json::object());
  Result<std::uint64_t> node = index_member(source, target, "node", where + ".target");
  if (!node) return node.error();
  Track track;
  track.node = static_cast<int>(std::min<std::uint64_t>(*node, 1u << 30));
  const std::string path = target.value("path", "");
  track.path = path == "rotation" ? Path::rotation : Path::translation;
  Result<std::uint64_t> s = index_member(source, channel, "sampler", where);
  if (!s) return s.error();
  const json& samplers = animation.value("samplers", json::array());
  if (!samplers.is_array() || *s >= samplers.size()) {
    return source.error(where + ".sampler", fmt::format("no sampler {}", *s));
  }
  const json& sampler = samplers[*s];
  const std::string splace = fmt::format("animations[0].samplers[{}]", *s);
  const std::string interpolation = sampler.value("interpolation", "LINEAR");
  if (interpolation == "STEP") {
    track.interpolation = Interpolation::step;
  } else if (interpolation == "CUBICSPLINE") {
    track.interpolation = Interpolation::cubic;
  } else if (interpolation != "LINEAR") {
    return source.error(splace + ".interpolation", fmt::format("unknown '{}'", interpolation));
  }
  Result<std::vector<float>> times =
      source.floats(sampler.value("input", json()), 1, splace + ".input");
  if (!times) return times.error();
  const int components = track.path == Path::rotation ? 4 : 3;
  Result<std::vector<float>> values =
      source.floats(sampler.value("output", json()), components, splace + ".output");
  if (!values) return values.error();
  const std::size_t per_key = track.interpolation == Interpolation::cubic ? 3 : 1;
  if (values->size() != times->size() * per_key * static_cast<std::size_t>(components)) {
    return source.error(splace, fmt::format("{} output elements for {} keys; {} expects {}",
                                            values->size() / static_cast<std::size_t>(components),
                                            times->size(), interpolation, times->size() * per_key));
  }
  for (std::size_t k = 1; k < times->size(); ++k) {
    if (!((*times)[k] > (*times)[k - 1])) {
      return source.error(splace + ".input", fmt::format("key times do not increase at key {}", k));
    }
  }
  track.times = std::move(*times);
  track.values = std::move(*values);
  return track;
}

}  // namespace

Result<std::vector<Track>> read_tracks(const Source& source, std::vector<std::string>& warnings) {
  const json& animations = source.json().value("animations", json::array());
  if (!animations.is_array() || animations.empty()) return std::vector<Track>{};
  if (animations.size() > 1) {
    warnings.push_back(
        fmt::format("the file has {} animations; only the first is read", animations.size()));
  }
  const json& channels = animations[0].value("channels", json::array());
  if (!channels.is_array()) return source.error("animations[0].channels", "expected an array");
  std::vector<Track> tracks;
  for (std::size_t c = 0; c < channels.size(); ++c) {
    const json& target = channels[c].value("target", json::object());
    const std::string path = target.is_object() ? target.value("path", "") : "";
    if (path != "translation" && path != "rotation") {
      warnings.push_back(fmt::format("animations[0].channels[{}]: '{}' is not read", c, path));
      continue;
    }
    Result<Track> track = read_track(source, animations[0], c);
    if (!track) return track.error();
    tracks.push_back(std::move(*track));
  }
  return tracks;
}

namespace {

// Whether every key time is a whole number of `step`s after `start` (within a twentieth of a
// frame, for float times); `step` is refined on the way from ever later times, whose float
// rounding matters less and less.
bool on_grid(const std::vector<double>& times, double start, double& step) {
  for (double t : times) {
    const double frames = (t - start) / step;
    if (std::abs(frames - std::round(frames)) > 0.05) return false;
    if (std::round(frames) > 0) step = (t - start) / std::round(frames);
  }
  return true;
}

std::array<double, 4> normalised(std::array<double, 4> q) {
  const double norm = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  if (norm == 0) return {0, 0, 0, 1};
  for (double& x : q) x /= norm;
  return q;
}

}  // namespace

double frame_time_of(const std::vector<Track>& tracks, double start,
                     std::vector<std::string>& warnings) {
  std::vector<double> times;
  for (const Track& track : tracks)
    times.insert(times.end(), track.times.begin(), track.times.end());
  std::sort(times.begin(), times.end());
  times.erase(std::unique(times.begin(), times.end()), times.end());
  double smallest = 0;
  for (std::size_t k = 1; k < times.size(); ++k) {
    if (smallest == 0 || times[k] - times[k - 1] < smallest) smallest = times[k] - times[k - 1];
  }
  if (smallest <= 0) return 1.0 / 30.0;
  double step = smallest;
  for (int divisor = 1;; ++divisor) {
    double candidate = smallest / divisor;
    if (on_grid(times, start, candidate)) {
      step = candidate;
      break;
    }
    if (divisor == 16) {
      warnings.push_back(fmt::format(
          "key times are not on a common frame grid; sampled every {:.6g} s", smallest));
      break;
    }
  }
  return step;
}

std::array<double, 4> evaluate(const Track& track, double t, double snap) {
  const int n = track.path == Path::rotation ? 4 : 3;
  const std::size_t stride = track.interpolation == Interpolation::cubic ? 3 : 1;
  const std::size_t keys = track.times.size();
  auto value = [&](std::size_t k, std::size_t part, int i) {
    return double(track.values[(k * stride + part) * static_cast<std::size_t>(n) +
                               static_cast<std::size_t>(i)]);
  };
  const std::size_t mid = stride == 3 ? 1 : 0;
  std::array<double, 4> out{0, 0, 0, 1};
  const auto after = std::upper_bound(track.times.begin(), track.times.end(), t,
                                      [](double x, float key) { return x < double(key); });
  std::size_t k = static_cast<std::size_t>(after - track.times.begin());
  if (k < keys && double(track.times[k]) - t < snap) ++k;
  if (k > 0 && t - double(track.times[k - 1]) < snap) {
    for (int i = 0; i < n; ++i) out[static_cast<std::size_t>(i)] = value(k - 1, mid, i);
    if (n == 4) return normalised(out);
    return out;
  }
  if (k == 0 || k == keys || track.interpolation == Interpolation::step) {
    const std::size_t at = k == 0 ? 0 : k - 1;  // before the first key, its value
    for (int i = 0; i < n; ++i) out[static_cast<std::size_t>(i)] = value(at, mid, i);
    return out;
  }
  --k;  // t lies in [times[k], times[k + 1])
  const double t0 = track.times[k];
  const double dt = double(track.times[k + 1]) - t0;
  const double u = (t - t0) / dt;
  if (track.interpolation == Interpolation::cubic) {
    const double u2 = u * u;
    const double u3 = u2 * u;
    for (int i = 0; i < n; ++i) {
      out[static_cast<std::size_t>(i)] =
          (2 * u3 - 3 * u2 + 1) * value(k, 1, i) + (u3 - 2 * u2 + u) * dt * value(k, 2, i) +
          (-2 * u3 + 3 * u2) * value(k + 1, 1, i) + (u3 - u2) * dt * value(k + 1, 0, i);
    }
  } else if (n == 4) {
    const Eigen::Quaterniond a(value(k, 0, 3), value(k, 0, 0), value(k, 0, 1), value(k, 0, 2));
    const Eigen::Quaterniond b(value(k + 1, 0, 3), value(k + 1, 0, 0), value(k + 1, 0, 1),
                               value(k + 1, 0, 2));
    const Eigen::Quaterniond q = a.normalized().slerp(u, b.normalized());  // the short way
    out = {q.x(), q.y(), q.z(), q.w()};
  } else {
    for (int i = 0; i < n; ++i) {
      out[static_cast<std::size_t>(i)] = (1 - u) * value(k, 0, i) + u * value(k + 1, 0, i);
    }
  }
  return n == 4 ? normalised(out) : out;
}

}  // namespace keyfit::gltf
