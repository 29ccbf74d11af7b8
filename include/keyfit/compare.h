// How two clips of the same skeleton differ, frame by frame: per channel (rotations modulo
// 360 degrees), per joint in world space (each clip posed with its own offsets), per marker,
// and in total per kind. `keyfit compare A B` prints it; docs/compare-format.md is its JSON.
//
// The figures use the error definitions of metrics.h (channel_error, joint_errors), so a
// comparison of a capture with its reduction's curves gives the reduction's own figures.
#pragma once

#include <string>
#include <vector>

#include "keyfit/clip.h"
#include "keyfit/metrics.h"
#include "keyfit/result.h"

namespace keyfit {

// One channel: B minus A at every frame; rotations brought into [-180, 180) first.
struct ChannelComparison {
  int channel = 0;      // clip channel index, in A's (and B's) channel order
  ChannelError error;   // max |B - A|, RMS and a frame of the max
  double a_at_max = 0;  // A's value at error.max_frame
  double b_at_max = 0;  // B's value at error.max_frame
};

// One joint (end sites included): the distance between its world positions in A and in B.
struct JointComparison {
  int joint = 0;                   // index into the skeleton's joints
  JointError error;                // distance max, RMS and a frame of the max, in length units
  double offset_difference = 0.0;  // |offset in B - offset in A|, length units; 0 for equal offsets
};

// One marker, over the frames where both clips saw it.
struct MarkerComparison {
  std::string name;
  int b_index = 0;   // the marker's index in B (markers are matched by name)
  JointError error;  // 3D distance max, RMS over the frames both saw, frame of the max
  int frames_compared = 0;
  int gaps_only_in_a = 0;  // frames B saw it and A did not
  int gaps_only_in_b = 0;
  int gaps_in_both = 0;
};

// Totals over the channels of one kind, the joints or the markers: RMS over every compared
// sample (frame and item), max over all of them, and where it occurs.
struct ComparisonTotal {
  int count = 0;  // channels, joints or markers
  double max = 0.0;
  double rms = 0.0;
  int max_item = -1;  // index into the comparison's list (not the clip) of the max; -1 if none
  int max_frame = 0;
};

struct ClipComparison {
  int frames = 0;
  std::vector<ChannelComparison> channels;  // every channel, in clip order
  std::vector<JointComparison> joints;      // every joint, in skeleton order
  std::vector<MarkerComparison> markers;    // every marker of A, in A's order
  ComparisonTotal rotation;                 // degrees
  ComparisonTotal translation;              // length units
  ComparisonTotal world;                    // joint distances, length units
  ComparisonTotal marker;                   // marker distances, length units
  double max_offset_difference = 0.0;       // over the joints; 0 when the offsets agree
  int max_offset_joint = -1;                // index into joints of that; -1 when they agree
  // What differs but does not stop the comparison, one sentence each: frame times (the clips
  // are compared frame by frame), declared length units, joint offsets.
  std::vector<std::string> warnings;
};

// Compares B with A. The clips must be of the same skeleton: the same joints (end sites
// included) in the same order, each with the same name, parent, end-site flag and channels
// in the same order; the same marker names (in any order); the same frame count. Otherwise
// an error naming the first difference, e.g. "A has 31 joints, B 30: B lacks joint RightToe",
// "joint Hips: channels differ: A Xposition Yposition Zposition Zrotation Xrotation
// Yrotation, B Zrotation Xrotation Yrotation", "A has 1200 frames, B 1199".
Result<ClipComparison> compare_clips(const Clip& a, const Clip& b);

}  // namespace keyfit
