// A Clip is raw motion as a file stores it: a skeleton and one sample per frame per channel.
//
// Invariants (checked by validate_clip, which says which one is broken):
//  - skeleton.joints is in depth-first file order: joints[0] is the single root
//    (parent == -1) and every other joint's parent has a smaller index.
//  - Joint names are non-empty and unique among joints that are not end sites. End sites
//    have no channels and no children.
//  - A joint has 0, 3 or 6 channels; no channel type appears twice in one joint. A joint
//    with rotation channels has all three, and rotation_order lists them in file order.
//  - channel_offset of each joint is the sum of the channel counts of the joints before it,
//    so the channels of the clip are numbered joint by joint in file order.
//  - frame_time > 0 and finite; frame_count >= 1.
//  - samples.size() == channel_count() * frame_count, every sample finite. Storage is
//    channel-major: all frames of channel 0, then all frames of channel 1, and so on,
//    because fitting works on one channel at a time.
//  - Translations are in the file's length units, rotations in degrees.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "keyfit/result.h"

namespace keyfit {

enum class ChannelType : std::uint8_t {
  x_position,
  y_position,
  z_position,
  x_rotation,
  y_rotation,
  z_rotation,
};

enum class ChannelKind : std::uint8_t { translation, rotation };

ChannelKind kind_of(ChannelType type);
int axis_of(ChannelType type);  // 0 = x, 1 = y, 2 = z
// The BVH spelling: "Xposition", "Zrotation", ...
std::string_view channel_name(ChannelType type);
std::string_view kind_name(ChannelKind kind);  // "translation" or "rotation"

// Axes of the rotation channels in the order the file lists them, e.g. "ZXY". The rotation
// is applied as R = R_first * R_second * R_third (BVH's convention: intrinsic, in listed order).
using RotationOrder = std::array<std::uint8_t, 3>;

struct Joint {
  std::string name;                       // the file's name; end sites get "<parent>_End"
  int parent = -1;                        // index into Skeleton::joints, -1 for the root
  std::array<double, 3> offset{};         // from the parent, in file length units
  std::vector<ChannelType> channels;      // in file order
  RotationOrder rotation_order{2, 0, 1};  // meaningful only when the joint rotates
  bool end_site = false;
  int channel_offset = 0;  // index of this joint's first channel in the clip
};

struct Skeleton {
  std::vector<Joint> joints;

  int channel_count() const;
};

// Where a clip-wide channel index lives in the skeleton.
struct ChannelRef {
  int joint = 0;
  ChannelType type = ChannelType::x_position;
};

struct Clip {
  Skeleton skeleton;
  double frame_time = 1.0 / 30.0;  // seconds per frame
  int frame_count = 0;
  std::vector<double> samples;  // channel-major, see the invariants above

  int channel_count() const { return skeleton.channel_count(); }
  std::span<double> channel(int c);
  std::span<const double> channel(int c) const;
  ChannelRef channel_ref(int c) const;
  ChannelKind channel_kind(int c) const { return kind_of(channel_ref(c).type); }
  // "Hips.Xrotation"
  std::string channel_label(int c) const;
};

// Recomputes channel_offset and rotation_order from the joints' channel lists.
void finalize_skeleton(Skeleton& skeleton);

Status validate_clip(const Clip& clip);

}  // namespace keyfit
