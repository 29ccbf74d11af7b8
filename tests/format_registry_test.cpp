// The format registry (format_registry.h, formats.h): the built-ins' descriptors, the
// look-ups and messages, refused registrations, and a fake format defined here that reads,
// writes and takes a reduction with no other change to keyfit (ozz-animation's importer
// tests do the same with a fake importer).
#include "keyfit/io/format_registry.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "keyfit/io/file.h"
#include "keyfit/io/formats.h"
#include "keyfit/io/keys_json.h"
#include "keyfit/reduce.h"
#include "test_support.h"

namespace keyfit {
namespace {

namespace fs = std::filesystem;
using enum ChannelType;

// The fake format's fixed skeleton: one joint "Root" rotating in ZXY order.
Skeleton fake_skeleton() {
  return testing::one_joint_clip({z_rotation, x_rotation, y_rotation}, {{0}, {0}, {0}}).skeleton;
}

// ".fake" text: "dense FRAME_TIME FRAMES" and the samples channel by channel, or "keys" and
// each channel's key count. It reads back only the dense form.
Result<Clip> read_fake(const fs::path& path) {
  Result<std::string> text = read_text_file(path);
  if (!text) return text.error();
  std::istringstream in(*text);
  std::string kind;
  Clip clip;
  clip.skeleton = fake_skeleton();
  if (!(in >> kind >> clip.frame_time >> clip.frame_count) || kind != "dense") {
    return Error{path.string() + ": not a dense fake file"};
  }
  for (double value = 0; in >> value;) clip.samples.push_back(value);
  return clip;
}

Result<WrittenFiles> write_fake_clip(const Clip& clip, const fs::path&) {
  std::ostringstream out;
  out.precision(17);
  out << "dense " << clip.frame_time << ' ' << clip.frame_count;
  for (double value : clip.samples) out << ' ' << value;
  return WrittenFiles{out.str() + "\n", {}};
}

Result<WrittenFiles> write_fake_keys(const KeyedClip& keyed, const fs::path&) {
  std::string out = "keys";
  for (const KeyedChannel& channel : keyed.channels)
    out += ' ' + std::to_string(channel.keys.size());
  return WrittenFiles{out + "\n", {}};
}

// Quaternion keys: the file names its companion, "<stem>.fakebin", which holds the key count
// (as a .gltf names its .bin).
Result<WrittenFiles> write_fake_quaternions(const QuaternionKeys& keys, const fs::path& output) {
  const std::string companion = output.stem().string() + ".fakebin";
  return WrittenFiles{"quaternions in " + companion + "\n",
                      {{companion, std::to_string(keys.key_count()) + "\n"}}};
}

FormatDescriptor fake_format() {
  FormatDescriptor fake;
  fake.name = "Fake";
  fake.extensions = {".fake"};
  fake.reads.clip = fake.reads.skeleton = true;
  fake.writes.dense = fake.writes.keys = fake.writes.quaternion_keys = true;
  fake.curve_models = {CurveModel::hermite};
  fake.rotation_forms = {RotationForm::euler_degrees, RotationForm::quaternion};
  fake.read_clip = [](const fs::path& path, const ReadOptions&) { return read_fake(path); };
  fake.read_skeleton = [](const fs::path&) -> Result<Skeleton> { return fake_skeleton(); };
  fake.write_clip = write_fake_clip;
  fake.write_keys = write_fake_keys;
  fake.write_quaternion_keys = write_fake_quaternions;
  return fake;
}

// The built-ins and the fake format.
FormatRegistry registry_with_fake() {
  FormatRegistry registry;
  EXPECT_TRUE(register_builtin_formats(registry).ok());
  const Status added = registry.add(fake_format());
  EXPECT_TRUE(added.ok()) << added.error().message;
  return registry;
}

// A slow ramp on every channel, 40 frames.
Clip ramp_clip() {
  std::vector<std::vector<double>> values(3);
  for (int f = 0; f < 40; ++f) {
    for (int c = 0; c < 3; ++c) values[c].push_back(0.5 * f * (c + 1));
  }
  return testing::one_joint_clip({z_rotation, x_rotation, y_rotation}, values, 1.0 / 30);
}

KeyedClip two_key_clip() {
  KeyedClip keyed;
  keyed.skeleton = fake_skeleton();
  keyed.frame_count = 10;
  for (int c = 0; c < 3; ++c) {
    keyed.channels.push_back({{{0, 0, {3, 0}, {3, 0}}, {9, 1.0 * c, {3, 0}, {3, 0}}}});
  }
  return keyed;
}

TEST(FormatRegistry, ADoubleExtensionWinsOverTheLastOne) {
  const FormatRegistry& registry = builtin_formats();
  ASSERT_NE(registry.find("walk.contacts.json"), nullptr);
  EXPECT_EQ(registry.find("walk.CONTACTS.json")->name, "keyfit contacts");
  EXPECT_EQ(registry.find("walk.json")->name, "keyfit keys");
  EXPECT_EQ(registry.find("walk.v2.json")->name, "keyfit keys");
  EXPECT_EQ(registry.reduction_writer("walk.contacts.json")->name, "keyfit contacts");
  EXPECT_EQ(registry.clip_reader("walk.contacts.json"), nullptr);
}

TEST(FormatRegistry, BuiltinDescriptors) {
  const auto& formats = builtin_formats().formats();
  ASSERT_EQ(formats.size(), 9u);
  const FormatDescriptor& bvh = formats[0];
  EXPECT_EQ(bvh.name, "BVH");
  EXPECT_EQ(bvh.extensions, (std::vector<std::string>{".bvh"}));
  EXPECT_TRUE(bvh.reads.clip);
  EXPECT_FALSE(bvh.reads.markers || bvh.reads.skeleton);
  EXPECT_TRUE(bvh.writes.dense);
  EXPECT_FALSE(bvh.writes.keys);
  EXPECT_TRUE(bvh.curve_models.empty());
  EXPECT_EQ(bvh.rotation_forms, (std::vector<RotationForm>{RotationForm::euler_degrees}));
  const FormatDescriptor& keys = formats[1];
  EXPECT_EQ(keys.name, "keyfit keys");
  EXPECT_EQ(keys.extensions, (std::vector<std::string>{".json"}));
  EXPECT_TRUE(keys.reads.keys && keys.reads.clip);  // a clip: the curves at every frame
  EXPECT_FALSE(keys.reads.markers || keys.reads.skeleton);
  EXPECT_FALSE(bvh.reads.keys);
  EXPECT_FALSE(keys.writes.dense);
  EXPECT_TRUE(keys.writes.keys);
  EXPECT_EQ(keys.curve_models,
            (std::vector<CurveModel>{CurveModel::weighted, CurveModel::hermite}));
  EXPECT_EQ(keys.rotation_forms, (std::vector<RotationForm>{RotationForm::euler_degrees}));
  const FormatDescriptor& anim = formats[2];
  EXPECT_EQ(anim.name, "Maya .anim");
  EXPECT_EQ(anim.extensions, (std::vector<std::string>{".anim"}));
  EXPECT_FALSE(anim.reads.clip || anim.reads.markers || anim.reads.skeleton);
  EXPECT_TRUE(anim.writes.dense && anim.writes.keys);
  EXPECT_EQ(anim.curve_models,
            (std::vector<CurveModel>{CurveModel::weighted, CurveModel::hermite}));
  EXPECT_EQ(anim.rotation_forms, (std::vector<RotationForm>{RotationForm::euler_degrees}));
  const FormatDescriptor& csv = formats[3];
  EXPECT_EQ(csv.name, "CSV");
  EXPECT_EQ(csv.extensions, (std::vector<std::string>{".csv"}));
  EXPECT_FALSE(csv.reads.clip || csv.reads.markers || csv.reads.skeleton);
  EXPECT_TRUE(csv.writes.dense && csv.writes.markers);
  EXPECT_FALSE(csv.writes.keys);
  EXPECT_TRUE(csv.curve_models.empty());
  EXPECT_FALSE(bvh.writes.quaternion_keys || bvh.writes.markers || keys.writes.quaternion_keys);
  const FormatDescriptor& gltf = formats[4];
  EXPECT_EQ(gltf.name, "glTF");
  EXPECT_EQ(gltf.extensions, (std::vector<std::string>{".gltf", ".glb"}));
  EXPECT_TRUE(gltf.reads.clip);  // glTF is read as a clip (docs/gltf.md, "Reading glTF")
  EXPECT_FALSE(gltf.reads.markers || gltf.reads.skeleton || gltf.reads.keys);
  EXPECT_TRUE(gltf.writes.dense && gltf.writes.quaternion_keys);
  EXPECT_FALSE(gltf.writes.keys || gltf.writes.markers);
  EXPECT_TRUE(gltf.curve_models.empty());
  EXPECT_EQ(gltf.rotation_forms, (std::vector<RotationForm>{RotationForm::quaternion}));
  const FormatDescriptor& c3d = formats[5];
  EXPECT_EQ(c3d.name, "C3D");
  EXPECT_EQ(c3d.extensions, (std::vector<std::string>{".c3d"}));
  EXPECT_TRUE(c3d.reads.markers);
  EXPECT_FALSE(c3d.reads.clip || c3d.reads.skeleton);
  EXPECT_TRUE(c3d.writes.dense && c3d.writes.markers);
  EXPECT_FALSE(c3d.writes.keys || c3d.writes.quaternion_keys);
  const FormatDescriptor& asf = formats[6];
  EXPECT_EQ(asf.name, "ASF");
  EXPECT_EQ(asf.extensions, (std::vector<std::string>{".asf"}));
  EXPECT_TRUE(asf.reads.skeleton);
  EXPECT_FALSE(asf.reads.clip || asf.writes.dense || asf.takes.skeleton || asf.takes.fps);
  const FormatDescriptor& amc = formats[7];
  EXPECT_EQ(amc.name, "AMC");
  EXPECT_EQ(amc.extensions, (std::vector<std::string>{".amc"}));
  EXPECT_TRUE(amc.reads.clip && amc.takes.skeleton && amc.takes.fps);
  EXPECT_FALSE(amc.reads.skeleton || amc.writes.dense || bvh.takes.skeleton || bvh.takes.fps);
}

TEST(FormatRegistry, LooksUpByExtensionInAnyCase) {
  const FormatRegistry& registry = builtin_formats();
  EXPECT_EQ(registry.find("dir/walk.BVH"), &registry.formats()[0]);
  EXPECT_EQ(registry.clip_reader("walk.bvh"), &registry.formats()[0]);
  EXPECT_EQ(registry.dense_writer("walk.Bvh"), &registry.formats()[0]);
  EXPECT_EQ(registry.keys_writer("k.JSON"), &registry.formats()[1]);
  EXPECT_EQ(registry.reduction_writer("k.json"), &registry.formats()[1]);
  EXPECT_EQ(registry.reduction_writer("c.bvh"), &registry.formats()[0]);
  EXPECT_EQ(registry.quaternion_keys_writer("q.GLB"), &registry.formats()[4]);
  EXPECT_EQ(registry.quaternion_keys_writer("q.gltf"), &registry.formats()[4]);
  EXPECT_EQ(registry.dense_writer("q.gltf"), &registry.formats()[4]);
  EXPECT_EQ(registry.quaternion_keys_writer("q.bvh"), nullptr);
  EXPECT_EQ(registry.quaternion_keys_writer("q.json"), nullptr);
  EXPECT_EQ(registry.clip_reader("q.glb"), &registry.formats()[4]);
  EXPECT_EQ(registry.clip_reader("k.json"), &registry.formats()[1]);  // its sampled curves
  EXPECT_EQ(registry.keys_reader("k.JSON"), &registry.formats()[1]);
  EXPECT_EQ(registry.keys_reader("c.bvh"), nullptr);
  EXPECT_EQ(registry.keys_writer("c.bvh"), nullptr);
  EXPECT_EQ(registry.skeleton_reader("c.bvh"), nullptr);
  EXPECT_EQ(registry.find("walk"), nullptr);
  EXPECT_EQ(registry.find(".bvh"), nullptr);  // a hidden file's name, no extension
}

// The program's messages (tests/cli_test.cpp runs them) come from these.
TEST(FormatRegistry, BuiltinMessages) {
  const FormatRegistry& registry = builtin_formats();
  EXPECT_EQ(registry.clip_reader_extensions(), ".bvh, .json, .gltf, .glb, .c3d or .amc");
  EXPECT_EQ(registry.skeleton_reader_extensions(), ".asf");
  EXPECT_EQ(registry.keys_reader_extensions(), ".json");
  EXPECT_EQ(registry.dense_writer_extensions(), ".bvh, .anim, .csv, .gltf, .glb or .c3d");
  EXPECT_EQ(registry.keys_writer_extensions(), ".json or .anim");
  EXPECT_EQ(registry.quaternion_keys_writer_extensions(), ".gltf or .glb");
  EXPECT_EQ(registry.reduction_writer_extensions(),
            ".json (keys), .anim (keys), .gltf (keys), .glb (keys), .bvh, .csv, .c3d or "
            ".contacts.json (contacts)");
  EXPECT_EQ(read_clip("walk.txt").error().message,
            "walk.txt: unknown input format '.txt'; expected a .bvh, .json, .gltf, .glb, .c3d or "
            ".amc file");
  EXPECT_EQ(read_keyed_clip("walk.bvh").error().message,
            "walk.bvh: unknown keys format '.bvh'; expected a .json file");
  EXPECT_EQ(write_clip(Clip{}, "out.txt").error().message,
            "out.txt: unknown output format '.txt'; expected .bvh, .anim, .csv, .gltf, .glb or "
            ".c3d");
  EXPECT_EQ(write_keys(KeyedClip{}, "k.bvh").error().message,
            "k.bvh: unknown output format '.bvh'; expected .json or .anim");
  EXPECT_EQ(write_quaternion_keys(QuaternionKeys{}, "q.json").error().message,
            "q.json: unknown output format '.json'; expected .gltf or .glb");
  EXPECT_EQ(write_quaternion_keys(QuaternionKeys{}, "q.bvh", FormatRegistry{}).error().message,
            "q.bvh: unknown output format '.bvh'; expected a format that writes quaternion "
            "keys; none is known");
  EXPECT_EQ(
      reduction_output_format("x.txt").error().message,
      "unknown output format '.txt' for x.txt; expected .json (keys), .anim (keys), .gltf (keys), "
      ".glb (keys), .bvh, .csv, .c3d or .contacts.json (contacts)");
  // Options a format does not take are refused before its file is opened.
  ReadOptions rate;
  rate.fps = 30;
  EXPECT_EQ(read_clip("walk.bvh", rate).error().message,
            "walk.bvh: BVH stores its own frame rate; a frame rate is given only for .amc");
  ReadOptions skeleton;
  skeleton.skeleton = "walk.asf";
  EXPECT_EQ(read_clip("walk.bvh", skeleton).error().message,
            "walk.bvh: BVH holds its own skeleton; a skeleton file is given only for .amc");
  EXPECT_EQ(read_skeleton("a.asf", FormatRegistry{}).error().message,
            "a.asf: unknown skeleton format '.asf'; expected a format that reads skeletons "
            "alone; none is known");
}

TEST(FormatRegistry, RefusesATakenExtensionOrName) {
  FormatRegistry registry;
  ASSERT_TRUE(register_builtin_formats(registry).ok());
  FormatDescriptor clash = fake_format();
  clash.extensions = {".fake", ".bvh"};
  EXPECT_EQ(registry.add(clash).error().message,
            "format 'Fake' cannot register .bvh: format 'BVH' has it already");
  clash.extensions = {".fake", ".fake"};
  EXPECT_EQ(registry.add(clash).error().message,
            "format 'Fake' cannot register .fake: format 'Fake' has it already");
  clash = fake_format();
  clash.name = "BVH";
  EXPECT_EQ(registry.add(clash).error().message, "format name 'BVH' is registered already");
  EXPECT_EQ(registry.formats().size(), 9u);  // nothing added by a refusal
  EXPECT_EQ(register_builtin_formats(registry).error().message,
            "format name 'BVH' is registered already");
}

TEST(FormatRegistry, RefusesAnInconsistentDescriptor) {
  FormatRegistry registry;
  using F = FormatDescriptor;
  const struct {
    void (*spoil)(F&);
    std::string message;
  } cases[] = {
      {[](F& f) { f.name = ""; }, "a format needs a name"},
      {[](F& f) { f.extensions = {}; }, "format 'Fake' has no extensions"},
      {[](F& f) { f.extensions = {".FAKE"}; },
       "format 'Fake': extension '.FAKE' must be a dot and lower-case text"},
      {[](F& f) { f.extensions = {"fake"}; },
       "format 'Fake': extension 'fake' must be a dot and lower-case text"},
      {[](F& f) { f.reads.clip = false; },
       "format 'Fake': reads.clip/reads.markers and read_clip disagree"},
      {[](F& f) { f.read_skeleton = nullptr; },
       "format 'Fake': reads.skeleton and read_skeleton disagree"},
      {[](F& f) { f.reads.keys = true; }, "format 'Fake': reads.keys and read_keys disagree"},
      {[](F& f) { f.writes.dense = false; }, "format 'Fake': writes.dense and write_clip disagree"},
      {[](F& f) { f.write_keys = nullptr; }, "format 'Fake': writes.keys and write_keys disagree"},
      {[](F& f) { f.curve_models = {}; }, "format 'Fake': writes.keys and curve_models disagree"},
      {[](F& f) { f.write_quaternion_keys = nullptr; },
       "format 'Fake': writes.quaternion_keys and write_quaternion_keys disagree"},
      {[](F& f) { f.writes.quaternion_keys = false; },
       "format 'Fake': writes.quaternion_keys and write_quaternion_keys disagree"},
      {[](F& f) { f.rotation_forms = {RotationForm::euler_degrees}; },
       "format 'Fake': writes.quaternion_keys needs RotationForm::quaternion"},
      {[](F& f) {
         f.writes.markers = true;
         f.writes.dense = f.writes.keys = false;
         f.write_clip = nullptr;
         f.write_keys = nullptr;
         f.curve_models.clear();
       },
       "format 'Fake': writes.markers needs writes.dense or writes.keys"},
  };
  for (const auto& [spoil, message] : cases) {
    FormatDescriptor format = fake_format();
    spoil(format);
    const Status added = registry.add(std::move(format));
    EXPECT_EQ(added ? "added" : added.error().message, message);
  }
  EXPECT_TRUE(registry.formats().empty());
  EXPECT_TRUE(registry.add(fake_format()).ok());
}

TEST(FormatRegistry, FakeFormatReadsAndWritesThroughTheRegistry) {
  const FormatRegistry registry = registry_with_fake();
  EXPECT_EQ(registry.clip_reader_extensions(), ".bvh, .json, .gltf, .glb, .c3d, .amc or .fake");
  EXPECT_EQ(registry.reduction_writer_extensions(),
            ".json (keys), .anim (keys), .gltf (keys), .glb (keys), .fake (keys), .bvh, .csv, "
            ".c3d or .contacts.json (contacts)");
  const fs::path dir = testing::scratch_dir();
  const Clip clip = ramp_clip();
  ASSERT_TRUE(write_clip(clip, dir / "ramp.FAKE", registry).ok());
  Result<Clip> back = read_clip(dir / "ramp.FAKE", registry);
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_EQ(back->samples, clip.samples);
  EXPECT_EQ(back->frame_time, clip.frame_time);
  EXPECT_EQ(back->channel_label(2), "Root.Yrotation");
  ASSERT_TRUE(write_keys(two_key_clip(), dir / "k.fake", registry).ok());
  EXPECT_EQ(testing::read_file(dir / "k.fake"), "keys 2 2 2\n");
  Result<Skeleton> skeleton = read_skeleton(dir / "any.fake", registry);
  ASSERT_TRUE(skeleton.ok()) << skeleton.error().message;
  EXPECT_EQ(skeleton->channel_label(0), "Root.Zrotation");
  EXPECT_EQ(read_clip(dir / "k.fake", registry).error().message,
            (dir / "k.fake").string() + ": not a dense fake file");
  // Quaternion keys, with the companion file the format names beside the output.
  const QuaternionKeys quaternions = dense_quaternion_keys(clip);
  ASSERT_TRUE(write_quaternion_keys(quaternions, dir / "q.fake", registry).ok());
  EXPECT_EQ(testing::read_file(dir / "q.fake"), "quaternions in q.fakebin\n");
  EXPECT_EQ(testing::read_file(dir / "q.fakebin"), "40\n");
}

// A writer's files appear together or not at all: a companion that cannot be placed takes the
// output with it, and a companion name with a folder in it is refused.
TEST(FormatRegistry, CompanionFilesAreWrittenWithTheOutputOrNotAtAll) {
  FormatRegistry registry = registry_with_fake();
  const fs::path dir = testing::scratch_dir();
  const QuaternionKeys quaternions = dense_quaternion_keys(ramp_clip());
  fs::create_directories(dir / "blocked.fakebin" / "inside");
  EXPECT_FALSE(write_quaternion_keys(quaternions, dir / "blocked.fake", registry).ok());
  EXPECT_FALSE(fs::exists(dir / "blocked.fake"));
  fs::create_directories(dir / "taken.fake" / "inside");
  EXPECT_FALSE(write_quaternion_keys(quaternions, dir / "taken.fake", registry).ok());
  EXPECT_FALSE(fs::exists(dir / "taken.fakebin"));

  FormatRegistry escaping;
  FormatDescriptor fake = fake_format();
  fake.write_quaternion_keys = [](const QuaternionKeys&, const fs::path&) -> Result<WrittenFiles> {
    return WrittenFiles{"x", {{"../up.bin", "y"}}};
  };
  ASSERT_TRUE(escaping.add(std::move(fake)).ok());
  EXPECT_EQ(write_quaternion_keys(quaternions, dir / "e.fake", escaping).error().message,
            (dir / "e.fake").string() +
                ": not written: companion file name '../up.bin' is not a file name");
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(dir)) names.push_back(entry.path().filename());
  std::sort(names.begin(), names.end());
  EXPECT_EQ(names, (std::vector<std::string>{"blocked.fakebin", "taken.fake"}));
}

TEST(FormatRegistry, RefusesInvalidDataBeforeTheFormatSeesIt) {
  const FormatRegistry registry = registry_with_fake();
  const fs::path dir = testing::scratch_dir();
  Clip clip = ramp_clip();
  clip.samples.pop_back();
  EXPECT_EQ(write_clip(clip, dir / "bad.fake", registry).error().message,
            (dir / "bad.fake").string() + ": not written: 119 samples for 3 channels x 40 frames");
  KeyedClip keyed = two_key_clip();
  keyed.channels[1].keys.clear();
  EXPECT_EQ(write_keys(keyed, dir / "bad.fake", registry).error().message,
            (dir / "bad.fake").string() + ": not written: channel 1 has no keys");
  QuaternionKeys quaternions = dense_quaternion_keys(ramp_clip());
  quaternions.joints[0].rotation[3].value[3] += 0.5;
  EXPECT_EQ(write_quaternion_keys(quaternions, dir / "bad.fake", registry)
                .error()
                .message.rfind((dir / "bad.fake").string() +
                                   ": not written: Root rotation key 3: quaternion of norm",
                               0),
            0u);
  // A reader's own mistake is caught too.
  testing::write_file(dir / "short.fake", "dense 0.1 3 1 2 3\n");
  EXPECT_EQ(read_clip(dir / "short.fake", registry).error().message,
            (dir / "short.fake").string() + ": 3 samples for 3 channels x 3 frames");
  EXPECT_FALSE(fs::exists(dir / "bad.fake"));
}

// What `keyfit reduce` does, at library level: read, fit, and write each output in the format
// its path names, the keys or the curves at every frame.
TEST(FormatRegistry, FakeFormatTakesAReduction) {
  const FormatRegistry registry = registry_with_fake();
  const fs::path dir = testing::scratch_dir();
  ASSERT_TRUE(write_clip(ramp_clip(), dir / "in.fake", registry).ok());
  Result<Clip> clip = read_clip(dir / "in.fake", registry);
  ASSERT_TRUE(clip.ok()) << clip.error().message;
  ReduceSettings settings;
  settings.bounds.rotation = 0.1;
  Result<Reduction> fit = reduce(*clip, settings);
  ASSERT_TRUE(fit.ok()) << fit.error().message;
  const Clip curves = sample_keyed_clip(fit->keyed);
  for (const char* name : {"keys.fake", "keys.json", "curves.bvh"}) {
    Result<const FormatDescriptor*> format = reduction_output_format(dir / name, registry);
    ASSERT_TRUE(format.ok()) << format.error().message;
    Status written = write_reduction(**format, *fit, curves, dir / name);
    ASSERT_TRUE(written.ok()) << name << ": " << written.error().message;
  }
  std::string counts = "keys";
  for (const KeyedChannel& channel : fit->keyed.channels) {
    counts += ' ' + std::to_string(channel.keys.size());
  }
  EXPECT_EQ(testing::read_file(dir / "keys.fake"), counts + "\n");
  EXPECT_EQ(testing::read_file(dir / "keys.json"), keys_json::format(fit->keyed));
  Result<Clip> dense = read_clip(dir / "curves.bvh", registry);
  ASSERT_TRUE(dense.ok()) << dense.error().message;
  EXPECT_EQ(dense->samples, curves.samples);
  EXPECT_EQ(reduction_output_format(dir / "x.txt", registry).error().message,
            "unknown output format '.txt' for " + (dir / "x.txt").string() +
                "; expected .json (keys), .anim (keys), .gltf (keys), .glb (keys), .fake (keys), "
                ".bvh, .csv, .c3d or .contacts.json (contacts)");
}

}  // namespace
}  // namespace keyfit
