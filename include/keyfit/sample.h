// The built-in sample: a procedurally generated full-body walk, so that keyfit can be tried and
// tested without any capture file.
//
// A 21-joint humanoid (plus 5 end sites) about 175 cm tall, in centimetres, Y up, facing +Z at
// the start, its left along +X, rest pose a T-pose. The root (Hips) has Xposition Yposition
// Zposition Zrotation Xrotation Yrotation; every other joint has Zrotation Xrotation Yrotation.
//
// The timeline (for the default 10 s): stand still for 1 s, speed up over 1.5 s into a walk of
// 1.3 m/s at 1.1 s per gait cycle, turn 90 degrees to the left in the middle, slow down until
// the body stops 2 s before the end, close the feet, stand still for the last second. Shorter
// clips scale these spans down. Every motion is C2 (smoothstep blends, periodic gait terms),
// and the still spans are exactly constant before the jitter.
//
// The feet follow planted footprints (heel strike, roll over the heel, flat foot, heel rise
// over the toe joint, swing) and the legs reach them by inverse kinematics, so the stance foot
// does not slide and the soles stay on or above the floor (y = 0). The hips ride as high as
// both legs allow, which gives the vertical bob of walking. Pelvis rotation, tilt and sway,
// the counter-rotating chest, swinging arms with bending elbows and a head that stays level
// and looks into the turn are added on top.
//
// Jitter is Gaussian white noise from std::mt19937_64 and a Box-Muller transform written here
// (std::normal_distribution differs between standard libraries), so the same options give the
// same samples with every compiler, up to the last bits of the platform's sin/cos/exp/log.
#pragma once

#include <cstdint>
#include <vector>

#include "keyfit/clip.h"
#include "keyfit/contacts.h"
#include "keyfit/result.h"

namespace keyfit {

struct SampleOptions {
  // Length of the clip. The still spans take 10% of it at each end (at most 1 s each), the
  // speed changes 15% each (at most 1.5 s). Default: 10. Unit: seconds. Range: > 0.
  double duration_seconds = 10.0;

  // Sampling rate; the clip has round(duration_seconds * frames_per_second) frames.
  // Default: 120. Unit: frames per second. Range: > 0, at most 1,000,000 frames in all.
  double frames_per_second = 120.0;

  // Standard deviation of the noise added to every rotation sample. Default: 0.25.
  // Unit: degrees. Range: >= 0 (0 gives the clean motion).
  double jitter_degrees = 0.25;

  // Standard deviation of the noise added to every translation sample. Default: 0.05.
  // Unit: length units of the clip (centimetres). Range: >= 0.
  double jitter_units = 0.05;

  // Seed of the noise generator. Default: 1. Unit: none.
  std::uint64_t seed = 1;
};

// Says which field is out of range, if any.
Status validate_sample_options(const SampleOptions& options);

// The skeleton alone, with channel offsets set.
Skeleton make_sample_skeleton();

// Options must pass validate_sample_options (asserted in debug builds; in release builds
// out-of-range values are brought into range).
Clip make_sample_clip(const SampleOptions& options = {});

// The ground truth of contact detection: the frames where the generator itself plants each
// foot (LeftFoot, the ankle) and toe joint (LeftToeBase, RightFoot, RightToeBase), from its
// footprints and foot poses, not from the samples: a joint is planted where its pose (before
// the jitter) is within `within` (cm; default 5 mm, about the default contact tolerance) of where
// its current or next footprint holds it with the foot flat. With within = 0 these are the frames
// where the generator holds it exactly still: the ankle while the foot is flat, the toe joint from
// foot flat to toe off, both while standing. Sorted by joint, then first frame. Options must pass
// validate_sample_options.
std::vector<ContactSpan> sample_contacts(const SampleOptions& options = {}, double within = 0.5);

}  // namespace keyfit
