// Bringing a clip into another clip's layout, so that `keyfit compare` can compare files that
// store the same motion differently: a BVH in centimetres with Z X Y rotations and its glTF in
// metres with the glTF reader's channels.
#pragma once

#include <string>
#include <vector>

#include "keyfit/clip.h"
#include "keyfit/result.h"

namespace keyfit {

// The clip with every length (offsets, position channels, markers) multiplied by `factor`.
Clip scaled_lengths(Clip clip, double factor);

// `b`'s motion in the channels of `like`'s skeleton (the layout): the same joints (names, parents,
// end sites, in the same order, else an error naming the first difference), B's own offsets, and
// per frame each joint's local rotation (identity without rotation channels) as `layout`'s Euler
// angles in its order, and its local translation (offset with position channels in place,
// kinematics.h) on the layout's position channels. Of the equivalent Euler solutions each frame
// takes the one nearest `like`'s angles on that frame when the clips have as many frames (so that a
// comparison sees only real differences), else the one nearest B's previous frame (continuous).
// What the layout has no channel for (a rotation, or a translation off the offset on an axis
// without a position channel) is lost; `dropped` gets one sentence per joint where that happened.
Result<Clip> conform_to(const Clip& b, const Clip& like, std::vector<std::string>* dropped);

// Whether the skeletons have the same joints but some joint's channels differ.
bool same_joints_other_channels(const Skeleton& a, const Skeleton& b);

}  // namespace keyfit
