#include "fit/key_track.h"

#include <fmt/format.h>

#include <algorithm>

namespace keyfit::fit {

KeyTrack::KeyTrack(std::size_t channels) : values_(channels) {}

KeyTrack::KeyTrack(std::vector<int> frames, std::size_t channels) : values_(channels) {
  layout_.frames = std::move(frames);
  layout_.set_uniform_handles();
  const int keys = key_count();
  hold_.assign(keys, 0);
  pinned_.assign(keys, 0);
  still_.assign(std::max(0, keys - 1), 0);
  for (KeyValues& values : values_) {
    values.value.assign(keys, 0.0);
    values.slope_in.assign(keys, 0.0);
    values.slope_out.assign(keys, 0.0);
    values.corner.assign(keys, 0);
  }
}

Segment KeyTrack::segment(int s) const {
  return {layout_.out_handle[s], layout_.in_handle[s], layout_.parameters[s], still_[s]};
}

void KeyTrack::set_hold(int first) {
  hold_[first] = hold_[first + 1] = 1;
  still_[first] = 1;
}

void KeyTrack::pin(int k) {
  pinned_[k] = 1;
}

void KeyTrack::set_handles(int segment, double out_handle, double in_handle) {
  layout_.out_handle[segment] = out_handle;
  layout_.in_handle[segment] = in_handle;
  layout_.refresh_parameters(segment);
}

bool KeyTrack::is_mandatory(int frame) const {
  return std::binary_search(mandatory_.begin(), mandatory_.end(), frame);
}

void KeyTrack::set_mandatory(std::vector<int> frames, std::vector<std::vector<int>> jumps) {
  mandatory_ = std::move(frames);
  jumps_ = std::move(jumps);
}

KeyTrack KeyTrack::empty_copy() const {
  KeyTrack track(channel_count());
  track.mandatory_ = mandatory_;
  track.jumps_ = jumps_;
  return track;
}

void KeyTrack::append_key(const KeyTrack& source, int k) {
  layout_.frames.push_back(source.layout_.frames[k]);
  hold_.push_back(source.hold_[k]);
  pinned_.push_back(source.pinned_[k]);
  for (std::size_t c = 0; c < values_.size(); ++c) {
    const KeyValues& from = source.values_[c];
    values_[c].value.push_back(from.value[k]);
    values_[c].slope_in.push_back(from.slope_in[k]);
    values_[c].slope_out.push_back(from.slope_out[k]);
    values_[c].corner.push_back(from.is_corner(k));
  }
}

void KeyTrack::append_key(Segment segment, const KeyTrack& source, int k) {
  layout_.out_handle.push_back(segment.out_handle);
  layout_.in_handle.push_back(segment.in_handle);
  layout_.parameters.push_back(std::move(segment.parameters));
  still_.push_back(segment.still);
  append_key(source, k);
}

void KeyTrack::insert_keys(const std::vector<int>& frames) {
  KeyTrack merged = empty_copy();
  const int keys = key_count();
  merged.append_key(*this, 0);
  std::size_t next = 0;
  for (int k = 0; k + 1 < keys; ++k) {
    const int a = layout_.frames[k];
    const int b = layout_.frames[k + 1];
    while (next < frames.size() && frames[next] <= a) ++next;
    if (next == frames.size() || frames[next] >= b) {
      merged.append_key(segment(k), *this, k + 1);
      continue;
    }
    for (; next < frames.size() && frames[next] < b; ++next) {
      const int frame = frames[next];
      if (frame == merged.layout_.frames.back()) continue;  // listed twice
      const double interval = frame - merged.layout_.frames.back();
      merged.append_key({interval, interval, {}, 0}, *this, k);
      merged.layout_.frames.back() = frame;
      merged.hold_.back() = 0;
      merged.pinned_.back() = 0;
      for (KeyValues& values : merged.values_) {
        values.slope_in.back() = values.slope_out.back() = 0;
        values.corner.back() = 0;
      }
    }
    const double interval = b - merged.layout_.frames.back();
    merged.append_key({interval, interval, {}, 0}, *this, k + 1);
  }
  *this = std::move(merged);
}

void KeyTrack::erase_key(int k) {
  auto erase = [](auto& v, int at) { v.erase(v.begin() + at); };
  const int last = key_count() - 1;
  erase(layout_.frames, k);
  erase(hold_, k);
  erase(pinned_, k);
  for (KeyValues& values : values_) {
    erase(values.value, k);
    erase(values.slope_in, k);
    erase(values.slope_out, k);
    erase(values.corner, k);
  }
  if (last == 0) return;
  const int gone = k == last ? k - 1 : k;  // the segment that goes; an inner key's merges
  erase(layout_.out_handle, gone);
  erase(layout_.in_handle, gone);
  erase(layout_.parameters, gone);
  erase(still_, gone);
  if (k == 0 || k == last) return;
  const int merged = k - 1;
  layout_.out_handle[merged] = layout_.in_handle[merged] =
      layout_.frames[merged + 1] - layout_.frames[merged];
  layout_.parameters[merged].clear();
  still_[merged] = 0;
}

void KeyTrack::copy_values(int to, const KeyTrack& source, int from) {
  for (std::size_t c = 0; c < values_.size(); ++c) {
    values_[c].value[to] = source.values_[c].value[from];
    values_[c].slope_in[to] = source.values_[c].slope_in[from];
    values_[c].slope_out[to] = source.values_[c].slope_out[from];
  }
}

void KeyTrack::refit(std::span<const ChannelTarget> channels, int first, int last, bool fix_ends) {
  FixedKeys fixed;
  fixed.fixed = hold_;
  for (std::size_t k = 0; k < pinned_.size(); ++k) fixed.fixed[k] |= pinned_[k];
  if (fix_ends) {
    fixed.fixed[first] = 1;
    fixed.fixed[last] = 1;
  }
  for (std::size_t c = 0; c < channels.size(); ++c) {
    solve_values(channels[c].data, layout_, channels[c].slope_prior, fixed, first, last,
                 values_[c]);
  }
}

namespace {

std::string check_sizes(const KeyLayout& layout, const std::vector<KeyValues>& values,
                        std::size_t holds, std::size_t pinned, std::size_t still) {
  const std::size_t keys = layout.frames.size();
  const std::size_t segments = keys > 0 ? keys - 1 : 0;
  if (holds != keys || pinned != keys) return "hold and pinned need one flag per key";
  if (layout.out_handle.size() != segments || layout.in_handle.size() != segments ||
      layout.parameters.size() != segments || still != segments) {
    return "handles, parameters and still need one entry per segment";
  }
  for (std::size_t c = 0; c < values.size(); ++c) {
    const KeyValues& v = values[c];
    if (v.value.size() != keys || v.slope_in.size() != keys || v.slope_out.size() != keys ||
        v.corner.size() != keys) {
      return fmt::format("channel {} needs a value, slopes and a corner flag per key", c);
    }
  }
  return {};
}

std::string check_segments(const KeyLayout& layout, const std::vector<unsigned char>& hold,
                           const std::vector<unsigned char>& still) {
  for (int k = 0; k + 1 < layout.key_count(); ++k) {
    const int interval = layout.frames[k + 1] - layout.frames[k];
    if (interval <= 0) return fmt::format("frames not increasing at key {}", k + 1);
    if (!(layout.out_handle[k] > 0) || !(layout.in_handle[k] > 0)) {
      return fmt::format("segment {} has a handle that is not positive", k);
    }
    const bool third = layout.out_handle[k] == interval && layout.in_handle[k] == interval;
    const std::size_t parameters = third ? 0 : static_cast<std::size_t>(interval) + 1;
    if (layout.parameters[k].size() != parameters) {
      return fmt::format("segment {} has parameters that do not match its handles", k);
    }
    if (still[k] && !(hold[k] && hold[k + 1])) {
      return fmt::format("still segment {} without holds at both keys", k);
    }
  }
  return {};
}

}  // namespace

std::string KeyTrack::check() const {
  if (std::string sizes =
          check_sizes(layout_, values_, hold_.size(), pinned_.size(), still_.size());
      !sizes.empty()) {
    return sizes;
  }
  if (!layout_.frames.empty() && layout_.frames[0] < 0) return "negative key frame";
  if (std::string segments = check_segments(layout_, hold_, still_); !segments.empty()) {
    return segments;
  }
  for (std::size_t c = 0; c < values_.size(); ++c) {
    for (int k = 0; k < key_count(); ++k) {
      if (!values_[c].is_corner(k) && values_[c].slope_in[k] != values_[c].slope_out[k]) {
        return fmt::format("channel {} key {}: two slopes without a corner", c, k);
      }
    }
  }
  if (!std::is_sorted(mandatory_.begin(), mandatory_.end()) ||
      std::adjacent_find(mandatory_.begin(), mandatory_.end()) != mandatory_.end()) {
    return "mandatory frames not sorted and unique";
  }
  for (int frame : mandatory_) {
    if (!std::binary_search(layout_.frames.begin(), layout_.frames.end(), frame)) {
      return fmt::format("mandatory frame {} is not a key", frame);
    }
  }
  if (!jumps_.empty() && jumps_.size() != values_.size()) return "jumps need one list a channel";
  for (const std::vector<int>& jumps : jumps_) {
    for (int j : jumps) {
      if (!is_mandatory(j) || !is_mandatory(j + 1)) return fmt::format("jump {} not mandatory", j);
    }
  }
  return {};
}

}  // namespace keyfit::fit
