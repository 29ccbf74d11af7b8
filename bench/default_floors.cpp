// The automatic tolerance's floors on every shared capture: keys and errors (per channel kind
// and world space) with the default settings under two sets of floors, to choose the default
// (issue 13, "A default users expect"; figures in bench/README.md).
//
// Run: build/bench/keyfit_default_floors [--mocap DIR] [--old-rotation 0.05]
//        [--old-translation 0.01] [--new-rotation R] [--new-translation-share S] [--markdown]
// New floors default to the library's. World errors (markers' errors for marker clips) are in
// thousandths of the body's size (body_size, marker_cloud_size).
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "keyfit/io/formats.h"
#include "keyfit/kinematics.h"
#include "keyfit/reduce.h"

namespace fs = std::filesystem;

namespace keyfit {
namespace {

struct Floors {
  double rotation = 0.05;
  std::optional<double> translation;        // length units; unset: the library's default
  std::optional<double> translation_share;  // of the body's size
};

// The .asf beside an .amc: the same stem, else the one whose stem begins the .amc's
// (cmu_charleston.asf for cmu_charleston1.amc).
std::optional<fs::path> skeleton_for(const fs::path& amc) {
  for (const auto& entry : fs::directory_iterator(amc.parent_path())) {
    if (entry.path().extension() != ".asf") continue;
    if (amc.stem().string().starts_with(entry.path().stem().string())) return entry.path();
  }
  return std::nullopt;
}

std::vector<fs::path> shared_files(const fs::path& mocap) {
  std::vector<fs::path> files;
  for (const char* folder : {"bvh", "asf-amc", "c3d"}) {
    if (!fs::is_directory(mocap / folder)) continue;
    for (const auto& entry : fs::directory_iterator(mocap / folder)) {
      const std::string ext = entry.path().extension().string();
      if (ext == ".bvh" || ext == ".amc" || ext == ".c3d") files.push_back(entry.path());
    }
  }
  std::sort(files.begin(), files.end());
  return files;
}

struct Row {
  long long samples = 0;
  int keys = 0;
  double rotation_max = 0, translation_max = 0, world_max = 0, world_rms = 0, marker_max = 0;
  double body = 0;
};

Result<Row> measure(const Clip& clip, const Floors& floors) {
  ReduceSettings settings;
  settings.automatic.rotation_floor = floors.rotation;
  if (floors.translation) settings.automatic.translation_floor = *floors.translation;
  if (floors.translation_share)
    settings.automatic.translation_floor_share = *floors.translation_share;
  Result<Reduction> done = reduce(clip, settings);
  if (!done) return done.error();
  Row row;
  row.samples = done->total.samples;
  row.keys = done->total.keys;
  row.rotation_max = done->rotation.max;
  row.translation_max = done->translation.max;
  row.world_max = done->max_joint_error;
  double squares = 0;
  for (const JointError& joint : done->joints) squares += joint.rms * joint.rms;
  row.world_rms =
      done->joints.empty() ? 0 : std::sqrt(squares / static_cast<double>(done->joints.size()));
  row.marker_max = done->marker.max;
  row.body = clip.skeleton.joints.empty() ? marker_cloud_size(clip) : body_size(clip.skeleton);
  if (clip.skeleton.joints.empty()) row.world_max = done->marker.max;  // markers: their error
  if (clip.skeleton.joints.empty()) row.world_rms = done->marker.rms;
  return row;
}

void print(const char* name, const Row& a, const Row& b) {
  const auto share = [](const Row& r) {
    return r.samples ? 100.0 * r.keys / static_cast<double>(r.samples) : 0.0;
  };
  // World errors as shares of the body, in thousandths (0.175 cm for a 175 cm body).
  const auto permille = [](const Row& r, double error) {
    return r.body > 0 ? 1000.0 * error / r.body : 0.0;
  };
  std::printf(
      "| %s | %.0f | %d (%.1f%%) | %d (%.1f%%) | %.3f / %.3f | %.2f / %.2f | %.2f / %.2f |\n", name,
      a.body, a.keys, share(a), b.keys, share(b), a.rotation_max, b.rotation_max,
      permille(a, a.world_max), permille(b, b.world_max), permille(a, a.world_rms),
      permille(b, b.world_rms));
}

}  // namespace
}  // namespace keyfit

int main(int argc, char** argv) {
  using namespace keyfit;
  CLI::App app{"keyfit's automatic tolerance floors, old against new, on every shared capture"};
  std::string mocap = KEYFIT_MOCAP_DIR;
  Floors old_floors;  // before issue 13
  old_floors.translation = 0.01;
  Floors new_floors;
  new_floors.rotation = AutomaticTolerance{}.rotation_floor;
  app.add_option("--mocap", mocap, "The shared captures' folder");
  app.add_option("--old-rotation", old_floors.rotation, "Old rotation floor, degrees");
  app.add_option("--old-translation", old_floors.translation, "Old translation floor, units");
  app.add_option("--new-rotation", new_floors.rotation, "New rotation floor, degrees");
  app.add_option("--new-translation", new_floors.translation,
                 "New translation floor, units (unset: the library's default)");
  app.add_option("--new-translation-share", new_floors.translation_share,
                 "New translation floor, a share of the body's size");
  CLI11_PARSE(app, argc, argv);
  std::printf(
      "| file | body | keys old | keys new | max rot. error deg old / new | max world "
      "error, 0.1%% body, old / new | world RMS, 0.1%% body, old / new "
      "|\n|---|---|---|---|---|---|---|\n");
  for (const fs::path& path : shared_files(mocap)) {
    ReadOptions options;
    if (path.extension() == ".amc") options.skeleton = skeleton_for(path);
    Result<Clip> clip = read_clip(path, options);
    if (!clip) {
      std::fprintf(stderr, "%s\n", clip.error().message.c_str());
      continue;
    }
    clip->warnings.clear();
    Result<Row> a = measure(*clip, old_floors);
    Result<Row> b = measure(*clip, new_floors);
    if (!a || !b) {
      std::fprintf(stderr, "%s: %s\n", path.c_str(), (!a ? a : b).error().message.c_str());
      continue;
    }
    print(path.filename().c_str(), *a, *b);
    std::fflush(stdout);
  }
  return 0;
}
