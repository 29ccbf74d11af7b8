// The keyfit program's contract, exercised as a user would run it: exit statuses (0 success,
// 1 failed input or output, 2 usage error), "keyfit: error: ..." on standard error, outputs
// that appear only when complete (no partial output, no temporary files left behind), outputs
// that never overwrite the input, and what each command prints and writes.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <nlohmann/json.hpp>
#include <regex>
#include <string>
#include <string_view>
#include <vector>

#include "keyfit/fit/filters.h"
#include "keyfit/io/bvh.h"
#include "keyfit/noise.h"
#include "keyfit/rotation.h"
#include "test_support.h"

namespace keyfit {
namespace {

namespace fs = std::filesystem;
using testing::describe;
using testing::read_file;
using testing::run_keyfit;
using testing::RunResult;
using testing::scratch_dir;
using testing::write_file;

// Two joints and an end site, 9 channels, 4 frames at 25 fps. Line 19 is frame 0.
constexpr std::string_view kGoodBvh =
    "HIERARCHY\n"
    "ROOT Hips\n"
    "{\n"
    "\tOFFSET 0 0 0\n"
    "\tCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
    "\tJOINT Spine\n"
    "\t{\n"
    "\t\tOFFSET 0 10 0\n"
    "\t\tCHANNELS 3 Zrotation Xrotation Yrotation\n"
    "\t\tEnd Site\n"
    "\t\t{\n"
    "\t\t\tOFFSET 0 5 0\n"
    "\t\t}\n"
    "\t}\n"
    "}\n"
    "MOTION\n"
    "Frames: 4\n"
    "Frame Time: 0.04\n"
    "1 2 3 10 20 30 -5 0 5\n"
    "1.5 2 3 11 21 31 -4 0 6\n"
    "2 2 3 12 22 32 -3 0 7\n"
    "2.5 2 3 13 23 33 -2 0 8\n";

// kGoodBvh with `from` (which must occur once) replaced by `to`.
std::string good_bvh_with(std::string_view from, std::string_view to) {
  std::string text(kGoodBvh);
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  EXPECT_EQ(text.find(from, at + 1), std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

// Frame 1 (line 20) lacks its last value: the line is 21 bytes, so the reader stops at 20:22.
std::string short_frame_bvh() {
  return good_bvh_with("1.5 2 3 11 21 31 -4 0 6\n", "1.5 2 3 11 21 31 -4 0\n");
}

// Names in a folder, sorted, hidden ones (temporary files) included.
std::vector<std::string> listing(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(dir)) {
    names.push_back(entry.path().filename().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

// Makes `dir` the working folder (which the program inherits) until the end of the scope, so a
// test can pass relative spellings such as "./sub/../sub/in.bvh".
class ScopedWorkingFolder {
 public:
  explicit ScopedWorkingFolder(const fs::path& dir) : previous_(fs::current_path()) {
    fs::current_path(dir);
  }
  ~ScopedWorkingFolder() { fs::current_path(previous_); }
  ScopedWorkingFolder(const ScopedWorkingFolder&) = delete;
  ScopedWorkingFolder& operator=(const ScopedWorkingFolder&) = delete;

 private:
  fs::path previous_;
};

// A usage error: status 2, the error on standard error, nothing on standard output.
void expect_usage_error(const std::vector<std::string>& arguments) {
  const RunResult run = run_keyfit(arguments);
  SCOPED_TRACE(describe(run));
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_EQ(run.err.rfind("keyfit: error: ", 0), 0u);
  EXPECT_EQ(run.out, "");
}

void expect_same_clip(const Clip& a, const Clip& b) {
  ASSERT_EQ(a.skeleton.joints.size(), b.skeleton.joints.size());
  for (std::size_t j = 0; j < a.skeleton.joints.size(); ++j) {
    EXPECT_EQ(a.skeleton.joints[j].name, b.skeleton.joints[j].name);
    EXPECT_EQ(a.skeleton.joints[j].parent, b.skeleton.joints[j].parent);
    EXPECT_EQ(a.skeleton.joints[j].offset, b.skeleton.joints[j].offset);
    EXPECT_EQ(a.skeleton.joints[j].channels, b.skeleton.joints[j].channels);
    EXPECT_EQ(a.skeleton.joints[j].end_site, b.skeleton.joints[j].end_site);
  }
  EXPECT_EQ(a.frame_time, b.frame_time);
  EXPECT_EQ(a.frame_count, b.frame_count);
  EXPECT_EQ(a.samples, b.samples);  // the writer's numbers read back exactly
}

// Writes the generated sample, `duration` seconds long, into `dir`.
fs::path write_sample(const fs::path& dir, const std::string& duration, const std::string& name) {
  const fs::path path = dir / name;
  const RunResult run = run_keyfit({"sample", "--duration", duration, path.string()});
  EXPECT_EQ(run.exit_code, 0) << describe(run);
  return path;
}

// ---------------------------------------------------------------------------------------
// The command line

TEST(Cli, VersionPrintsVersionAndSucceeds) {
  const RunResult run = run_keyfit({"--version"});
  EXPECT_EQ(run.exit_code, 0) << describe(run);
  EXPECT_EQ(run.out, std::string("keyfit ") + KEYFIT_VERSION + "\n");
  EXPECT_EQ(run.err, "");
}

TEST(Cli, ProgramHelpListsEveryCommand) {
  for (const std::string flag : {"--help", "-h"}) {
    const RunResult run = run_keyfit({flag});
    SCOPED_TRACE(describe(run));
    EXPECT_EQ(run.exit_code, 0);
    EXPECT_EQ(run.err, "");
    for (const char* word : {"Usage: keyfit", "--version", "info", "convert", "sample", "reduce"}) {
      EXPECT_NE(run.out.find(word), std::string::npos) << word;
    }
  }
}

TEST(Cli, EveryCommandHasHelpNamingItsOptions) {
  const std::vector<std::pair<std::string, std::vector<std::string>>> commands = {
      {"info", {"FILE", "--json", "--length-unit", "--skeleton", "--fps", ".amc"}},
      {"convert", {"IN", "OUT", "--length-unit", ".gltf", ".glb", "auto", "--skeleton", "--fps"}},
      {"sample", {"OUT", "--duration", "--fps", "--jitter-degrees", "--jitter-units", "--seed"}},
      {"reduce",
       {"IN", "-o,--output", "--method", "paper", "--threads", "--quiet", "--hysteresis",
        "--accuracy", "--max-iterations", "--direct-evaluation", "--skeleton", "--fps"}},
  };
  for (const auto& [command, words] : commands) {
    const RunResult run = run_keyfit({command, "--help"});
    SCOPED_TRACE(describe(run));
    EXPECT_EQ(run.exit_code, 0);
    EXPECT_EQ(run.err, "");
    EXPECT_NE(run.out.find("Usage: keyfit " + command), std::string::npos);
    for (const std::string& word : words) {
      EXPECT_NE(run.out.find(word), std::string::npos) << command << ": " << word;
    }
  }
}

TEST(Cli, NoCommandIsUsageError) {
  expect_usage_error({});
}

TEST(Cli, UnknownCommandIsUsageError) {
  const RunResult run = run_keyfit({"frobnicate", "x.bvh"});
  SCOPED_TRACE(describe(run));
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_EQ(run.err.rfind("keyfit: error: ", 0), 0u);
  EXPECT_NE(run.err.find("frobnicate"), std::string::npos);
  EXPECT_EQ(run.out, "");
}

TEST(Cli, UnknownOptionIsUsageError) {
  const fs::path dir = scratch_dir();
  const fs::path input = dir / "in.bvh";
  write_file(input, kGoodBvh);
  for (const std::vector<std::string>& arguments :
       {std::vector<std::string>{"--bogus"},
        {"info", "--bogus", input.string()},
        {"convert", "--bogus", input.string(), (dir / "out.bvh").string()},
        {"sample", "--bogus", (dir / "s.bvh").string()},
        {"reduce", input.string(), "-o", (dir / "k.json").string(), "--bogus"}}) {
    const RunResult run = run_keyfit(arguments);
    SCOPED_TRACE(describe(run));
    EXPECT_EQ(run.exit_code, 2);
    EXPECT_EQ(run.err.rfind("keyfit: error: ", 0), 0u);
    EXPECT_NE(run.err.find("--bogus"), std::string::npos);
  }
  EXPECT_EQ(listing(dir), std::vector<std::string>{"in.bvh"});
}

TEST(Cli, MissingRequiredArgumentIsUsageError) {
  const fs::path dir = scratch_dir();
  const fs::path input = dir / "in.bvh";
  write_file(input, kGoodBvh);
  expect_usage_error({"info"});
  expect_usage_error({"info", "--json"});
  expect_usage_error({"convert"});
  expect_usage_error({"convert", input.string()});
  expect_usage_error({"sample"});
  expect_usage_error({"reduce"});
  expect_usage_error({"reduce", "-o", (dir / "k.json").string()});
  expect_usage_error({"reduce", input.string(), "-o"});
  expect_usage_error({"sample", (dir / "s.bvh").string(), "--duration"});
  EXPECT_EQ(listing(dir), std::vector<std::string>{"in.bvh"});
}

TEST(Cli, BadOptionValueIsUsageError) {
  const fs::path dir = scratch_dir();
  const fs::path input = dir / "in.bvh";
  write_file(input, kGoodBvh);
  const std::string out = (dir / "s.bvh").string();
  expect_usage_error({"sample", "--duration", "abc", out});
  expect_usage_error({"sample", "--duration", "0", out});  // below the 1 s minimum
  expect_usage_error({"sample", "--fps", "-30", out});
  expect_usage_error({"reduce", input.string(), "-o", (dir / "k.json").string(), "--threads", "x"});
  expect_usage_error(
      {"reduce", input.string(), "-o", (dir / "k.json").string(), "--max-iterations", "-1"});
  EXPECT_EQ(listing(dir), std::vector<std::string>{"in.bvh"});
}

// ---------------------------------------------------------------------------------------
// info

TEST(Cli, InfoOnMissingFileFailsNamingThePath) {
  const fs::path missing = scratch_dir() / "no-such-file.bvh";
  const RunResult run = run_keyfit({"info", missing.string()});
  SCOPED_TRACE(describe(run));
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_EQ(run.err.rfind("keyfit: error: " + missing.string() + ": ", 0), 0u);
  EXPECT_EQ(run.out, "");
}

TEST(Cli, InfoOnMalformedBvhNamesLineAndColumn) {
  const fs::path dir = scratch_dir();
  const fs::path bad = dir / "short-frame.bvh";
  write_file(bad, short_frame_bvh());
  const RunResult run = run_keyfit({"info", bad.string()});
  EXPECT_EQ(run.exit_code, 1) << describe(run);
  EXPECT_EQ(run.err,
            "keyfit: error: " + bad.string() + ":20:22: expected 9 values in frame 1, found 8\n");
  EXPECT_EQ(run.out, "");

  // Other faults: the same shape of message, PATH:LINE:COLUMN: reason.
  const std::vector<std::string> others = {
      good_bvh_with("2 2 3 12 22 32 -3 0 7\n", "2 2 3 12 x 32 -3 0 7\n"),  // not a number
      good_bvh_with("Frames: 4\n", "Frames: 5\n"),                         // too few frames
      good_bvh_with("CHANNELS 3 Zrotation", "CHANNELS 3 Wrotation"),       // unknown channel
      std::string(kGoodBvh.substr(0, kGoodBvh.find("MOTION"))),            // no motion
  };
  for (std::size_t i = 0; i < others.size(); ++i) {
    const fs::path path = dir / ("bad" + std::to_string(i) + ".bvh");
    write_file(path, others[i]);
    const RunResult other = run_keyfit({"info", path.string()});
    SCOPED_TRACE(describe(other));
    EXPECT_EQ(other.exit_code, 1);
    const std::regex shape(
        "keyfit: error: " +
        std::regex_replace(path.string(), std::regex(R"([.^$|()\[\]{}*+?\\])"), R"(\$&)") +
        ":[1-9][0-9]*:[1-9][0-9]*: .+\n");
    EXPECT_TRUE(std::regex_match(other.err, shape));
  }
}

TEST(Cli, InfoOnUnknownExtensionIsUsageError) {
  const fs::path text = scratch_dir() / "capture.txt";
  write_file(text, kGoodBvh);
  expect_usage_error({"info", text.string()});
}

TEST(Cli, InfoDescribesAGoodFile) {
  const fs::path input = scratch_dir() / "good.bvh";
  write_file(input, kGoodBvh);
  const RunResult run = run_keyfit({"info", input.string()});
  SCOPED_TRACE(describe(run));
  ASSERT_EQ(run.exit_code, 0);
  EXPECT_EQ(run.err, "");
  for (const char* line :
       {"format:     BVH\n", "frames:     4\n", "frame rate: 25 fps (frame time 0.04 s)\n",
        "duration:   0.160 s\n", "joints:     2 (+1 end sites)\n",
        "channels:   9 (3 translation, 6 rotation;",
        "unit:       ft (guessed: the figure stands 13.9 ft, 4.22 m)\n"}) {
    EXPECT_NE(run.out.find(line), std::string::npos) << line;
  }
  // One row per channel: label, kind, min, max.
  for (const char* row :
       {R"(\nHips\.Xposition +translation +1 +2\.5\n)", R"(\nHips\.Yposition +translation +2 +2\n)",
        R"(\nHips\.Zrotation +rotation +10 +13\n)", R"(\nSpine\.Zrotation +rotation +-5 +-2\n)",
        R"(\nSpine\.Yrotation +rotation +5 +8\n)"}) {
    EXPECT_TRUE(std::regex_search(run.out, std::regex(row))) << row;
  }
}

TEST(Cli, InfoJsonHasTheFacts) {
  const fs::path input = scratch_dir() / "good.bvh";
  write_file(input, kGoodBvh);
  const RunResult run = run_keyfit({"info", "--json", input.string()});
  ASSERT_EQ(run.exit_code, 0) << describe(run);
  EXPECT_EQ(run.err, "");
  const nlohmann::json info = nlohmann::json::parse(run.out);
  EXPECT_EQ(info.at("format"), "BVH");
  EXPECT_EQ(info.at("frames"), 4);
  EXPECT_DOUBLE_EQ(info.at("frame_rate").get<double>(), 25.0);
  EXPECT_DOUBLE_EQ(info.at("frame_time").get<double>(), 0.04);
  EXPECT_DOUBLE_EQ(info.at("duration").get<double>(), 0.16);
  EXPECT_EQ(info.at("joints"), 2);
  EXPECT_EQ(info.at("length_unit"), "ft");
  EXPECT_EQ(info.at("length_unit_source"), "guessed");
  EXPECT_NEAR(info.at("height").get<double>(), 13.855, 1e-3);
  const nlohmann::json& channels = info.at("channels");
  ASSERT_EQ(channels.size(), 9u);
  EXPECT_EQ(channels[0].at("channel"), "Hips.Xposition");
  EXPECT_EQ(channels[0].at("kind"), "translation");
  EXPECT_EQ(channels[0].at("min"), 1.0);
  EXPECT_EQ(channels[0].at("max"), 2.5);
  EXPECT_EQ(channels[8].at("channel"), "Spine.Yrotation");
  EXPECT_EQ(channels[8].at("kind"), "rotation");
  EXPECT_EQ(channels[8].at("min"), 5.0);
  EXPECT_EQ(channels[8].at("max"), 8.0);
}

// ---------------------------------------------------------------------------------------
// convert

TEST(Cli, ConvertCopiesEveryFrame) {
  const fs::path dir = scratch_dir();
  const fs::path input = dir / "good.bvh";
  write_file(input, kGoodBvh);
  const fs::path sample = write_sample(dir, "1", "sample.bvh");
  for (const fs::path& in : {input, sample}) {
    const fs::path out = dir / ("copy-of-" + in.filename().string());
    const RunResult run = run_keyfit({"convert", in.string(), out.string()});
    SCOPED_TRACE(describe(run));
    ASSERT_EQ(run.exit_code, 0);
    EXPECT_EQ(run.err, "");
    Result<Clip> original = bvh::read_file(in);
    Result<Clip> copy = bvh::read_file(out);
    ASSERT_TRUE(original) << original.error().message;
    ASSERT_TRUE(copy) << copy.error().message;
    expect_same_clip(*original, *copy);
  }
  EXPECT_EQ(read_file(input), kGoodBvh);
  EXPECT_EQ(listing(dir), (std::vector<std::string>{"copy-of-good.bvh", "copy-of-sample.bvh",
                                                    "good.bvh", "sample.bvh"}));
}

// glTF: a .glb alone, or a .gltf with its .bin; lengths scaled to metres by --length-unit.
TEST(Cli, ConvertWritesGltfAndGlb) {
  const fs::path dir = scratch_dir();
  const fs::path input = dir / "good.bvh";
  write_file(input, kGoodBvh);
  const RunResult glb = run_keyfit({"convert", input.string(), (dir / "good.glb").string()});
  SCOPED_TRACE(describe(glb));
  ASSERT_EQ(glb.exit_code, 0);
  EXPECT_EQ(glb.err, "");
  // The figure is 13.9 units tall: closest to a human's 1.7 m in feet.
  EXPECT_NE(glb.out.find("length unit: ft (guessed: the figure stands 13.9 ft, 4.22 m)\n"),
            std::string::npos);
  EXPECT_EQ(read_file(dir / "good.glb").substr(0, 4), "glTF");
  const RunResult gltf =
      run_keyfit({"convert", "--length-unit", "cm", input.string(), (dir / "good.gltf").string()});
  SCOPED_TRACE(describe(gltf));
  ASSERT_EQ(gltf.exit_code, 0);
  EXPECT_EQ(gltf.out, "length unit: cm (given)\nwrote " + (dir / "good.gltf").string() +
                          " (4 frames, 9 channels)\n");
  const nlohmann::json document = nlohmann::json::parse(read_file(dir / "good.gltf"));
  EXPECT_EQ(document.at("buffers")[0].at("uri"), "good.bin");
  EXPECT_EQ(document.at("nodes")[1].at("name"), "Spine");
  EXPECT_NEAR(document.at("nodes")[1].at("translation")[1].get<double>(), 0.1, 1e-7);
  EXPECT_EQ(listing(dir),
            (std::vector<std::string>{"good.bin", "good.bvh", "good.glb", "good.gltf"}));
  // A unit it does not know is a usage error, and nothing is written.
  expect_usage_error(
      {"convert", "--length-unit", "yd", input.string(), (dir / "other.glb").string()});
  EXPECT_EQ(listing(dir),
            (std::vector<std::string>{"good.bin", "good.bvh", "good.glb", "good.gltf"}));
}

TEST(Cli, ConvertToUnknownExtensionIsUsageError) {
  const fs::path dir = scratch_dir();
  const fs::path input = dir / "good.bvh";
  write_file(input, kGoodBvh);
  expect_usage_error({"convert", input.string(), (dir / "out.txt").string()});
  expect_usage_error({"convert", input.string(), (dir / "out").string()});
  write_file(dir / "in.fbx", kGoodBvh);
  expect_usage_error({"convert", (dir / "in.fbx").string(), (dir / "out.bvh").string()});
  EXPECT_EQ(listing(dir), (std::vector<std::string>{"good.bvh", "in.fbx"}));
}

// The messages name the extensions the format registry knows, word for word as before it.
TEST(Cli, UnknownExtensionMessagesNameTheKnownFormats) {
  const fs::path dir = scratch_dir();
  const fs::path input = dir / "good.bvh";
  write_file(input, kGoodBvh);
  write_file(dir / "in.txt", kGoodBvh);
  const std::string text = (dir / "x.txt").string();
  const struct {
    std::vector<std::string> arguments;
    std::string message;
  } cases[] = {
      {{"info", (dir / "in.txt").string()},
       "unknown input format '.txt'; expected .bvh, .json, .gltf, .glb, .c3d or .amc"},
      {{"convert", (dir / "in.txt").string(), (dir / "o.bvh").string()},
       "unknown input format '.txt'; expected .bvh, .json, .gltf, .glb, .c3d or .amc"},
      {{"convert", input.string(), text},
       "unknown output format '.txt'; expected .bvh, .anim, .csv, .gltf, .glb or .c3d"},
      {{"sample", text},
       "unknown output format '.txt'; expected .bvh, .anim, .csv, .gltf, .glb or .c3d"},
      {{"reduce", input.string(), "-o", text},
       "unknown output format '.txt' for " + text +
           "; expected .json (keys), .anim (keys), .gltf (keys), .glb (keys), .bvh, .csv, .c3d or "
           ".contacts.json (contacts)"},
      {{"reduce", (dir / "in.txt").string(), "-o", (dir / "k.json").string()},
       "unknown input format '.txt'; expected .bvh, .json, .gltf, .glb, .c3d or .amc"},
  };
  for (const auto& [arguments, message] : cases) {
    const RunResult run = run_keyfit(arguments);
    SCOPED_TRACE(describe(run));
    EXPECT_EQ(run.exit_code, 2);
    EXPECT_EQ(run.err, "keyfit: error: " + message + "\nRun 'keyfit " + arguments[0] +
                           " --help' for usage.\n");
  }
  EXPECT_EQ(listing(dir), (std::vector<std::string>{"good.bvh", "in.txt"}));
}

TEST(Cli, ConvertRefusesToOverwriteItsInput) {
  const fs::path dir = scratch_dir();
  const fs::path sub = dir / "sub";
  fs::create_directories(sub);
  const fs::path input = sub / "in.bvh";
  write_file(input, kGoodBvh);
  fs::create_symlink(input, dir / "link.bvh");
  ASSERT_EQ(::link(input.c_str(), (dir / "hard.bvh").c_str()), 0);

  const ScopedWorkingFolder working_folder(dir);
  const std::vector<std::pair<fs::path, fs::path>> cases = {
      {input, input},
      {"sub/in.bvh", "sub/in.bvh"},
      {"sub/in.bvh", input},
      {input, "./sub/../sub/in.bvh"},
      {"sub/in.bvh", sub / "." / "in.bvh"},
      {input, dir / "link.bvh"},  // a symlink to the input
      {input, "link.bvh"},
      {"link.bvh", input},        // the input through the symlink
      {input, dir / "hard.bvh"},  // a second name of the same file
  };
  for (const auto& [in, output] : cases) {
    const RunResult run = run_keyfit({"convert", in.string(), output.string()});
    SCOPED_TRACE(in.string() + " -> " + output.string() + "\n" + describe(run));
    EXPECT_EQ(run.exit_code, 2);
    EXPECT_EQ(run.err.rfind("keyfit: error: ", 0), 0u);
    EXPECT_NE(run.err.find(output.string()), std::string::npos);
    EXPECT_EQ(run.out, "");
    EXPECT_EQ(read_file(input), kGoodBvh);
    EXPECT_TRUE(fs::is_symlink(dir / "link.bvh"));
    EXPECT_EQ(fs::hard_link_count(input), 2u);
  }
  EXPECT_EQ(listing(sub), std::vector<std::string>{"in.bvh"});
  EXPECT_EQ(listing(dir), (std::vector<std::string>{"hard.bvh", "link.bvh", "sub"}));
}

TEST(Cli, ConvertOfBadInputLeavesNoOutput) {
  const fs::path dir = scratch_dir();
  const fs::path bad = dir / "bad.bvh";
  write_file(bad, short_frame_bvh());
  const RunResult run = run_keyfit({"convert", bad.string(), (dir / "out.bvh").string()});
  SCOPED_TRACE(describe(run));
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_EQ(run.err.rfind("keyfit: error: " + bad.string() + ":20:22: ", 0), 0u);
  EXPECT_EQ(listing(dir), std::vector<std::string>{"bad.bvh"});  // no output, no temp file
  EXPECT_EQ(read_file(bad), short_frame_bvh());

  // An output that already exists is left as it was.
  write_file(dir / "out.bvh", "previous");
  EXPECT_EQ(run_keyfit({"convert", bad.string(), (dir / "out.bvh").string()}).exit_code, 1);
  EXPECT_EQ(read_file(dir / "out.bvh"), "previous");
  EXPECT_EQ(listing(dir), (std::vector<std::string>{"bad.bvh", "out.bvh"}));
}

TEST(Cli, ConvertIntoMissingFolderFailsNamingThePath) {
  const fs::path dir = scratch_dir();
  const fs::path input = dir / "good.bvh";
  write_file(input, kGoodBvh);
  const fs::path out = dir / "no-such-folder" / "out.bvh";
  const RunResult run = run_keyfit({"convert", input.string(), out.string()});
  SCOPED_TRACE(describe(run));
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_EQ(run.err.rfind("keyfit: error: " + out.string() + ": ", 0), 0u);
  EXPECT_EQ(listing(dir), std::vector<std::string>{"good.bvh"});
}

TEST(Cli, ConvertOntoAFolderFailsAndLeavesNoTemporaryFile) {
  const fs::path dir = scratch_dir();
  const fs::path input = dir / "good.bvh";
  write_file(input, kGoodBvh);
  fs::create_directories(dir / "folder.bvh");
  const RunResult run = run_keyfit({"convert", input.string(), (dir / "folder.bvh").string()});
  SCOPED_TRACE(describe(run));
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_EQ(run.err.rfind("keyfit: error: " + (dir / "folder.bvh").string() + ": ", 0), 0u);
  EXPECT_EQ(listing(dir), (std::vector<std::string>{"folder.bvh", "good.bvh"}));
  EXPECT_TRUE(listing(dir / "folder.bvh").empty());
}

// ---------------------------------------------------------------------------------------
// sample

TEST(Cli, SampleWritesAClipInfoReads) {
  const fs::path dir = scratch_dir();
  const fs::path out = dir / "walk.bvh";
  const RunResult run = run_keyfit({"sample", out.string()});
  ASSERT_EQ(run.exit_code, 0) << describe(run);
  EXPECT_EQ(run.err, "");
  EXPECT_EQ(listing(dir), std::vector<std::string>{"walk.bvh"});

  const RunResult info = run_keyfit({"info", "--json", out.string()});
  ASSERT_EQ(info.exit_code, 0) << describe(info);
  const nlohmann::json facts = nlohmann::json::parse(info.out);
  EXPECT_EQ(facts.at("format"), "BVH");
  EXPECT_NEAR(facts.at("frames").get<int>(), 1200, 1);
  EXPECT_NEAR(facts.at("frame_rate").get<double>(), 120.0, 1e-6);
  EXPECT_NEAR(facts.at("duration").get<double>(), 10.0, 0.02);
  EXPECT_GE(facts.at("joints").get<int>(), 15);
  EXPECT_LE(facts.at("joints").get<int>(), 30);
  EXPECT_GE(facts.at("channels").size(), 3u * facts.at("joints").get<unsigned>());
}

TEST(Cli, SampleFailures) {
  const fs::path dir = scratch_dir();
  expect_usage_error({"sample", (dir / "walk.txt").string()});
  const fs::path out = dir / "missing" / "walk.bvh";
  const RunResult run = run_keyfit({"sample", out.string()});
  EXPECT_EQ(run.exit_code, 1) << describe(run);
  EXPECT_EQ(run.err.rfind("keyfit: error: " + out.string() + ": ", 0), 0u);
  EXPECT_TRUE(listing(dir).empty());
}

// ---------------------------------------------------------------------------------------
// reduce

TEST(Cli, ReduceWritesKeysAndFittedClip) {
  const fs::path dir = scratch_dir();
  const fs::path input = write_sample(dir, "2", "walk.bvh");
  const std::string before = read_file(input);
  const fs::path keys = dir / "walk.keys.json";
  const fs::path fitted = dir / "walk.fitted.bvh";
  const RunResult run = run_keyfit(
      {"reduce", input.string(), "-o", keys.string(), "-o", fitted.string(), "--method", "paper",
       "--progress", "none"});  // a slow (sanitizer) build may pass the progress's 1.5 s
  SCOPED_TRACE(describe(run));
  ASSERT_EQ(run.exit_code, 0);
  EXPECT_EQ(run.err, "");
  EXPECT_EQ(listing(dir),
            (std::vector<std::string>{"walk.bvh", "walk.fitted.bvh", "walk.keys.json"}));
  EXPECT_EQ(read_file(input), before);

  Result<Clip> original = bvh::read_file(input);
  ASSERT_TRUE(original) << original.error().message;
  EXPECT_EQ(original->frame_count, 240);

  const nlohmann::json document = nlohmann::json::parse(read_file(keys));
  EXPECT_EQ(document.at("format"), "keyfit.keys");
  EXPECT_EQ(document.at("frame_count"), original->frame_count);
  EXPECT_DOUBLE_EQ(document.at("frame_time").get<double>(), original->frame_time);
  const nlohmann::json& channels = document.at("channels");
  ASSERT_EQ(channels.size(), static_cast<std::size_t>(original->channel_count()));
  for (int c = 0; c < original->channel_count(); ++c) {
    const ChannelRef ref = original->channel_ref(c);
    EXPECT_EQ(channels[c].at("joint"), original->skeleton.joints[ref.joint].name) << c;
    EXPECT_EQ(channels[c].at("channel"), channel_name(ref.type)) << c;
    EXPECT_GE(channels[c].at("keys").size(), 1u) << c;
  }

  // The fitted curves sampled at every original frame, close to the jittered input.
  Result<Clip> curves = bvh::read_file(fitted);
  ASSERT_TRUE(curves) << curves.error().message;
  ASSERT_EQ(curves->channel_count(), original->channel_count());
  EXPECT_EQ(curves->frame_count, original->frame_count);
  EXPECT_DOUBLE_EQ(curves->frame_time, original->frame_time);
  double worst = 0;
  for (std::size_t i = 0; i < original->samples.size(); ++i) {
    worst = std::max(worst, std::abs(original->samples[i] - curves->samples[i]));
  }
  EXPECT_LT(worst, 20.0);
  EXPECT_NE(original->samples, curves->samples);  // jitter removed, not a copy
}

TEST(Cli, ReduceUsageErrors) {
  const fs::path dir = scratch_dir();
  const fs::path input = dir / "good.bvh";
  write_file(input, kGoodBvh);
  const std::string keys = (dir / "k.json").string();
  expect_usage_error({"reduce", input.string(), "-o", keys, "--method", "magic"});
  expect_usage_error({"reduce", input.string(), "-o", keys, "--method"});
  expect_usage_error({"reduce", input.string()});  // no -o
  expect_usage_error({"reduce", input.string(), "-o", (dir / "k.txt").string()});
  expect_usage_error({"reduce", input.string(), "-o", input.string()});
  expect_usage_error({"reduce", input.string(), "-o", keys, "-o", keys});
  write_file(dir / "in.txt", kGoodBvh);
  expect_usage_error({"reduce", (dir / "in.txt").string(), "-o", keys});
  EXPECT_EQ(read_file(input), kGoodBvh);
  EXPECT_EQ(listing(dir), (std::vector<std::string>{"good.bvh", "in.txt"}));
}

TEST(Cli, ReduceOfBadInputLeavesNoOutputs) {
  const fs::path dir = scratch_dir();
  const fs::path bad = dir / "bad.bvh";
  write_file(bad, short_frame_bvh());
  const RunResult run = run_keyfit(
      {"reduce", bad.string(), "-o", (dir / "k.json").string(), "-o", (dir / "f.bvh").string()});
  SCOPED_TRACE(describe(run));
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_EQ(run.err,
            "keyfit: error: " + bad.string() + ":20:22: expected 9 values in frame 1, found 8\n");
  EXPECT_EQ(listing(dir), std::vector<std::string>{"bad.bvh"});
  EXPECT_EQ(read_file(bad), short_frame_bvh());
}

// Outputs are checked before the fit, so one that cannot be written fails the run before any
// other output is written.
TEST(Cli, ReduceFailingOnALaterOutputLeavesNoOutputs) {
  const fs::path dir = scratch_dir();
  const fs::path input = dir / "good.bvh";
  write_file(input, kGoodBvh);
  fs::create_directories(dir / "folder.bvh");
  for (const fs::path& second : {dir / "missing" / "f.bvh", dir / "folder.bvh"}) {
    const RunResult run = run_keyfit(
        {"reduce", input.string(), "-q", "-o", (dir / "k.json").string(), "-o", second.string()});
    SCOPED_TRACE(describe(run));
    EXPECT_EQ(run.exit_code, 1);
    EXPECT_EQ(run.err.rfind("keyfit: error: " + second.string() + ": ", 0), 0u);
    EXPECT_EQ(run.out, "");
    EXPECT_EQ(listing(dir), (std::vector<std::string>{"folder.bvh", "good.bvh"}));
    EXPECT_TRUE(listing(dir / "folder.bvh").empty());
  }
}

// The keys of every channel in a key file.
std::size_t key_count(const fs::path& keys) {
  const nlohmann::json document = nlohmann::json::parse(read_file(keys));
  std::size_t count = 0;
  for (const nlohmann::json& channel : document.at("channels")) {
    count += channel.at("keys").size();
  }
  return count;
}

// --summary writes the run's figures as documented (docs/summary-format.md), next to the keys.
TEST(Cli, ReduceWritesTheSummary) {
  const fs::path dir = scratch_dir();
  const fs::path input = write_sample(dir, "1", "walk.bvh");
  const fs::path keys = dir / "walk.keys.json";
  const fs::path summary = dir / "walk.summary.json";
  const RunResult run = run_keyfit({"reduce", input.string(), "-o", keys.string(), "--summary",
                                    summary.string(), "--rotation-tolerance", "0.5", "-q"});
  SCOPED_TRACE(describe(run));
  ASSERT_EQ(run.exit_code, 0);
  EXPECT_NE(run.out.find("wrote " + summary.string() + "\n"), std::string::npos);
  const nlohmann::json s = nlohmann::json::parse(read_file(summary));
  EXPECT_EQ(s.at("format"), "keyfit.summary");
  EXPECT_EQ(s.at("version"), 1);
  EXPECT_EQ(s.at("input"), input.string());
  EXPECT_EQ(s.at("method"), "default");
  EXPECT_EQ(s.at("settings").at("rotation_tolerance"), 0.5);
  EXPECT_EQ(s.at("frames"), 120);
  EXPECT_EQ(s.at("totals").at("keys"), key_count(keys));
  std::size_t channel_keys = 0;
  for (const nlohmann::json& channel : s.at("channels")) {
    for (const char* field :
         {"joint", "channel", "kind", "jitter", "tolerance", "keys", "rms", "max", "max_frame"}) {
      EXPECT_TRUE(channel.contains(field)) << field;
    }
    if (channel.at("kind") == "rotation") {
      EXPECT_LE(channel.at("max").get<double>(), 0.5 + 1e-9);
    }
    channel_keys += channel.at("keys").get<std::size_t>();
  }
  EXPECT_EQ(channel_keys, key_count(keys));
  // The printed figures are the summary's.
  const std::string keys_line = fmt::format("keys:          {} (", channel_keys);
  EXPECT_NE(run.out.find(keys_line), std::string::npos) << keys_line;
}

// One run, several formats: the key file and .anim get the Euler keys, the .glb the quaternion
// keys (fitted under the same bound, the angle at every frame), the CSV the Euler curves; the
// summary says which went where.
TEST(Cli, ReduceGivesEachOutputTheKeysItNeeds) {
  const fs::path dir = scratch_dir();
  const fs::path input = write_sample(dir, "1", "walk.bvh");
  const fs::path summary = dir / "s.json";
  const std::vector<std::string> outputs = {"k.json", "k.glb", "k.anim", "k.csv"};
  std::vector<std::string> arguments = {"reduce",    input.string(),   "--rotation-tolerance",
                                        "0.5",       "--length-unit",  "cm",
                                        "--summary", summary.string(), "-q"};
  for (const std::string& output : outputs) {
    arguments.push_back("-o");
    arguments.push_back((dir / output).string());
  }
  const RunResult run = run_keyfit(arguments);
  SCOPED_TRACE(describe(run));
  ASSERT_EQ(run.exit_code, 0);
  EXPECT_NE(run.out.find("length unit:   cm (given)\n"), std::string::npos);
  EXPECT_NE(run.out.find("glTF keys:"), std::string::npos);
  const nlohmann::json s = nlohmann::json::parse(read_file(summary));
  EXPECT_EQ(s.at("settings").at("forms"), nlohmann::json::array({"euler", "quaternion"}));
  EXPECT_EQ(s.at("length_unit"), "cm");
  const std::vector<std::string> expected_keys = {"euler", "quaternion", "euler", "curves"};
  ASSERT_EQ(s.at("outputs").size(), outputs.size());
  for (std::size_t i = 0; i < outputs.size(); ++i) {
    EXPECT_EQ(s.at("outputs")[i].at("file"), (dir / outputs[i]).string());
    EXPECT_EQ(s.at("outputs")[i].at("keys"), expected_keys[i]);
  }
  EXPECT_EQ(s.at("outputs")[1].at("format"), "glTF");
  EXPECT_EQ(s.at("totals").at("keys"), key_count(dir / "k.json"));
  const nlohmann::json& q = s.at("quaternion");
  EXPECT_LE(q.at("totals").at("rotation").at("max").get<double>(), 0.5 + 1e-9);
  int track_keys = 0;
  for (const nlohmann::json& track : q.at("tracks")) track_keys += track.at("keys").get<int>();
  EXPECT_EQ(q.at("totals").at("keys"), track_keys);
  // The .glb holds those keys: its animation samplers' inputs count them (a STEP or
  // rest-pose track may be one key or left out, never more).
  const std::string glb = read_file(dir / "k.glb");
  ASSERT_GT(glb.size(), 20u);
  std::uint32_t json_length = 0;
  std::memcpy(&json_length, glb.data() + 12, 4);
  const nlohmann::json gltf = nlohmann::json::parse(glb.substr(20, json_length));
  int sampler_keys = 0;
  for (const nlohmann::json& sampler : gltf.at("animations")[0].at("samplers")) {
    sampler_keys += gltf.at("accessors")[sampler.at("input").get<int>()].at("count").get<int>();
  }
  EXPECT_LE(sampler_keys, track_keys);
  EXPECT_GT(sampler_keys, 0);
}

TEST(Cli, ReducePaperCannotWriteGltf) {
  const fs::path dir = scratch_dir();
  const fs::path input = write_sample(dir, "1", "walk.bvh");
  const RunResult run = run_keyfit({"reduce", input.string(), "--method", "paper", "-o",
                                    (dir / "k.json").string(), "-o", (dir / "k.glb").string()});
  SCOPED_TRACE(describe(run));
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("needs quaternion keys, which only the default method fits"),
            std::string::npos);
  EXPECT_EQ(listing(dir), (std::vector<std::string>{"walk.bvh"}));
}

TEST(Cli, ReduceSummaryUsageErrors) {
  const fs::path dir = scratch_dir();
  const fs::path input = dir / "good.bvh";
  write_file(input, kGoodBvh);
  const std::string keys = (dir / "k.json").string();
  expect_usage_error({"reduce", input.string(), "-o", keys, "--summary", keys});
  expect_usage_error({"reduce", input.string(), "-o", keys, "--summary", input.string()});
  expect_usage_error({"reduce", input.string(), "-o", keys, "--summary"});
  EXPECT_EQ(listing(dir), std::vector<std::string>{"good.bvh"});
  // A summary that cannot be placed fails the run before anything is written.
  const RunResult missing = run_keyfit({"reduce", input.string(), "-q", "-o", keys, "--summary",
                                        (dir / "missing" / "s.json").string()});
  EXPECT_EQ(missing.exit_code, 1);
  EXPECT_EQ(listing(dir), std::vector<std::string>{"good.bvh"});
}

// "k.json" and "./k.json" are one output (weakly_canonical alone would tell them apart).
TEST(Cli, ReduceRefusesTheSameOutputSpelledTwoWays) {
  const fs::path dir = scratch_dir();
  const fs::path input = dir / "good.bvh";
  write_file(input, kGoodBvh);
  const ScopedWorkingFolder working_folder(dir);
  expect_usage_error({"reduce", "good.bvh", "-o", "k.json", "-o", "./k.json"});
  EXPECT_EQ(listing(dir), std::vector<std::string>{"good.bvh"});
}

// ---------------------------------------------------------------------------------------
// reduce: the default method's preparation of the data (--lowpass, --lowpass-order, --despike)

// Runs `keyfit reduce input -o output` with more options, expecting success.
RunResult reduce_ok(const fs::path& input, const fs::path& output,
                    const std::vector<std::string>& options) {
  // No progress: a slow (sanitizer) build may pass its 1.5 s.
  std::vector<std::string> arguments = {"reduce",        input.string(), "-o",
                                        output.string(), "--progress",   "none"};
  arguments.insert(arguments.end(), options.begin(), options.end());
  const RunResult run = run_keyfit(arguments);
  EXPECT_EQ(run.exit_code, 0) << describe(run);
  EXPECT_EQ(run.err, "");
  return run;
}

// The fitted curves stay within the tolerances of the input low-passed as asked: the cutoff
// and the order reach the fit, and the tolerance is measured against the filtered data.
TEST(Cli, ReduceLowpassFitsTheFilteredData) {
  const fs::path dir = scratch_dir();
  const fs::path input = write_sample(dir, "1", "walk.bvh");
  Result<Clip> clip = bvh::read_file(input);
  ASSERT_TRUE(clip) << clip.error().message;
  ASSERT_DOUBLE_EQ(1 / clip->frame_time, 120);
  unwrap_rotations(*clip);
  const std::vector<std::string> tolerances = {"-q", "--rotation-tolerance", "0.5",
                                               "--translation-tolerance", "0.2"};
  auto with = [&](std::vector<std::string> more) {
    more.insert(more.begin(), tolerances.begin(), tolerances.end());
    return more;
  };
  reduce_ok(input, dir / "plain.json", tolerances);
  reduce_ok(input, dir / "lowpass.json",
            with({"--lowpass", "6", "-o", (dir / "lowpass.bvh").string()}));
  reduce_ok(input, dir / "order2.json",
            with({"--lowpass", "6", "--lowpass-order", "2", "-o", (dir / "order2.bvh").string()}));
  const std::string plain = read_file(dir / "plain.json");
  EXPECT_NE(read_file(dir / "lowpass.json"), plain);
  EXPECT_NE(read_file(dir / "order2.json"), plain);
  EXPECT_NE(read_file(dir / "order2.json"), read_file(dir / "lowpass.json"));

  for (const auto& [name, order] : {std::pair{"lowpass.bvh", 4}, std::pair{"order2.bvh", 2}}) {
    SCOPED_TRACE(name);
    Result<Clip> fitted = bvh::read_file(dir / name);
    ASSERT_TRUE(fitted) << fitted.error().message;
    ASSERT_EQ(fitted->channel_count(), clip->channel_count());
    ASSERT_EQ(fitted->frame_count, clip->frame_count);
    double filtered_away = 0;  // how far the filter moved the data
    for (int c = 0; c < clip->channel_count(); ++c) {
      Result<std::vector<double>> target = butterworth_lowpass(clip->channel(c), 6, 120, order);
      ASSERT_TRUE(target) << target.error().message;
      const double tolerance = clip->channel_kind(c) == ChannelKind::rotation ? 0.5 : 0.2;
      for (int f = 0; f < clip->frame_count; ++f) {
        ASSERT_LE(std::abs(fitted->channel(c)[f] - (*target)[f]), tolerance * (1 + 1e-9))
            << clip->channel_label(c) << " frame " << f;
        filtered_away = std::max(filtered_away, std::abs((*target)[f] - clip->channel(c)[f]));
      }
    }
    EXPECT_GT(filtered_away, 0.5);
  }
  EXPECT_EQ(listing(dir), (std::vector<std::string>{"lowpass.bvh", "lowpass.json", "order2.bvh",
                                                    "order2.json", "plain.json", "walk.bvh"}));
}

TEST(Cli, ReduceRejectsImpossibleLowpassSettings) {
  const fs::path dir = scratch_dir();
  const fs::path input = write_sample(dir, "1", "walk.bvh");  // 120 fps: Nyquist at 60 Hz
  const std::string hint = "Run 'keyfit reduce --help' for usage.\n";
  struct Case {
    std::vector<std::string> options;
    int exit_code;
    std::string err;
  };
  const std::vector<Case> cases = {
      {{"--lowpass", "0"},
       2,
       "keyfit: error: --lowpass: expected a positive number, got 0\n" + hint},
      {{"--lowpass", "-1"},
       2,
       "keyfit: error: --lowpass: expected a positive number, got -1\n" + hint},
      {{"--lowpass", "nan"},
       2,
       "keyfit: error: --lowpass: expected a positive number, got nan\n" + hint},
      {{"--lowpass", "inf"},
       2,
       "keyfit: error: --lowpass: expected a positive number, got inf\n" + hint},
      {{"--lowpass-order", "2"}, 2, "keyfit: error: --lowpass-order needs --lowpass HZ\n" + hint},
      {{"--method", "paper", "--lowpass", "6"},
       2,
       "keyfit: error: --lowpass applies to the default method, not to --method paper\n" + hint},
      {{"--method", "paper", "--despike"},
       2,
       "keyfit: error: --despike applies to the default method, not to --method paper\n" + hint},
      {{"--accuracy", "0.1"},
       2,
       "keyfit: error: --accuracy applies to --method paper, not to --method default\n" + hint},
      // Only the fit knows the frame rate: a failure of the run (1), not a usage error.
      {{"--lowpass", "100"},
       1,
       "keyfit: error: " + input.string() +
           ": Butterworth cutoff must be above 0 Hz and below the Nyquist frequency 60 Hz (half "
           "the sample rate 120 Hz), got 100 Hz\n"},
      {{"--lowpass-order", "9"},
       2,
       "keyfit: error: --lowpass-order: Value 9 not in range 1 to 8\n" + hint},
      {{"--lowpass", "6", "--lowpass-order", "0"},
       2,
       "keyfit: error: --lowpass-order: Value 0 not in range 1 to 8\n" + hint},
  };
  for (const Case& c : cases) {
    std::vector<std::string> arguments = {
        "reduce", input.string(), "-o", (dir / "k.json").string(), "-o", (dir / "f.bvh").string()};
    arguments.insert(arguments.end(), c.options.begin(), c.options.end());
    const RunResult run = run_keyfit(arguments);
    SCOPED_TRACE(describe(run));
    EXPECT_EQ(run.exit_code, c.exit_code);
    EXPECT_EQ(run.err, c.err);
    EXPECT_EQ(run.out, "");
    EXPECT_EQ(listing(dir), std::vector<std::string>{"walk.bvh"});
  }
}

// One joint turning through a sine with capture-like noise, at 120 fps, and 40 degrees added
// to Zrotation at three isolated frames.
std::string spiky_bvh() {
  GaussianNoise gaussian(3);
  auto noise = [&gaussian] { return 0.2 * gaussian(); };
  std::vector<std::vector<double>> values(3, std::vector<double>(240));
  for (int f = 0; f < 240; ++f) {
    values[0][f] = 30 * std::sin(2 * M_PI * f / 240) + noise();
    values[1][f] = 10 * std::cos(2 * M_PI * f / 200) + noise();
    values[2][f] = noise();
  }
  for (int f : {50, 120, 190}) values[0][f] += 40;
  using enum ChannelType;
  return bvh::format(testing::one_joint_clip({z_rotation, x_rotation, y_rotation}, values));
}

TEST(Cli, ReduceDespikeReplacesSingleFrameSpikes) {
  const fs::path dir = scratch_dir();
  const fs::path input = dir / "spiky.bvh";
  write_file(input, spiky_bvh());
  const RunResult plain = reduce_ok(input, dir / "plain.json", {"--rotation-tolerance", "1"});
  EXPECT_EQ(plain.out.find("despiked:"), std::string::npos);
  const RunResult despiked =
      reduce_ok(input, dir / "despiked.json", {"--rotation-tolerance", "1", "--despike"});
  EXPECT_NE(despiked.out.find("\ndespiked:      3 samples\n"), std::string::npos) << despiked.out;
  // Each spike cost the plain fit at least one key.
  EXPECT_LE(key_count(dir / "despiked.json") + 3, key_count(dir / "plain.json"));
}

TEST(Cli, ReduceDespikeFindsNoSpikesInTheSample) {
  const fs::path dir = scratch_dir();
  const fs::path input = write_sample(dir, "1", "walk.bvh");
  reduce_ok(input, dir / "plain.json", {"-q"});
  const RunResult run = reduce_ok(input, dir / "despiked.json", {"-q", "--despike"});
  EXPECT_NE(run.out.find("\ndespiked:      0 samples\n"), std::string::npos) << run.out;
  EXPECT_EQ(read_file(dir / "despiked.json"), read_file(dir / "plain.json"));
}

// ---------------------------------------------------------------------------------------
// Maya .anim and CSV, through the format registry

// Lines of a text file.
std::vector<std::string> text_lines(const fs::path& path) {
  std::vector<std::string> lines;
  const std::string text = read_file(path);
  std::size_t start = 0;
  while (start < text.size()) {
    const std::size_t end = text.find('\n', start);
    lines.push_back(text.substr(start, end - start));
    start = end == std::string::npos ? text.size() : end + 1;
  }
  return lines;
}

TEST(Cli, ConvertWritesMayaAnimAndCsv) {
  const fs::path dir = scratch_dir();
  const fs::path input = dir / "good.bvh";
  write_file(input, kGoodBvh);
  for (const char* name : {"good.anim", "good.csv"}) {
    const RunResult run =
        run_keyfit({"convert", input.string(), (dir / name).string(), "--length-unit", "cm"});
    SCOPED_TRACE(describe(run));
    EXPECT_EQ(run.exit_code, 0);
    EXPECT_EQ(run.err, "");
  }
  EXPECT_EQ(listing(dir), (std::vector<std::string>{"good.anim", "good.bvh", "good.csv"}));
  const std::vector<std::string> anim = text_lines(dir / "good.anim");
  ASSERT_GE(anim.size(), 8u);
  EXPECT_EQ(anim[0], "animVersion 1.1;");
  EXPECT_EQ(anim[2], "timeUnit pal;");  // 0.04 s per frame
  EXPECT_EQ(anim[3], "linearUnit cm;");
  EXPECT_EQ(anim[4], "angularUnit deg;");
  EXPECT_EQ(anim[5], "startTime 0;");
  EXPECT_EQ(anim[6], "endTime 3;");
  EXPECT_EQ(anim[7], "anim translate.translateX translateX Hips 0 1 0;");
  const std::string text = read_file(dir / "good.anim");
  EXPECT_NE(text.find("    1 1.5 linear linear 1 0 0;\n"), std::string::npos);
  EXPECT_NE(text.find("anim rotate.rotateY rotateY Spine 1 1 2;"), std::string::npos);
  EXPECT_NE(text.find("anim Spine_End 2 0 0;"), std::string::npos);
  EXPECT_EQ(text_lines(dir / "good.csv"),
            (std::vector<std::string>{
                "frame,time,Hips.Xposition,Hips.Yposition,Hips.Zposition,Hips.Zrotation,"
                "Hips.Xrotation,Hips.Yrotation,Spine.Zrotation,Spine.Xrotation,Spine.Yrotation",
                "0,0,1,2,3,10,20,30,-5,0,5", "1,0.04,1.5,2,3,11,21,31,-4,0,6",
                "2,0.08,2,2,3,12,22,32,-3,0,7", "3,0.12,2.5,2,3,13,23,33,-2,0,8"}));
}

TEST(Cli, ReduceWritesMayaAnimKeysAndCsvCurves) {
  const fs::path dir = scratch_dir();
  const fs::path input = write_sample(dir, "1", "walk.bvh");
  const fs::path anim = dir / "k.anim";
  const fs::path csv = dir / "k.csv";
  for (const char* curve : {"weighted", "hermite"}) {
    const RunResult run = run_keyfit({"reduce", input.string(), "-q", "-o", anim.string(), "-o",
                                      csv.string(), "--curve", curve});
    SCOPED_TRACE(describe(run));
    ASSERT_EQ(run.exit_code, 0);
    EXPECT_EQ(run.err, "");
    EXPECT_EQ(listing(dir), (std::vector<std::string>{"k.anim", "k.csv", "walk.bvh"}));
    Result<Clip> original = bvh::read_file(input);
    ASSERT_TRUE(original) << original.error().message;
    const std::string keys = read_file(anim);
    EXPECT_EQ(keys.rfind("animVersion 1.1;\n", 0), 0u);
    EXPECT_NE(keys.find(" fixed fixed 0 0 0 "), std::string::npos);  // keys, not samples
    EXPECT_NE(keys.find(std::string("  weighted ") + (curve[0] == 'w' ? "1" : "0") + ";"),
              std::string::npos);
    EXPECT_EQ(text_lines(csv).size(), static_cast<std::size_t>(original->frame_count) + 1);
    fs::remove(anim);
    fs::remove(csv);
  }
}

// A rate Maya has no time unit for fails the run naming the rate, and leaves no output, not
// even the outputs before it.
TEST(Cli, MayaAnimAtARateMayaCannotRepresentLeavesNoOutputs) {
  const fs::path dir = scratch_dir();
  const fs::path input = dir / "odd.bvh";
  write_file(input, good_bvh_with("Frame Time: 0.04", "Frame Time: 0.027"));
  const fs::path anim = dir / "odd.anim";
  const RunResult convert = run_keyfit({"convert", input.string(), anim.string()});
  EXPECT_EQ(convert.exit_code, 1) << describe(convert);
  EXPECT_EQ(convert.err.rfind("keyfit: error: " + anim.string() +
                                  ": not written: Maya has no time unit for 37.037 fps "
                                  "(frame time 0.027 s)",
                              0),
            0u)
      << convert.err;
  const RunResult reduce =
      run_keyfit({"reduce", input.string(), "-q", "-o", (dir / "k.json").string(), "-o",
                  (dir / "k.csv").string(), "-o", anim.string()});
  EXPECT_EQ(reduce.exit_code, 1) << describe(reduce);
  EXPECT_NE(reduce.err.find("Maya has no time unit for 37.037 fps"), std::string::npos);
  EXPECT_EQ(listing(dir), std::vector<std::string>{"odd.bvh"});
}

}  // namespace
}  // namespace keyfit
