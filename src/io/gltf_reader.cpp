// Reading glTF 2.0 as a clip (docs/gltf.md, "Reading glTF"): the skin's joints (or the node
// tree the animation moves) as the skeleton, and the first animation sampled at a frame rate
// taken from its key times, rotations as continuous Z X Y Euler angles.
#include <fmt/format.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "gltf_source.h"
#include "keyfit/io/format_registry.h"
#include "keyfit/kinematics.h"

namespace keyfit::gltf {
namespace {

using nlohmann::json;

constexpr RotationOrder kOrder{2, 0, 1};  // Z X Y, BVH's common order
constexpr double kDegreesPerRadian = 180.0 / 3.14159265358979323846;

enum class Path : std::uint8_t { translation, rotation };
enum class Interpolation : std::uint8_t { step, linear, cubic };

// One animated property of one node: key times and values (3 or 4 components), for CUBICSPLINE
// in-tangent, value and out-tangent per key.
struct Track {
  int node = 0;
  Path path = Path::translation;
  Interpolation interpolation = Interpolation::linear;
  std::vector<float> times;
  std::vector<float> values;
};

struct Rest {
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();
};

struct Scene {
  std::vector<int> parent;  // by node, -1 for none
  std::vector<std::vector<int>> children;
  std::vector<Rest> rest;
};

Result<std::vector<double>> numbers(const Source& source, const json& node, const char* key,
                                    std::size_t size, const std::string& where) {
  const json& value = node[key];
  if (!value.is_array() || value.size() != size) {
    return source.error(where + "." + key, fmt::format("expected {} numbers", size));
  }
  std::vector<double> out;
  for (const json& x : value) {
    if (!x.is_number() || !std::isfinite(x.get<double>())) {
      return source.error(where + "." + key, "expected finite numbers");
    }
    out.push_back(x.get<double>());
  }
  return out;
}

// A node's rest transform: translation and rotation, or those of its matrix.
Result<Rest> rest_of(const Source& source, const json& node, const std::string& where,
                     std::vector<std::string>& warnings) {
  Rest rest;
  if (node.contains("matrix")) {
    Result<std::vector<double>> m = numbers(source, node, "matrix", 16, where);
    if (!m) return m.error();
    Eigen::Matrix3d r;
    for (int c = 0; c < 3; ++c) {
      for (int row = 0; row < 3; ++row) r(row, c) = (*m)[static_cast<std::size_t>(c * 4 + row)];
    }
    rest.translation = {(*m)[12], (*m)[13], (*m)[14]};
    Eigen::JacobiSVD<Eigen::Matrix3d> svd(r, Eigen::ComputeFullU | Eigen::ComputeFullV);
    const Eigen::Vector3d s = svd.singularValues();
    if (std::abs(s[0] - 1) > 1e-4 || std::abs(s[2] - 1) > 1e-4 || r.determinant() <= 0) {
      warnings.push_back(fmt::format("{}.matrix: scale ignored", where));
    }
    rest.rotation = Eigen::Quaterniond(svd.matrixU() * svd.matrixV().transpose());
    return rest;
  }
  if (node.contains("translation")) {
    Result<std::vector<double>> t = numbers(source, node, "translation", 3, where);
    if (!t) return t.error();
    rest.translation = {(*t)[0], (*t)[1], (*t)[2]};
  }
  if (node.contains("rotation")) {
    Result<std::vector<double>> q = numbers(source, node, "rotation", 4, where);
    if (!q) return q.error();
    rest.rotation = Eigen::Quaterniond((*q)[3], (*q)[0], (*q)[1], (*q)[2]);
    if (rest.rotation.norm() < 1e-6) return source.error(where + ".rotation", "not a rotation");
    rest.rotation.normalize();
  }
  if (node.contains("scale")) {
    Result<std::vector<double>> s = numbers(source, node, "scale", 3, where);
    if (!s) return s.error();
    if (std::any_of(s->begin(), s->end(), [](double x) { return std::abs(x - 1) > 1e-6; })) {
      warnings.push_back(fmt::format("{}.scale: ignored", where));
    }
  }
  return rest;
}

// Parents, children and rest transforms of every node; a node with two parents or a cycle is
// an error.
Result<Scene> read_scene(const Source& source, const ReadLimits& limits,
                         std::vector<std::string>& warnings) {
  const json& nodes = source.json().value("nodes", json::array());
  if (!nodes.is_array() || nodes.empty()) return source.error("nodes", "the file has no nodes");
  if (nodes.size() > static_cast<std::size_t>(limits.max_nodes)) {
    return source.error("nodes", fmt::format("{} nodes are more than the limit of {}", nodes.size(),
                                             limits.max_nodes));
  }
  const std::size_t n = nodes.size();
  Scene scene{std::vector<int>(n, -1), std::vector<std::vector<int>>(n), {}};
  for (std::size_t i = 0; i < n; ++i) {
    const std::string where = fmt::format("nodes[{}]", i);
    if (!nodes[i].is_object()) return source.error(where, "expected an object");
    Result<Rest> rest = rest_of(source, nodes[i], where, warnings);
    if (!rest) return rest.error();
    scene.rest.push_back(*rest);
    const json& children = nodes[i].value("children", json::array());
    for (std::size_t k = 0; k < children.size(); ++k) {
      const std::string place = fmt::format("{}.children[{}]", where, k);
      if (!children[k].is_number_integer() || children[k].get<std::int64_t>() < 0 ||
          children[k].get<std::uint64_t>() >= n) {
        return source.error(place, fmt::format("no node {}", children[k].dump()));
      }
      const auto child = children[k].get<std::size_t>();
      if (scene.parent[child] >= 0 || child == i) {
        return source.error(place, fmt::format("node {} has a second parent", child));
      }
      scene.parent[child] = static_cast<int>(i);
      scene.children[i].push_back(static_cast<int>(child));
    }
  }
  for (std::size_t i = 0; i < n; ++i) {
    std::size_t steps = 0;
    for (int p = scene.parent[i]; p >= 0; p = scene.parent[static_cast<std::size_t>(p)]) {
      if (++steps > n)
        return source.error(fmt::format("nodes[{}]", i), "the node tree has a cycle");
    }
  }
  for (std::vector<int>& list : scene.children) std::sort(list.begin(), list.end());
  return scene;
}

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

// The translation and rotation tracks of the first animation; scale and weights are ignored,
// with a warning.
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

// The joints' nodes: the first skin's joints, or else the tree under the root of the first
// animated node (the whole first scene root when nothing moves).
Result<std::vector<int>> joint_nodes(const Source& source, const Scene& scene,
                                     const std::vector<Track>& tracks) {
  const json& skins = source.json().value("skins", json::array());
  std::set<int> chosen;
  if (skins.is_array() && !skins.empty()) {
    const json& joints = skins[0].value("joints", json::array());
    for (std::size_t k = 0; k < joints.size(); ++k) {
      if (!joints[k].is_number_integer() || joints[k].get<std::int64_t>() < 0 ||
          joints[k].get<std::uint64_t>() >= scene.parent.size()) {
        return source.error(fmt::format("skins[0].joints[{}]", k),
                            fmt::format("no node {}", joints[k].dump()));
      }
      chosen.insert(joints[k].get<int>());
    }
  }
  if (chosen.empty()) {
    int root = tracks.empty() ? 0 : tracks.front().node;
    if (root >= static_cast<int>(scene.parent.size())) root = 0;
    while (scene.parent[static_cast<std::size_t>(root)] >= 0) {
      root = scene.parent[static_cast<std::size_t>(root)];
    }
    std::vector<int> stack{root};
    while (!stack.empty()) {
      const int node = stack.back();
      stack.pop_back();
      chosen.insert(node);
      for (int child : scene.children[static_cast<std::size_t>(node)]) stack.push_back(child);
    }
  }
  std::vector<int> roots;
  for (int node : chosen) {
    const int p = scene.parent[static_cast<std::size_t>(node)];
    if (p < 0 || !chosen.count(p)) roots.push_back(node);
  }
  if (roots.size() != 1) {
    return source.error("skins[0].joints",
                        fmt::format("the joints have {} roots (nodes {} and {}); expected one "
                                    "tree, each joint's parent a joint",
                                    roots.size(), roots[0], roots[1]));
  }
  // Depth-first, children in node order: keyfit's own files come back in their node order.
  std::vector<int> order;
  std::vector<int> stack{roots[0]};
  while (!stack.empty()) {
    const int node = stack.back();
    stack.pop_back();
    order.push_back(node);
    const std::vector<int>& children = scene.children[static_cast<std::size_t>(node)];
    for (auto it = children.rbegin(); it != children.rend(); ++it) {
      if (chosen.count(*it)) stack.push_back(*it);
    }
  }
  return order;
}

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

// The frame time: the largest step of which every key time is a whole multiple, tried as the
// smallest key interval divided by 1 to 16. Not rounded to a whole number of frames a second:
// keyfit's keys are at the source's frame times (a BVH's 0.0083333 s), and sampling at 1/120 s
// would drift off them.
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

std::array<double, 4> normalised(std::array<double, 4> q) {
  const double norm = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  if (norm == 0) return {0, 0, 0, 1};
  for (double& x : q) x /= norm;
  return q;
}

// A track's value at time t (3 or 4 components); quaternions normalised. A time within `snap`
// of a key is the key's: float key times are off the frame grid by their rounding.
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

// Node names made unique: unnamed nodes are node<i>, a repeat gets _2, _3, ...
std::string joint_name(const json& node, int index, std::set<std::string>& taken,
                       std::vector<std::string>& warnings) {
  std::string base = node.value("name", "");
  if (base.empty()) base = fmt::format("node{}", index);
  std::string name = base;
  for (int suffix = 2; taken.count(name); ++suffix) name = fmt::format("{}_{}", base, suffix);
  if (name != base)
    warnings.push_back(fmt::format("node {} repeats the name {}; renamed {}", index, base, name));
  taken.insert(name);
  return name;
}

struct Layout {
  Skeleton skeleton;
  std::vector<int> node_of;               // by joint
  std::vector<const Track*> translation;  // by joint, null when not animated
  std::vector<const Track*> rotation;
};

Layout make_layout(const Source& source, const Scene& scene, const std::vector<int>& nodes,
                   const std::vector<Track>& tracks, std::vector<std::string>& warnings) {
  Layout layout;
  std::map<int, int> joint_of;
  std::set<std::string> taken;
  for (int node : nodes) joint_of[node] = static_cast<int>(joint_of.size());
  layout.translation.assign(nodes.size(), nullptr);
  layout.rotation.assign(nodes.size(), nullptr);
  for (const Track& track : tracks) {
    const auto at = joint_of.find(track.node);
    if (at == joint_of.end()) {
      warnings.push_back(fmt::format("node {} is animated but not a joint; ignored", track.node));
      continue;
    }
    (track.path == Path::rotation ? layout.rotation
                                  : layout.translation)[static_cast<std::size_t>(at->second)] =
        &track;
  }
  for (std::size_t j = 0; j < nodes.size(); ++j) {
    const int node = nodes[j];
    Joint joint;
    joint.name =
        joint_name(source.json()["nodes"][static_cast<std::size_t>(node)], node, taken, warnings);
    const int p = scene.parent[static_cast<std::size_t>(node)];
    joint.parent = j == 0 ? -1 : joint_of.at(p);
    const Eigen::Vector3d& t = scene.rest[static_cast<std::size_t>(node)].translation;
    joint.offset = {t.x(), t.y(), t.z()};
    const bool leaf = std::none_of(scene.children[static_cast<std::size_t>(node)].begin(),
                                   scene.children[static_cast<std::size_t>(node)].end(),
                                   [&](int c) { return joint_of.count(c) != 0; });
    const bool moves = layout.translation[j] || layout.rotation[j];
    joint.end_site =
        leaf && !moves && j > 0 && joint.name.size() > 4 && joint.name.ends_with("_End");
    if (layout.translation[j]) {
      joint.channels = {ChannelType::x_position, ChannelType::y_position, ChannelType::z_position};
    }
    if (!joint.end_site) {
      for (std::uint8_t axis : kOrder) {
        joint.channels.push_back(static_cast<ChannelType>(3 + axis));
      }
    }
    layout.skeleton.joints.push_back(std::move(joint));
    layout.node_of.push_back(node);
  }
  finalize_skeleton(layout.skeleton);
  return layout;
}

void sample(const Layout& layout, const Scene& scene, double start, Clip& clip) {
  const auto frames = static_cast<std::size_t>(clip.frame_count);
  clip.samples.assign(static_cast<std::size_t>(clip.channel_count()) * frames, 0.0);
  for (std::size_t j = 0; j < layout.skeleton.joints.size(); ++j) {
    const Joint& joint = layout.skeleton.joints[j];
    if (joint.end_site) continue;
    const Rest& rest = scene.rest[static_cast<std::size_t>(layout.node_of[j])];
    auto channel = [&](std::size_t n) {
      return clip.samples.begin() +
             static_cast<std::ptrdiff_t>((static_cast<std::size_t>(joint.channel_offset) + n) *
                                         frames);
    };
    const std::size_t first_rotation = layout.translation[j] ? 3 : 0;
    std::array<double, 3> previous{};
    const double snap = 1e-3 * clip.frame_time;
    for (std::size_t f = 0; f < frames; ++f) {
      const double t = start + static_cast<double>(f) * clip.frame_time;
      if (layout.translation[j]) {
        const std::array<double, 4> v = evaluate(*layout.translation[j], t, snap);
        for (std::size_t i = 0; i < 3; ++i) channel(i)[static_cast<std::ptrdiff_t>(f)] = v[i];
      }
      Eigen::Quaterniond q = rest.rotation;
      if (layout.rotation[j]) {
        const std::array<double, 4> v = evaluate(*layout.rotation[j], t, snap);
        q = Eigen::Quaterniond(v[3], v[0], v[1], v[2]);
      }
      const std::array<double, 3> angles =
          nearest_euler(kOrder, q.toRotationMatrix(), f == 0 ? nullptr : &previous);
      previous = angles;
      for (std::size_t n = 0; n < 3; ++n) {
        const ChannelType type = joint.channels[first_rotation + n];
        channel(first_rotation + n)[static_cast<std::ptrdiff_t>(f)] = angles[axis_of(type)];
      }
    }
  }
}

Result<Clip> read_checked(const std::filesystem::path& path, const ReadLimits& limits) {
  Result<Source> source = Source::load(path, limits);
  if (!source) return source.error();
  Clip clip;
  Result<Scene> scene = read_scene(*source, limits, clip.warnings);
  if (!scene) return scene.error();
  Result<std::vector<Track>> tracks = read_tracks(*source, clip.warnings);
  if (!tracks) return tracks.error();
  for (std::size_t i = 0; i < tracks->size(); ++i) {
    if ((*tracks)[i].node >= static_cast<int>(scene->parent.size())) {
      return source->error(fmt::format("animations[0].channels[{}].target.node", i),
                           fmt::format("no node {}", (*tracks)[i].node));
    }
  }
  Result<std::vector<int>> nodes = joint_nodes(*source, *scene, *tracks);
  if (!nodes) return nodes.error();
  Layout layout = make_layout(*source, *scene, *nodes, *tracks, clip.warnings);
  double start = 0;
  double end = 0;
  for (std::size_t i = 0; i < tracks->size(); ++i) {
    const Track& track = (*tracks)[i];
    start = i == 0 ? track.times.front() : std::min(start, double(track.times.front()));
    end = i == 0 ? track.times.back() : std::max(end, double(track.times.back()));
  }
  clip.frame_time = frame_time_of(*tracks, start, clip.warnings);
  const double frames = std::round((end - start) / clip.frame_time) + 1;
  const double samples = frames * layout.skeleton.channel_count();
  if (frames > 2147483647.0 || samples > double(limits.max_samples)) {
    return source->error("animations[0]",
                         fmt::format("{:.0f} frames of {} channels are more than the limit of {} "
                                     "samples",
                                     frames, layout.skeleton.channel_count(), limits.max_samples));
  }
  clip.frame_count = static_cast<int>(frames);
  clip.skeleton = layout.skeleton;
  clip.length_unit = LengthUnit::metre;
  sample(layout, *scene, start, clip);
  for (std::string& warning : clip.warnings) warning = path.string() + ": " + warning;
  return clip;
}

}  // namespace

Result<Clip> read(const std::filesystem::path& path, const ReadLimits& limits) {
  // The checks above look at every member they use; a member of an unexpected JSON type that
  // they do not (a name that is a number) makes nlohmann_json throw, which ends here.
  try {
    return read_checked(path, limits);
  } catch (const nlohmann::json::exception& e) {
    return Error{fmt::format("{}: malformed glTF: {}", path.string(), e.what())};
  }
}

}  // namespace keyfit::gltf
