// Reduces the BVH file named on the command line (the built-in sample when none is given)
// with keyfit's default method and prints the summary of the run.
//   reduce_summary [FILE.bvh] [ROTATION_TOLERANCE_DEGREES]
#include <keyfit/io/formats.h>
#include <keyfit/io/summary_json.h>
#include <keyfit/reduce.h>
#include <keyfit/sample.h>

#include <cstdio>
#include <string>

int main(int argc, char** argv) {
  const std::string input = argc > 1 ? argv[1] : "(built-in sample)";
  keyfit::Clip clip;
  if (argc > 1) {
    keyfit::Result<keyfit::Clip> read = keyfit::read_clip(input);
    if (!read) {
      std::fprintf(stderr, "error: %s\n", read.error().message.c_str());
      return 1;
    }
    clip = std::move(*read);
  } else {
    clip = keyfit::make_sample_clip();
  }

  keyfit::ReduceSettings settings;  // automatic tolerance unless one is given
  if (argc > 2) settings.bounds.rotation = std::stod(argv[2]);
  const keyfit::Result<keyfit::Reduction> done = keyfit::reduce(clip, settings);
  if (!done) {
    std::fprintf(stderr, "error: %s: %s\n", input.c_str(), done.error().message.c_str());
    return 1;
  }
  const keyfit::Reduction& reduction = *done;
  std::printf("%s: %d channels, %d frames\n", input.c_str(), reduction.total.channels,
              reduction.target.frame_count);
  std::printf("keys: %d of %lld samples (%.2f%%)\n", reduction.total.keys, reduction.total.samples,
              100.0 * reduction.total.keys / reduction.total.samples);
  std::printf("rotation: rms %.4g deg, max %.4g deg\n", reduction.rotation.rms,
              reduction.rotation.max);
  std::printf("translation: rms %.4g, max %.4g\n", reduction.translation.rms,
              reduction.translation.max);
  std::printf("worst joint: %.4g length units\n", reduction.max_joint_error);
  // The same figures for scripts: the summary format of `keyfit reduce --summary`.
  std::fputs(keyfit::summary_json::format(reduction, input).c_str(), stdout);
  return 0;
}
