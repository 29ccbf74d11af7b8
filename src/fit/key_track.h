// The state of one group's fit in the default method: the key frames shared by a group of
// channels (one channel, a joint's, or the pose's), their time handles, every channel's values
// and slopes, the flags of holds, still spans and pinned keys, and the frames that must stay
// keys. Every change goes through KeyTrack, which keeps these in step.
//
// Invariants (check() tests them all; tests call it after every edit):
// - frames are strictly increasing and not negative; n = key_count(), n - 1 segments.
// - per key (n each): hold, pinned, and every channel's value, slope_in, slope_out and corner.
// - per segment (n - 1 each): out_handle and in_handle (positive), parameters and still.
// - a segment's parameters are empty when both handles equal its interval (a third), and hold
//   the parameter of each of its frames otherwise.
// - a still segment is a hold: both its keys are holds.
// - slope_in == slope_out at every key that is not a corner.
// - mandatory frames are sorted, unique and keys; a channel's jumps j are mandatory, and so
//   is j + 1. An empty track (no keys) is only a builder's start.
#pragma once

#include <span>
#include <string>
#include <vector>

#include "fit/channel_target.h"
#include "fit/hermite_lsq.h"

namespace keyfit::fit {

// A segment's time handles, cached parameters and still flag, as a unit for the builders.
struct Segment {
  double out_handle = 0.0;
  double in_handle = 0.0;
  std::vector<double> parameters;
  unsigned char still = 0;
};

class KeyTrack {
 public:
  KeyTrack() = default;
  // No keys yet, for `channels` channels: a builder's start (append_key).
  explicit KeyTrack(std::size_t channels);
  // Keys at `frames` (handles at a third), every value, slope and flag zero.
  KeyTrack(std::vector<int> frames, std::size_t channels);

  int key_count() const { return layout_.key_count(); }
  std::size_t channel_count() const { return values_.size(); }
  const KeyLayout& layout() const { return layout_; }
  int frame(int k) const { return layout_.frames[k]; }
  const KeyValues& values(std::size_t c) const { return values_[c]; }
  // For editing values, slopes and corner flags in place; the sizes are the track's.
  KeyValues& values(std::size_t c) { return values_[c]; }
  bool hold(int k) const { return hold_[k] != 0; }
  bool still(int segment) const { return still_[segment] != 0; }
  bool pinned(int k) const { return pinned_[k] != 0; }
  Segment segment(int s) const;

  // Keys `first` and `first + 1` become a hold, the segment between them still.
  void set_hold(int first);
  // Key k keeps its value and slopes in refits.
  void pin(int k);
  // New time handles of a segment (its parameters follow).
  void set_handles(int segment, double out_handle, double in_handle);

  // The frames that must stay keys (ends, jumps, holds, corners), and each channel's jumps.
  const std::vector<int>& mandatory() const { return mandatory_; }
  bool is_mandatory(int frame) const;
  const std::vector<int>& jumps(std::size_t c) const { return jumps_[c]; }
  void set_mandatory(std::vector<int> frames, std::vector<std::vector<int>> jumps);
  // No keys, the same channels, mandatory frames and jumps: to build a new track into.
  KeyTrack empty_copy() const;

  // Builders, in increasing frames: the first key, then a segment and a key each time; key k
  // of `source` brings its frame, flags and every channel's value and slopes.
  void append_key(const KeyTrack& source, int k);
  void append_key(Segment segment, const KeyTrack& source, int k);
  // Adds keys at `frames` (sorted; frames that are keys already are skipped) in one merge. A
  // new key starts with the value of the key before it and zero slopes; the segments it splits
  // get handles at a third, the others keep theirs.
  void insert_keys(const std::vector<int>& frames);
  // Removes key k (not a mandatory frame); an inner key's two segments merge into one with
  // handles at a third, not still.
  void erase_key(int k);
  // Every channel's value and slopes of key `from` of `source` over key `to`.
  void copy_values(int to, const KeyTrack& source, int from);
  // Solves every channel over keys [first, last] against `channels`, keeping holds, pinned
  // keys and (when `fix_ends`) the window's ends.
  void refit(std::span<const ChannelTarget> channels, int first, int last, bool fix_ends);

  // The first invariant that does not hold, empty when all do.
  std::string check() const;

 private:
  KeyLayout layout_;
  std::vector<KeyValues> values_;      // per channel of the group
  std::vector<unsigned char> hold_;    // per key: ends a still span of every channel
  std::vector<unsigned char> still_;   // per segment: a still span (a hold) of every channel
  std::vector<unsigned char> pinned_;  // per key: slopes limited next to a hold
  std::vector<int> mandatory_;
  std::vector<std::vector<int>> jumps_;  // per channel: j, the data jump between j and j + 1
};

}  // namespace keyfit::fit
