// Reading glTF 2.0 as a clip (docs/gltf.md, "Reading glTF"): the skin's joints (or the node
// tree the animation moves) as the skeleton, and the first animation (gltf_tracks.cpp) sampled
// at every frame, rotations as continuous Z X Y Euler angles.
#include <fmt/format.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <map>
#include <set>

#include "gltf_source.h"
#include "gltf_tracks.h"
#include "keyfit/io/format_registry.h"
#include "keyfit/kinematics.h"

namespace keyfit::gltf {
namespace {

using nlohmann::json;

constexpr RotationOrder kOrder{2, 0, 1};  // Z X Y, BVH's common order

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

Result<Clip> read_checked(Result<Source> source, const std::filesystem::path& path,
                          const ReadLimits& limits) {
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
    return read_checked(Source::load(path, limits), path, limits);
  } catch (const nlohmann::json::exception& e) {
    return Error{fmt::format("{}: malformed glTF: {}", path.string(), e.what())};
  }
}

Result<Clip> parse(const std::string& bytes, const std::filesystem::path& path,
                   const ReadLimits& limits) {
  try {
    return read_checked(Source::parse(bytes, path, limits), path, limits);
  } catch (const nlohmann::json::exception& e) {
    return Error{fmt::format("{}: malformed glTF: {}", path.string(), e.what())};
  }
}

}  // namespace keyfit::gltf
