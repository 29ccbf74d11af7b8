// The glTF reader (src/io/gltf_reader.cpp, gltf_source.cpp): keyfit's own files read back as the
// capture they came from, hand-built files with known answers for each interpolation, and
// malformed files, each refused with the file and the JSON path or byte offset.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "io/gltf_source.h"
#include "keyfit/conform.h"
#include "keyfit/io/formats.h"
#include "keyfit/kinematics.h"
#include "keyfit/units.h"
#include "test_support.h"

namespace keyfit {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using testing::read_file;
using testing::run_keyfit;
using testing::scratch_dir;
using testing::write_file;

std::string base64(const std::string& bytes) {
  static const char* kDigits = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const auto n = static_cast<std::uint32_t>(static_cast<unsigned char>(bytes[i]) << 16 |
                                              static_cast<unsigned char>(bytes[i + 1]) << 8 |
                                              static_cast<unsigned char>(bytes[i + 2]));
    for (int s = 18; s >= 0; s -= 6) out.push_back(kDigits[(n >> s) & 63]);
  }
  if (i < bytes.size()) {
    std::uint32_t n = static_cast<std::uint32_t>(static_cast<unsigned char>(bytes[i]) << 16);
    if (i + 1 < bytes.size())
      n |= static_cast<std::uint32_t>(static_cast<unsigned char>(bytes[i + 1]) << 8);
    out.push_back(kDigits[(n >> 18) & 63]);
    out.push_back(kDigits[(n >> 12) & 63]);
    out.push_back(i + 1 < bytes.size() ? kDigits[(n >> 6) & 63] : '=');
    out.push_back('=');
  }
  return out;
}

// A glTF document built in the test: float accessors in one buffer, embedded as a data: URI.
struct Builder {
  json doc = {{"asset", {{"version", "2.0"}}},
              {"nodes", json::array()},
              {"accessors", json::array()},
              {"bufferViews", json::array()}};
  std::string bin;

  int floats(const std::vector<float>& values, const char* type) {
    const std::size_t at = bin.size();
    bin.resize(at + values.size() * 4);
    std::memcpy(bin.data() + at, values.data(), values.size() * 4);
    const int components = std::string(type) == "SCALAR" ? 1 : std::string(type) == "VEC3" ? 3 : 4;
    doc["bufferViews"].push_back(
        {{"buffer", 0}, {"byteOffset", at}, {"byteLength", values.size() * 4}});
    doc["accessors"].push_back({{"bufferView", doc["bufferViews"].size() - 1},
                                {"componentType", 5126},
                                {"count", values.size() / static_cast<std::size_t>(components)},
                                {"type", type}});
    return static_cast<int>(doc["accessors"].size() - 1);
  }
  void channel(int node, const char* path, int input, int output, const char* interpolation) {
    json& animation = doc["animations"][0];
    animation["samplers"].push_back(
        {{"input", input}, {"output", output}, {"interpolation", interpolation}});
    animation["channels"].push_back({{"sampler", animation["samplers"].size() - 1},
                                     {"target", {{"node", node}, {"path", path}}}});
  }
  std::string text() const {
    json out = doc;
    out["buffers"] =
        json::array({{{"byteLength", bin.size()},
                      {"uri", "data:application/octet-stream;base64," + base64(bin)}}});
    return out.dump();
  }
};

std::vector<float> quaternion_about(int axis, double degrees) {
  const Eigen::Quaterniond q(Eigen::AngleAxisd(degrees * M_PI / 180, Eigen::Vector3d::Unit(axis)));
  return {float(q.x()), float(q.y()), float(q.z()), float(q.w())};
}

// Hips (LINEAR translation and rotation) > Spine (CUBICSPLINE translation, STEP rotation) >
// Spine_End; key times 0, 0.25 and 1 s, so frames every 0.25 s.
Builder three_interpolations() {
  Builder b;
  b.doc["nodes"] = {{{"name", "Hips"}, {"children", {1}}},
                    {{"name", "Spine"}, {"translation", {0, 1, 0}}, {"children", {2}}},
                    {{"name", "Spine_End"}, {"translation", {0, 0.5, 0}}}};
  const int two = b.floats({0, 1}, "SCALAR");
  const int three = b.floats({0, 0.25f, 1}, "SCALAR");
  b.channel(0, "translation", two, b.floats({0, 0, 0, 4, 8, 12}, "VEC3"), "LINEAR");
  std::vector<float> turns = quaternion_about(2, 0);
  for (float x : quaternion_about(2, 90)) turns.push_back(x);
  b.channel(0, "rotation", two, b.floats(turns, "VEC4"), "LINEAR");
  // x from 0 (out-tangent 1 per second) to 1 (in-tangent 0); y and z stay at the rest offset.
  b.channel(1, "translation", two,
            b.floats({0, 0, 0, 0, 1, 0, 1, 0, 0, /**/ 0, 0, 0, 1, 1, 0, 0, 0, 0}, "VEC3"),
            "CUBICSPLINE");
  std::vector<float> steps = quaternion_about(0, 0);
  for (double d : {30.0, 60.0}) {
    for (float x : quaternion_about(0, d)) steps.push_back(x);
  }
  b.channel(1, "rotation", three, b.floats(steps, "VEC4"), "STEP");
  return b;
}

double value(const Clip& clip, const std::string& label, int frame) {
  for (int c = 0; c < clip.channel_count(); ++c) {
    if (clip.channel_label(c) == label) return clip.channel(c)[static_cast<std::size_t>(frame)];
  }
  ADD_FAILURE() << "no channel " << label;
  return 0;
}

Result<Clip> read_text(const std::string& text, const std::string& name = "t.gltf") {
  const fs::path path = scratch_dir() / name;
  write_file(path, text);
  return read_clip(path);
}

TEST(GltfReader, EachInterpolationGivesItsKnownAnswer) {
  Result<Clip> clip = read_text(three_interpolations().text());
  ASSERT_TRUE(clip) << clip.error().message;
  EXPECT_EQ(clip->frame_count, 5);
  EXPECT_NEAR(clip->frame_time, 0.25, 1e-9);
  EXPECT_EQ(clip->length_unit, LengthUnit::metre);
  ASSERT_EQ(clip->skeleton.joints.size(), 3u);
  EXPECT_TRUE(clip->skeleton.joints[2].end_site);
  EXPECT_EQ(clip->channel_label(3), "Hips.Zrotation");  // Z X Y after the positions
  EXPECT_EQ(clip->channel_label(4), "Hips.Xrotation");
  // LINEAR: lerp of translations, slerp of rotations.
  EXPECT_NEAR(value(*clip, "Hips.Xposition", 1), 1, 1e-6);
  EXPECT_NEAR(value(*clip, "Hips.Zposition", 2), 6, 1e-6);
  EXPECT_NEAR(value(*clip, "Hips.Zrotation", 1), 22.5, 1e-4);
  EXPECT_NEAR(value(*clip, "Hips.Zrotation", 4), 90, 1e-4);
  // CUBICSPLINE: h10 (u^3 - 2u^2 + u) x 1 s x tangent 1 plus h01 (-2u^3 + 3u^2) x 1.
  EXPECT_NEAR(value(*clip, "Spine.Xposition", 1), 0.296875, 1e-6);
  EXPECT_NEAR(value(*clip, "Spine.Xposition", 2), 0.625, 1e-6);
  EXPECT_NEAR(value(*clip, "Spine.Yposition", 2), 1, 1e-6);
  // STEP: held until the next key.
  const double steps[] = {0, 30, 30, 30, 60};
  for (int f = 0; f < 5; ++f) EXPECT_NEAR(value(*clip, "Spine.Xrotation", f), steps[f], 1e-4) << f;
}

TEST(GltfReader, UnnamedNodesWithoutSkinAreTheAnimatedTree) {
  Builder b = three_interpolations();
  for (json& node : b.doc["nodes"]) node.erase("name");
  Result<Clip> clip = read_text(b.text());
  ASSERT_TRUE(clip) << clip.error().message;
  ASSERT_EQ(clip->skeleton.joints.size(), 3u);
  EXPECT_EQ(clip->skeleton.joints[0].name, "node0");
  EXPECT_EQ(clip->skeleton.joints[2].name, "node2");
  EXPECT_FALSE(clip->skeleton.joints[2].end_site);  // not named _End: a joint at rest
  EXPECT_NEAR(value(*clip, "node1.Xrotation", 4), 60, 1e-4);
}

TEST(GltfReader, ForeignFileComparesWithItsBvh) {
  Builder b = three_interpolations();
  for (json& node : b.doc["nodes"]) node.erase("name");
  const fs::path dir = scratch_dir();
  write_file(dir / "foreign.gltf", b.text());
  const std::string gltf = (dir / "foreign.gltf").string();
  const std::string bvh = (dir / "foreign.bvh").string();
  ASSERT_EQ(run_keyfit({"convert", gltf, bvh}).exit_code, 0);
  // The BVH declares no unit: given as metres, nothing is rescaled; the channels are the same.
  const testing::RunResult run = run_keyfit({"compare", bvh, gltf, "--length-unit", "m", "--json"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const json c = json::parse(run.out);
  EXPECT_EQ(c["adjustments"], json::array({"length unit of A: m (given)"})) << c["adjustments"];
  EXPECT_LT(c["totals"]["world"]["max"].get<double>(), 1e-12);
  EXPECT_EQ(c["totals"]["world"]["joints"], 3);
}

void expect_error(const Builder& b, const std::string& where) {
  Result<Clip> clip = read_text(b.text(), "bad.gltf");
  ASSERT_FALSE(clip) << where;
  EXPECT_NE(clip.error().message.find("bad.gltf: " + where), std::string::npos)
      << clip.error().message;
}

TEST(GltfReader, MalformedDocumentsNameThePlace) {
  Builder b = three_interpolations();
  b.doc["animations"][0]["samplers"][0]["input"] = 99;
  expect_error(b, "animations[0].samplers[0].input: no accessor 99");
  b = three_interpolations();
  b.doc["accessors"][2]["count"] = 3;
  expect_error(b, "accessors[2]: 3 elements need 36 bytes of bufferView 2, which has 24");
  b = three_interpolations();
  b.doc["bufferViews"][0]["byteLength"] = 4000;
  expect_error(b, "bufferViews[0]: bytes 0 to 4000 are past the end of buffer 0");
  b = three_interpolations();
  b.doc["animations"][0]["samplers"][2]["interpolation"] = "LINEAR";
  expect_error(b, "animations[0].samplers[2]: 6 output elements for 2 keys; LINEAR expects 2");
  b = three_interpolations();
  b.doc["nodes"][1]["children"] = {7};
  expect_error(b, "nodes[1].children[0]: no node 7");
  b = three_interpolations();
  b.doc["nodes"][2]["children"] = {0};
  expect_error(b, "nodes[0]: the node tree has a cycle");
  b = three_interpolations();
  b.doc["nodes"][0]["children"] = {1, 2};
  expect_error(b, "nodes[1].children[0]: node 2 has a second parent");
  b = three_interpolations();
  b.doc["bufferViews"][1]["buffer"] = 3;
  expect_error(b, "bufferViews[1].buffer: no buffer 3");
  Builder short_buffer = three_interpolations();
  json doc = json::parse(short_buffer.text());
  doc["buffers"][0]["byteLength"] = 9999;
  const fs::path short_path = scratch_dir() / "short.gltf";
  write_file(short_path, doc.dump());
  Result<Clip> clip = read_clip(short_path);
  ASSERT_FALSE(clip);
  EXPECT_NE(clip.error().message.find("short.gltf: buffers[0]: byteLength is 9999, but the data "
                                      "has only"),
            std::string::npos)
      << clip.error().message;
  b = three_interpolations();
  b.doc["nodes"][0]["name"] = 5;
  Result<Clip> typed = read_text(b.text(), "typed.gltf");
  ASSERT_FALSE(typed);
  EXPECT_NE(typed.error().message.find("typed.gltf: malformed glTF: "), std::string::npos)
      << typed.error().message;
  b = three_interpolations();
  b.doc["accessors"][0] = "x";
  EXPECT_FALSE(read_text(b.text(), "typed.gltf"));
  b = three_interpolations();
  b.doc["animations"][0]["channels"] = {7};
  EXPECT_FALSE(read_text(b.text(), "typed.gltf"));
  Result<Clip> garbage = read_text("{\"asset\": [", "garbage.gltf");
  ASSERT_FALSE(garbage);
  EXPECT_NE(garbage.error().message.find("garbage.gltf: not glTF"), std::string::npos);
}

TEST(GltfReader, LimitsHaveTheirOwnMessages) {
  const fs::path path = scratch_dir() / "limits.gltf";
  write_file(path, three_interpolations().text());
  const auto message = [&](gltf::ReadLimits limits) {
    Result<Clip> clip = gltf::read(path, limits);
    return clip ? std::string("read") : clip.error().message;
  };
  const std::string name = path.string() + ": ";
  EXPECT_EQ(message({.max_nodes = 2}), name + "nodes: 3 nodes are more than the limit of 2");
  EXPECT_EQ(message({.max_samples = 20}),
            name + "animations[0]: 5 frames of 12 channels are more than the limit of 20 samples");
  EXPECT_EQ(message({.max_elements = 2}), name + "accessors[4].count: 6 elements; expected 1 to 2");
  EXPECT_EQ(message({.max_depth = 2}),
            name + "byte 14: arrays and objects are nested more than 2 deep (the limit)");
  EXPECT_EQ(message({.max_bytes = 100}).rfind(name + "the file is ", 0), 0u);
}

struct Written {
  Clip bvh;
  fs::path glb;
  fs::path gltf;
};

Written convert_sample(const fs::path& dir) {
  Written w;
  const fs::path bvh = testing::mocap_dir("bvh") / "cmu_01_01.bvh";
  Result<Clip> clip = read_clip(bvh);
  EXPECT_TRUE(clip);
  w.bvh = *clip;
  w.glb = dir / "walk.glb";
  w.gltf = dir / "walk.gltf";
  EXPECT_TRUE(write_clip(w.bvh, w.glb));
  EXPECT_TRUE(write_clip(w.bvh, w.gltf));
  return w;
}

TEST(GltfReader, DenseFileReadsBackAsTheCapture) {
  KEYFIT_REQUIRE_MOCAP("bvh");
  const Written w = convert_sample(scratch_dir());
  Result<Clip> glb = read_clip(w.glb);
  Result<Clip> gltf = read_clip(w.gltf);
  ASSERT_TRUE(glb) << glb.error().message;
  ASSERT_TRUE(gltf) << gltf.error().message;
  EXPECT_EQ(glb->samples, gltf->samples);  // the two containers hold the same document
  ASSERT_EQ(glb->frame_count, w.bvh.frame_count);
  EXPECT_NEAR(glb->frame_time, w.bvh.frame_time, 1e-7 * w.bvh.frame_time);
  const LengthUnit unit = resolve_length_unit(w.bvh, std::nullopt).unit;
  const Clip scaled = scaled_lengths(*glb, 1.0 / metres_per(unit));
  const double height = standing_height(w.bvh);
  std::vector<Eigen::Vector3d> a;
  std::vector<Eigen::Vector3d> b;
  double worst = 0;
  for (int f = 0; f < w.bvh.frame_count; ++f) {
    joint_positions(w.bvh, f, a);
    joint_positions(scaled, f, b);
    for (std::size_t j = 0; j < a.size(); ++j) worst = std::max(worst, (a[j] - b[j]).norm());
  }
  EXPECT_LT(worst, 1e-6 * height * 10);  // float32 metres, times the figure's size
  std::vector<std::string> dropped;
  Result<Clip> conformed = conform_to(scaled, w.bvh, &dropped);
  ASSERT_TRUE(conformed) << conformed.error().message;
  EXPECT_TRUE(dropped.empty());
  ASSERT_EQ(conformed->skeleton.joints.size(), w.bvh.skeleton.joints.size());
  for (int c = 0; c < w.bvh.channel_count(); ++c) {
    if (w.bvh.channel_kind(c) != ChannelKind::rotation) continue;
    for (int f = 0; f < w.bvh.frame_count; ++f) {
      const double d = std::abs(std::remainder(conformed->channel(c)[static_cast<std::size_t>(f)] -
                                                   w.bvh.channel(c)[static_cast<std::size_t>(f)],
                                               360.0));
      // cmu_01_01's Hips pass near gimbal lock, where Euler angles lose precision
      ASSERT_LT(
          d, w.bvh.skeleton.joints[static_cast<std::size_t>(w.bvh.channel_ref(c).joint)].parent < 0
                 ? 1e-3
                 : 1e-4)
          << w.bvh.channel_label(c) << " frame " << f;
    }
  }
}

TEST(GltfReader, MissingBinAndTruncatedGlbAreErrors) {
  KEYFIT_REQUIRE_MOCAP("bvh");
  const fs::path dir = scratch_dir();
  const Written w = convert_sample(dir);
  fs::remove(dir / "walk.bin");
  Result<Clip> gltf = read_clip(w.gltf);
  ASSERT_FALSE(gltf);
  EXPECT_EQ(gltf.error().message.rfind(w.gltf.string() + ": buffers[0].uri: ", 0), 0u)
      << gltf.error().message;
  const std::string bytes = read_file(w.glb);
  write_file(dir / "cut.glb", bytes.substr(0, bytes.size() / 2));
  const testing::RunResult run = run_keyfit({"info", (dir / "cut.glb").string()});
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_NE(run.err.find((dir / "cut.glb").string() + ": byte 8: the header says"),
            std::string::npos)
      << run.err;
  write_file(dir / "tiny.glb", bytes.substr(0, 10));
  Result<Clip> tiny = read_clip(dir / "tiny.glb");
  ASSERT_FALSE(tiny);
  EXPECT_NE(tiny.error().message.find("the file ends inside the .glb header"), std::string::npos);
}

TEST(GltfReader, InfoAndCompareOfTheDenseFile) {
  KEYFIT_REQUIRE_MOCAP("bvh");
  const fs::path dir = scratch_dir();
  const Written w = convert_sample(dir);
  const testing::RunResult info = run_keyfit({"info", w.glb.string()});
  ASSERT_EQ(info.exit_code, 0) << info.err;
  EXPECT_NE(info.out.find("format:     glTF"), std::string::npos) << info.out;
  EXPECT_NE(info.out.find("frames:     2752"), std::string::npos) << info.out;
  const fs::path bvh = testing::mocap_dir("bvh") / "cmu_01_01.bvh";
  const testing::RunResult run = run_keyfit({"compare", bvh.string(), w.glb.string(), "--json"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const json c = json::parse(run.out);
  EXPECT_EQ(c["adjustments"].size(), 3u) << c["adjustments"].dump();
  EXPECT_LT(c["totals"]["world"]["max"].get<double>(), 1e-4);
  EXPECT_LT(c["totals"]["rotation"]["max"].get<double>(), 1e-3);
}

TEST(GltfReader, ReducedGlbIsWithinTheReductionsJointError) {
  KEYFIT_REQUIRE_MOCAP("bvh");
  const fs::path dir = scratch_dir();
  const fs::path bvh = testing::mocap_dir("bvh") / "cmu_01_01.bvh";
  const fs::path glb = dir / "reduced.glb";
  const fs::path summary = dir / "s.json";
  const testing::RunResult reduced =
      run_keyfit({"reduce", bvh.string(), "-o", glb.string(), "--summary", summary.string(), "-q"});
  ASSERT_EQ(reduced.exit_code, 0) << reduced.err;
  const testing::RunResult run = run_keyfit({"compare", bvh.string(), glb.string(), "--json"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const json c = json::parse(run.out);
  const json s = json::parse(read_file(summary));
  const double bound = s["quaternion"]["max_joint_error"].get<double>();
  EXPECT_GT(bound, 0);
  // float32 storage and float key times: a few millionths of the figure's 26 units
  EXPECT_LE(c["totals"]["world"]["max"].get<double>(), bound + 1e-4);
}

}  // namespace
}  // namespace keyfit
