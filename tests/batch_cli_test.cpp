// Batch mode of `keyfit reduce` (several inputs, folders, -o OUTDIR/), run as a user would:
// mirrored outputs, several formats, a bad file that fails alone, --skip-existing, --shard,
// --jobs, settings files, the batch summary and the usage errors.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "test_support.h"

namespace keyfit {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using testing::describe;
using testing::read_file;
using testing::run_keyfit;
using testing::RunResult;
using testing::scratch_dir;
using testing::write_file;

// A generated walk of `seconds` at 30 fps, different for every seed.
void sample(const fs::path& path, int seed, int seconds = 1) {
  fs::create_directories(path.parent_path());
  const RunResult run = run_keyfit({"sample", path.string(), "--seed", std::to_string(seed),
                                    "--duration", std::to_string(seconds), "--fps", "30"});
  ASSERT_EQ(run.exit_code, 0) << describe(run);
}

// A BVH whose frame 1 lacks its last value: it reads as an error at 20:22.
constexpr std::string_view kShortFrameBvh =
    "HIERARCHY\nROOT Hips\n{\n\tOFFSET 0 0 0\n"
    "\tCHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
    "\tJOINT Spine\n\t{\n\t\tOFFSET 0 10 0\n\t\tCHANNELS 3 Zrotation Xrotation Yrotation\n"
    "\t\tEnd Site\n\t\t{\n\t\t\tOFFSET 0 5 0\n\t\t}\n\t}\n}\n"
    "MOTION\nFrames: 4\nFrame Time: 0.04\n"
    "1 2 3 10 20 30 -5 0 5\n1.5 2 3 11 21 31 -4 0\n2 2 3 12 22 32 -3 0 7\n"
    "2.5 2 3 13 23 33 -2 0 8\n";

// Every regular file under `dir` (relative path -> bytes), hidden ones included.
std::map<std::string, std::string> tree(const fs::path& dir) {
  std::map<std::string, std::string> files;
  for (const auto& entry : fs::recursive_directory_iterator(dir)) {
    if (entry.is_regular_file()) {
      files[entry.path().lexically_relative(dir).generic_string()] = read_file(entry.path());
    }
  }
  return files;
}

std::vector<std::string> names(const std::map<std::string, std::string>& files) {
  std::vector<std::string> out;
  for (const auto& [name, bytes] : files) out.push_back(name);
  return out;
}

// A library of five walks: two at the top, two in sub/, one in sub/deeper/.
fs::path library(const fs::path& dir) {
  const fs::path lib = dir / "lib";
  sample(lib / "a.bvh", 1);
  sample(lib / "b.bvh", 2, 2);
  sample(lib / "sub" / "c.bvh", 3);
  sample(lib / "sub" / "d.bvh", 4, 3);
  sample(lib / "sub" / "deeper" / "e.bvh", 5);
  return lib;
}

const json* entry_for(const json& summary, const std::string& suffix) {
  for (const json& file : summary["files"]) {
    if (file["input"].get<std::string>().ends_with(suffix)) return &file;
  }
  return nullptr;
}

TEST(BatchCli, FolderMirroredUnderOutdirInEveryFormat) {
  const fs::path dir = scratch_dir();
  const fs::path lib = library(dir);
  const fs::path out = dir / "out";
  const RunResult run = run_keyfit({"reduce", lib.string(), "-o", out.string() + "/", "--format",
                                    "json,glb,bvh", "--jobs", "2", "-q"});
  ASSERT_EQ(run.exit_code, 0) << describe(run);
  EXPECT_EQ(run.err, "");  // -q: no progress
  std::vector<std::string> expected;
  for (const char* stem : {"a", "b", "sub/c", "sub/d", "sub/deeper/e"}) {
    for (const char* extension : {".bvh", ".glb", ".json"}) {
      expected.push_back(std::string(stem) + extension);
    }
  }
  std::sort(expected.begin(), expected.end());
  EXPECT_EQ(names(tree(out)), expected);
  // The final table names every file, and the totals line counts them.
  for (const char* name : {"a.bvh", "b.bvh", "c.bvh", "d.bvh", "e.bvh"}) {
    EXPECT_NE(run.out.find(name), std::string::npos) << name;
  }
  EXPECT_NE(run.out.find("files: 5 (5 ok, 0 failed, 0 skipped)"), std::string::npos) << run.out;
  // A batch output is what a single run writes for that file.
  const fs::path single = dir / "single.json";
  const RunResult one =
      run_keyfit({"reduce", (lib / "sub" / "c.bvh").string(), "-o", single.string(), "-q"});
  ASSERT_EQ(one.exit_code, 0) << describe(one);
  EXPECT_EQ(read_file(single), read_file(out / "sub" / "c.json"));
}

// OUTDIR inside the input folder: a second run does not take the first one's BVH outputs for
// inputs (nor write OUTDIR/out/...), and writes the same files.
TEST(BatchCli, OutdirInsideAnInputFolderIsNotSearched) {
  const fs::path dir = scratch_dir();
  const fs::path lib = dir / "lib";
  sample(lib / "a.bvh", 1);
  sample(lib / "sub" / "b.bvh", 2);
  const std::vector<std::string> arguments = {
      "reduce", lib.string(), "-o", (lib / "out").string() + "/", "--format", "bvh", "-q"};
  for (int run_index = 0; run_index < 2; ++run_index) {
    const RunResult run = run_keyfit(arguments);
    ASSERT_EQ(run.exit_code, 0) << describe(run);
    EXPECT_NE(run.out.find("files: 2 (2 ok"), std::string::npos) << run.out;
  }
  EXPECT_EQ(names(tree(lib / "out")), (std::vector<std::string>{"a.bvh", "sub/b.bvh"}));
}

TEST(BatchCli, BadFileFailsAloneAndTheBatchExitsWithOne) {
  const fs::path dir = scratch_dir();
  const fs::path lib = dir / "lib";
  sample(lib / "good1.bvh", 1);
  sample(lib / "sub" / "good2.bvh", 2);
  write_file(lib / "bad.bvh", kShortFrameBvh);
  const fs::path out = dir / "out";
  const fs::path summary = dir / "batch.json";
  const RunResult run = run_keyfit({"reduce", lib.string(), "-o", out.string() + "/", "--jobs", "2",
                                    "--summary", summary.string()});
  SCOPED_TRACE(describe(run));
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_TRUE(fs::exists(out / "good1.json"));
  EXPECT_TRUE(fs::exists(out / "sub" / "good2.json"));
  EXPECT_FALSE(fs::exists(out / "bad.json"));
  // The table names the bad file with the reader's message; stderr has plain progress lines.
  EXPECT_NE(run.out.find("failed   " + (lib / "bad.bvh").string() + ":20:22"), std::string::npos);
  EXPECT_NE(run.out.find("files: 3 (2 ok, 1 failed, 0 skipped)"), std::string::npos);
  EXPECT_NE(run.err.find("keyfit: [3/3] "), std::string::npos);
  EXPECT_NE(run.err.find("bad.bvh: failed: "), std::string::npos);
  const json document = json::parse(read_file(summary));
  EXPECT_EQ(document["format"], "keyfit.batch");
  EXPECT_EQ(document["version"], 1);
  EXPECT_EQ(document["totals"]["files"], 3);
  EXPECT_EQ(document["totals"]["failed"], 1);
  EXPECT_EQ(document["totals"]["ok"], 2);
  const json* bad = entry_for(document, "bad.bvh");
  ASSERT_NE(bad, nullptr);
  EXPECT_EQ((*bad)["status"], "failed");
  EXPECT_NE((*bad)["error"].get<std::string>().find("bad.bvh:20:22"), std::string::npos);
  const json* good = entry_for(document, "good2.bvh");
  ASSERT_NE(good, nullptr);
  EXPECT_EQ((*good)["status"], "ok");
  EXPECT_EQ((*good)["outputs"][0], (out / "sub" / "good2.json").string());
  EXPECT_EQ((*good)["frames"], 30);
  EXPECT_EQ((*good)["keys"], (*good)["summary"]["totals"]["keys"]);
  EXPECT_GT((*good)["keys"].get<int>(), 0);
  EXPECT_GT((*good)["peak_memory_kib"].get<long>(), 1000);
  EXPECT_TRUE((*good)["error"].is_null());
}

TEST(BatchCli, FilesGivenDirectlyGoUnderTheirNames) {
  const fs::path dir = scratch_dir();
  sample(dir / "x" / "walk.bvh", 1);
  sample(dir / "y" / "run.bvh", 2);
  const fs::path out = dir / "out";
  fs::create_directories(out);  // an existing folder needs no trailing '/'
  const RunResult run =
      run_keyfit({"reduce", (dir / "x" / "walk.bvh").string(), (dir / "y" / "run.bvh").string(),
                  "-o", out.string(), "--format", "anim", "-q"});
  ASSERT_EQ(run.exit_code, 0) << describe(run);
  EXPECT_EQ(names(tree(out)), (std::vector<std::string>{"run.anim", "walk.anim"}));
}

TEST(BatchCli, SkipExistingLeavesCompleteOutputsAndRedoesTheRest) {
  const fs::path dir = scratch_dir();
  const fs::path lib = library(dir);
  const fs::path out = dir / "out";
  const std::vector<std::string> arguments = {"reduce",   lib.string(), "-o", out.string() + "/",
                                              "--format", "json,csv",   "-q"};
  ASSERT_EQ(run_keyfit(arguments).exit_code, 0);
  const std::map<std::string, std::string> first = tree(out);
  // a's outputs are marked, so that a rewrite would show; c lost one of its two outputs.
  write_file(out / "a.json", "left alone");
  const fs::file_time_type a_time = fs::last_write_time(out / "a.json");
  fs::remove(out / "sub" / "c.csv");
  std::vector<std::string> again = arguments;
  again.push_back("--skip-existing");
  const RunResult run = run_keyfit(again);
  ASSERT_EQ(run.exit_code, 0) << describe(run);
  EXPECT_EQ(read_file(out / "a.json"), "left alone");
  EXPECT_EQ(fs::last_write_time(out / "a.json"), a_time);
  std::map<std::string, std::string> second = tree(out);
  second["a.json"] = first.at("a.json");
  EXPECT_EQ(second, first);  // c.csv is back, byte for byte
  EXPECT_NE(run.out.find("files: 5 (1 ok, 0 failed, 4 skipped)"), std::string::npos) << run.out;
}

TEST(BatchCli, ShardsAsSeparateProcessesWriteExactlyWhatOneRunWrites) {
  const fs::path dir = scratch_dir();
  const fs::path lib = library(dir);
  sample(lib / "sub" / "f.bvh", 6, 2);
  sample(lib / "g.bvh", 7);
  const fs::path whole = dir / "whole";
  const RunResult one = run_keyfit(
      {"reduce", lib.string(), "-o", whole.string() + "/", "--format", "json,glb,bvh", "-q"});
  ASSERT_EQ(one.exit_code, 0) << describe(one);
  const fs::path sharded = dir / "sharded";
  int files = 0;
  for (int shard = 0; shard < 3; ++shard) {
    const fs::path summary = dir / ("shard" + std::to_string(shard) + ".json");
    const RunResult part = run_keyfit(
        {"reduce", lib.string(), "-o", sharded.string() + "/", "--format", "json,glb,bvh", "-q",
         "--shard", std::to_string(shard) + "/3", "--summary", summary.string(), "--jobs", "1"});
    ASSERT_EQ(part.exit_code, 0) << describe(part);
    const json document = json::parse(read_file(summary));
    // 7 inputs in sorted order: shard 0 takes 0, 3, 6; shard 1 takes 1, 4; shard 2 takes 2, 5.
    EXPECT_EQ(document["totals"]["files"], shard == 0 ? 3 : 2);
    files += document["totals"]["files"].get<int>();
  }
  EXPECT_EQ(files, 7);
  const std::map<std::string, std::string> expected = tree(whole);
  EXPECT_EQ(expected.size(), 21u);
  EXPECT_EQ(tree(sharded), expected);
}

TEST(BatchCli, OneJobAndTwoJobsWriteTheSameBytes) {
  const fs::path dir = scratch_dir();
  const fs::path lib = library(dir);
  for (const char* jobs : {"1", "2"}) {
    const RunResult run = run_keyfit({"reduce", lib.string(), "-o", (dir / jobs).string() + "/",
                                      "--format", "json,gltf", "--jobs", jobs, "-q"});
    ASSERT_EQ(run.exit_code, 0) << describe(run);
  }
  const std::map<std::string, std::string> one = tree(dir / "1");
  EXPECT_EQ(one.size(), 15u);  // .json, .gltf and its .bin for 5 inputs
  EXPECT_EQ(tree(dir / "2"), one);
}

TEST(BatchCli, SettingsFileBesideAnInputWinsOverTheCommand) {
  const fs::path dir = scratch_dir();
  const fs::path lib = dir / "lib";
  sample(lib / "a.bvh", 1);
  sample(lib / "b.bvh", 2);
  sample(lib / "sub" / "c.bvh", 3);
  sample(lib / "sub" / "d.bvh", 4);
  write_file(lib / "b.keyfit-settings.json", R"({"rotation-tolerance": 2.5, "despike": true})");
  write_file(lib / "sub" / "keyfit-settings.json", R"({"translation-tolerance": 0.3})");
  write_file(lib / "sub" / "d.keyfit-settings.json", R"({"rotation-tolrance": 1})");
  const fs::path command_settings = dir / "all.json";
  write_file(command_settings, R"({"rotation-tolerance": 9, "translation-tolerance": 0.7})");
  const fs::path summary = dir / "batch.json";
  const RunResult run = run_keyfit({"reduce", lib.string(), "-o", (dir / "out").string() + "/",
                                    "--settings", command_settings.string(), "--rotation-tolerance",
                                    "0.5", "--summary", summary.string(), "-q"});
  SCOPED_TRACE(describe(run));
  EXPECT_EQ(run.exit_code, 1);  // d's settings file has an unknown key
  const json document = json::parse(read_file(summary));
  const auto settings = [&](const char* name) {
    const json* file = entry_for(document, name);
    EXPECT_NE(file, nullptr) << name;
    return file ? (*file)["summary"]["settings"] : json();
  };
  // a: the command line over --settings; b: its own file over both; c: its folder's file.
  EXPECT_EQ(settings("a.bvh")["rotation_tolerance"], 0.5);
  EXPECT_EQ(settings("a.bvh")["translation_tolerance"], 0.7);
  EXPECT_EQ(settings("a.bvh")["despike"], false);
  EXPECT_EQ(settings("b.bvh")["rotation_tolerance"], 2.5);
  EXPECT_EQ(settings("b.bvh")["despike"], true);
  EXPECT_EQ(settings("c.bvh")["rotation_tolerance"], 0.5);
  EXPECT_EQ(settings("c.bvh")["translation_tolerance"], 0.3);
  const json* d = entry_for(document, "d.bvh");
  ASSERT_NE(d, nullptr);
  EXPECT_EQ((*d)["status"], "failed");
  EXPECT_EQ((*d)["error"], (lib / "sub" / "d.keyfit-settings.json").string() +
                               ": \"rotation-tolrance\" is not an option a settings file can set");
  EXPECT_FALSE(fs::exists(dir / "out" / "sub" / "d.json"));
}

TEST(BatchCli, MarkersOnlyInputSkipsFormatsThatNeedASkeleton) {
  KEYFIT_REQUIRE_MOCAP("c3d");
  const std::vector<fs::path> c3d = testing::mocap_files("c3d", ".c3d");
  ASSERT_FALSE(c3d.empty());
  const fs::path dir = scratch_dir();
  sample(dir / "walk.bvh", 1);
  const fs::path out = dir / "out";
  const fs::path summary = dir / "batch.json";
  const RunResult run =
      run_keyfit({"reduce", (dir / "walk.bvh").string(), c3d.front().string(), "-o",
                  out.string() + "/", "--format", "glb,json", "--summary", summary.string(), "-q"});
  ASSERT_EQ(run.exit_code, 0) << describe(run);
  const std::string stem = c3d.front().stem().string();
  EXPECT_EQ(names(tree(out)), (std::vector<std::string>{stem + ".json", "walk.glb", "walk.json"}));
  EXPECT_NE(run.out.find("not written as glTF: glTF needs a skeleton; C3D holds markers only"),
            std::string::npos);
  const json document = json::parse(read_file(summary));
  const json* markers = entry_for(document, c3d.front().filename().string());
  ASSERT_NE(markers, nullptr);
  EXPECT_EQ((*markers)["not_written"][0]["format"], "glTF");
  EXPECT_GT((*markers)["keys"].get<int>(), 0);
  EXPECT_EQ((*markers)["keys"], (*markers)["summary"]["markers"]["totals"]["keys"]);
  EXPECT_EQ((*markers)["length_max"], (*markers)["summary"]["markers"]["totals"]["max"]);
  EXPECT_TRUE((*markers)["rotation_max"].is_null());
}

// CMU's cmu_charleston1.amc and cmu_charleston2.amc share cmu_charleston.asf: a settings file
// in their folder names it, relative to itself, and the batch runs from another folder.
TEST(BatchCli, SettingsFileNamesASharedSkeletonBesideIt) {
  KEYFIT_REQUIRE_MOCAP("asf-amc");
  const fs::path dir = scratch_dir();
  const fs::path amc = dir / "amc";
  fs::create_directories(amc);
  for (const char* name : {"cmu_charleston.asf", "cmu_charleston1.amc", "cmu_charleston2.amc"}) {
    fs::copy_file(testing::mocap_dir("asf-amc") / name, amc / name);
  }
  const fs::path out = dir / "out";
  const RunResult without = run_keyfit({"reduce", amc.string(), "-o", out.string() + "/", "-q"});
  EXPECT_EQ(without.exit_code, 1) << describe(without);
  EXPECT_NE(without.out.find("no skeleton file given and none beside it"), std::string::npos);
  write_file(amc / "keyfit-settings.json", R"({"skeleton": "cmu_charleston.asf"})");
  const RunResult with = run_keyfit({"reduce", amc.string(), "-o", out.string() + "/", "-q"});
  ASSERT_EQ(with.exit_code, 0) << describe(with);
  EXPECT_EQ(names(tree(out)),
            (std::vector<std::string>{"cmu_charleston1.json", "cmu_charleston2.json"}));
}

// A usage error: status 2, the error on standard error, nothing written.
void expect_usage_error(const std::vector<std::string>& arguments, const std::string& message,
                        const fs::path& out) {
  const RunResult run = run_keyfit(arguments);
  SCOPED_TRACE(describe(run));
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("keyfit: error: " + message), std::string::npos);
  EXPECT_EQ(run.out, "");
  EXPECT_FALSE(fs::exists(out));
}

TEST(BatchCli, UsageErrorsBeforeAnythingRuns) {
  const fs::path dir = scratch_dir();
  sample(dir / "x" / "walk.bvh", 1);
  sample(dir / "y" / "walk.bvh", 2);
  const std::string x = (dir / "x" / "walk.bvh").string();
  const std::string y = (dir / "y" / "walk.bvh").string();
  const fs::path out = dir / "out";
  const std::string outdir = out.string() + "/";
  expect_usage_error({"reduce", x, y, "-o", outdir},
                     x + " and " + y + " would both write " + outdir + "walk.json", out);
  for (const char* shard : {"3/3", "1", "a/2", "-1/2", "0/0", "1/2x"}) {
    expect_usage_error({"reduce", x, "-o", outdir, "--shard", shard},
                       std::string("--shard: expected I/N with 0 <= I < N"), out);
  }
  expect_usage_error({"reduce", x, "-o", outdir, "--format", "txt"}, "--format txt: not an", out);
  expect_usage_error({"reduce", x, "-o", outdir, "--format", "json,json"},
                     "--format names keyfit keys twice", out);
  expect_usage_error({"reduce", x, "-o", outdir, "--format", "glb", "--method", "paper"},
                     "--format glb: glTF needs quaternion keys", out);
  expect_usage_error({"reduce", x, y, "-o", (dir / "k.json").string()},
                     "-o " + (dir / "k.json").string() + ": with several inputs or a folder", out);
  sample(dir / "z.bvh", 3);
  expect_usage_error(
      {"reduce", x, (dir / "z.bvh").string(), "-o", outdir, "-o", (dir / "k.json").string()},
      "a batch (several inputs, or a folder) writes into one folder", out);
  expect_usage_error({"reduce", x, "-o", outdir, "--report", (dir / "r.html").string()},
                     "--report applies to a single run", out);
  // Batch options in a single run.
  for (const std::vector<std::string>& option : {std::vector<std::string>{"--format", "json"},
                                                 {"--jobs", "2"},
                                                 {"--skip-existing"},
                                                 {"--shard", "0/2"},
                                                 {"--settings", "s.json"}}) {
    std::vector<std::string> arguments = {"reduce", x, "-o", (dir / "k.json").string()};
    arguments.insert(arguments.end(), option.begin(), option.end());
    expect_usage_error(arguments, option.front() + " applies to batch runs", dir / "k.json");
  }
  // An input folder as the output folder of key files given as inputs would overwrite them.
  fs::create_directories(dir / "keys");
  write_file(dir / "keys" / "k.json", "{}");
  expect_usage_error(
      {"reduce", (dir / "keys" / "k.json").string(), x, "-o", (dir / "keys").string()},
      "output " + (dir / "keys" / "k.json").string() + " is an input file",
      dir / "keys" / "walk.json");
}

TEST(BatchCli, MissingInputOrEmptyFolderFailsWithOne) {
  const fs::path dir = scratch_dir();
  fs::create_directories(dir / "empty");
  write_file(dir / "empty" / "notes.txt", "no captures here");
  for (const auto& [input, message] :
       {std::pair<std::string, std::string>{(dir / "nope").string(), ": no such file or folder"},
        {(dir / "empty").string(), ": no capture file in this folder"}}) {
    const RunResult run = run_keyfit({"reduce", input, "-o", (dir / "out").string() + "/"});
    SCOPED_TRACE(describe(run));
    EXPECT_EQ(run.exit_code, 1);
    EXPECT_EQ(run.err.rfind("keyfit: error: " + input + message, 0), 0u);
    EXPECT_FALSE(fs::exists(dir / "out"));
  }
}

// What fails every file fails the batch before anything runs: a bad --settings file, a
// summary whose folder does not exist.
TEST(BatchCli, CommandWideFailuresStopTheBatchBeforeItRuns) {
  const fs::path dir = scratch_dir();
  sample(dir / "lib" / "a.bvh", 1);
  const fs::path out = dir / "out";
  write_file(dir / "bad.json", R"({"rotation-tolerance": "x", "keys": 3, "despike": 1})");
  write_file(dir / "notjson.json", "[1, 2]");
  for (const auto& [arguments, message] :
       std::vector<std::pair<std::vector<std::string>, std::string>>{
           {{"--settings", (dir / "missing.json").string()}, (dir / "missing.json").string()},
           {{"--settings", (dir / "notjson.json").string()},
            (dir / "notjson.json").string() +
                ": a settings file is a JSON object of option names and values"},
           {{"--settings", (dir / "bad.json").string()},
            (dir / "bad.json").string() + ": \"despike\": expected true or false (it is a flag)"},
           {{"--summary", (dir / "nowhere" / "b.json").string()},
            (dir / "nowhere" / "b.json").string() + ": cannot create the summary"}}) {
    std::vector<std::string> command = {"reduce", (dir / "lib").string(), "-o", out.string() + "/"};
    command.insert(command.end(), arguments.begin(), arguments.end());
    const RunResult run = run_keyfit(command);
    SCOPED_TRACE(describe(run));
    EXPECT_EQ(run.exit_code, 1);
    EXPECT_EQ(run.err.rfind("keyfit: error: " + message, 0), 0u);
    EXPECT_EQ(run.out, "");
    EXPECT_FALSE(fs::exists(out));
  }
}

}  // namespace
}  // namespace keyfit
