// Writing C3D files: in the layout of the file a clip was read from (its header, parameters
// and analog data kept, the points replaced), or fresh and minimal (Intel float, no analog).
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>

#include "builtin_formats.h"
#include "c3d_numbers.h"
#include "keyfit/io/c3d.h"

namespace keyfit::c3d {
namespace {

constexpr std::size_t kBlock = 512;
constexpr int kMostFrames = 65535;  // the header's 16-bit frame words
constexpr int kMostPoints = 65535;  // the header's 16-bit point count
constexpr std::size_t kLabelWidth = 255;

void pad_to_block(std::string& bytes) {
  bytes.append((kBlock - bytes.size() % kBlock) % kBlock, '\0');
}

const char* axis_name(int axis) {
  return axis == 0 ? "x" : axis == 1 ? "y" : "z";
}

std::string unit_text(const Clip& clip) {
  return clip.length_unit ? fmt::format(" {}", unit_name(*clip.length_unit)) : std::string();
}

// The points of every frame, each followed by that frame's analog bytes (none when fresh).
Status append_points(std::string& out, const Clip& clip, const Numbers& numbers, Storage storage,
                     double scale, const Source* source) {
  const auto frames = static_cast<std::size_t>(clip.frame_count);
  const auto markers = static_cast<std::size_t>(clip.markers.count());
  const std::size_t value_size = storage == Storage::floating ? 4 : 2;
  const std::size_t analog_bytes =
      source ? static_cast<std::size_t>(source->analog_per_frame) * value_size : 0;
  out.reserve(out.size() + frames * (4 * markers * value_size + analog_bytes) + kBlock);
  for (std::size_t f = 0; f < frames; ++f) {
    for (std::size_t m = 0; m < markers; ++m) {
      const bool seen = clip.markers.valid[m * frames + f] != 0;
      // A point seen keeps the source's residual word (camera mask and residual) when the
      // source saw it too, else 0; a gap is written as (0, 0, 0) with residual -1.
      double residual = seen ? 0.0 : -1.0;
      if (seen && source) {
        const float kept = source->residuals[m * frames + f];
        if (std::isfinite(kept) && kept >= 0) residual = kept;
      }
      for (int axis = 0; axis < 4; ++axis) {
        const double value =
            axis == 3
                ? residual
                : (seen
                       ? clip.markers.samples[(3 * m + static_cast<std::size_t>(axis)) * frames + f]
                       : 0.0);
        if (storage == Storage::floating) {
          if (!numbers.append_f32(out, value)) {
            return Error{fmt::format("marker {}, frame {}: {} = {} does not fit a {} float",
                                     clip.markers.names[m], f, axis_name(axis), value,
                                     processor_name(numbers.processor()))};
          }
          continue;
        }
        const double stored = axis == 3 ? value : std::round(value / scale);
        if (!(std::fabs(stored) <= 32767)) {
          return Error{fmt::format(
              "marker {}, frame {}: {} = {}{} does not fit integer storage at scale {:.6g} (at "
              "most {:.6g}); keyfit keeps the source's integer storage, which its analog data "
              "shares, so write another format or keep the values within range",
              clip.markers.names[m], f, axis_name(axis), value, unit_text(clip), scale,
              32767 * scale)};
        }
        numbers.append_i16(out, static_cast<std::int16_t>(stored));
      }
    }
    if (analog_bytes > 0) out.append(source->analog, f * analog_bytes, analog_bytes);
  }
  pad_to_block(out);
  return {};
}

Result<std::string> format_as_source(const Clip& clip, const Source& source) {
  const Numbers numbers(source.processor);
  std::string out = source.prefix;
  const int first = numbers.u16(out, 6);
  const int last = first + clip.frame_count - 1;
  if (last > kMostFrames) {
    return Error{fmt::format("frames {} to {} do not fit the C3D header's 16-bit frame numbers",
                             first, last)};
  }
  numbers.put_u16(out, 8, static_cast<std::uint16_t>(last));
  numbers.put_u16(out, 16, static_cast<std::uint16_t>(source.data_block));
  // Values the reader repaired, written as the file should have had them.
  if (source.frames_at < out.size() && out.size() - source.frames_at >= 2) {
    numbers.put_u16(out, source.frames_at, static_cast<std::uint16_t>(clip.frame_count));
  }
  if (source.data_start_at < out.size() && out.size() - source.data_start_at >= 2) {
    numbers.put_u16(out, source.data_start_at, static_cast<std::uint16_t>(source.data_block));
  }
  // The block count becomes the blocks up to the data: a count short of the parameters the
  // section holds (quirk parameter_blocks_overrun) would hide some, a larger one would make a
  // reader take the points written for parameters.
  const int blocks = source.data_block - source.parameter_block;
  if (source.block_count_at < out.size() && blocks >= 1 && blocks <= 255) {
    out[source.block_count_at] = static_cast<char>(blocks);
  }
  if (Status points = append_points(out, clip, numbers, source.storage, source.scale, &source);
      !points) {
    return points.error();
  }
  return out;
}

// The records of a parameter section, each pointing at the next.
class ParameterWriter {
 public:
  explicit ParameterWriter(const Numbers& numbers) : numbers_(numbers) {
    bytes_ = std::string("\x01\x50\x00", 3);
    bytes_ += static_cast<char>(static_cast<std::uint8_t>(numbers.processor()));
  }

  void group(int id, std::string_view name, std::string_view description) {
    begin(-id, name);
    bytes_ += static_cast<char>(description.size());
    bytes_ += description;
    end();
  }

  // `data` holds the values already in the processor's format.
  void parameter(int group, std::string_view name, std::int8_t type,
                 const std::vector<int>& dimensions, std::string_view data) {
    begin(group, name);
    bytes_ += static_cast<char>(type);
    bytes_ += static_cast<char>(dimensions.size());
    for (int d : dimensions) bytes_ += static_cast<char>(d);
    bytes_ += data;
    bytes_ += '\0';  // no description
    end();
  }

  void int16(int group, std::string_view name, std::uint16_t value) {
    std::string data;
    numbers_.append_u16(data, value);
    parameter(group, name, 2, {}, data);
  }

  void float32(int group, std::string_view name, double value) {
    std::string data;
    numbers_.append_f32(data, value);
    parameter(group, name, 4, {}, data);
  }

  // The section, its last record's next offset 0, padded to whole blocks.
  std::string finish() {
    if (last_offset_at_ != std::string::npos) numbers_.put_i16(bytes_, last_offset_at_, 0);
    pad_to_block(bytes_);
    bytes_[2] = static_cast<char>(bytes_.size() / kBlock);
    return std::move(bytes_);
  }

  std::size_t size() const { return bytes_.size(); }

 private:
  void begin(int id, std::string_view name) {
    record_at_ = bytes_.size();
    bytes_ += static_cast<char>(name.size());
    bytes_ += static_cast<char>(static_cast<std::int8_t>(id));
    bytes_ += name;
    offset_at_ = bytes_.size();
    bytes_.append(2, '\0');
  }
  void end() {
    numbers_.put_i16(bytes_, offset_at_, static_cast<std::int16_t>(bytes_.size() - offset_at_));
    last_offset_at_ = offset_at_;
  }

  const Numbers& numbers_;
  std::string bytes_;
  std::size_t record_at_ = 0;
  std::size_t offset_at_ = 0;
  std::size_t last_offset_at_ = std::string::npos;
};

Result<std::string> format_fresh(const Clip& clip) {
  const Numbers numbers(Processor::intel);
  const auto& names = clip.markers.names;
  const int points = clip.markers.count();
  if (points > kMostPoints) {
    return Error{
        fmt::format("{} markers exceed the {} points a C3D header counts", points, kMostPoints)};
  }
  std::size_t width = 1;
  for (const std::string& name : names) {
    if (name.size() > kLabelWidth) {
      return Error{fmt::format("marker name '{}' is longer than the {} bytes a C3D label holds",
                               name, kLabelWidth)};
    }
    width = std::max(width, name.size());
  }
  const double rate = 1.0 / clip.frame_time;
  constexpr double kScale = -1.0;  // float storage; residuals in length units
  // The data block depends on the section's size, which does not depend on the value.
  const auto section = [&](std::uint16_t data_block) {
    ParameterWriter p(numbers);
    p.group(1, "POINT", "3D point data");
    p.int16(1, "USED", static_cast<std::uint16_t>(points));
    p.int16(1, "FRAMES", static_cast<std::uint16_t>(clip.frame_count));
    p.int16(1, "DATA_START", data_block);
    p.float32(1, "SCALE", kScale);
    p.float32(1, "RATE", rate);
    if (clip.length_unit) {
      const std::string_view unit = unit_name(*clip.length_unit);
      p.parameter(1, "UNITS", -1, {static_cast<int>(unit.size())}, unit);
    }
    // LABELS, LABELS2, ...: at most 255 labels each (one dimension byte), and each record's
    // data within its 16-bit next offset.
    const std::size_t per_record = std::min<std::size_t>(255, 32000 / width);
    for (std::size_t begin = 0, k = 1; begin < names.size(); begin += per_record, ++k) {
      const std::size_t count = std::min(per_record, names.size() - begin);
      std::string data;
      for (std::size_t i = begin; i < begin + count; ++i) {
        data += names[i];
        data.append(width - names[i].size(), ' ');
      }
      p.parameter(1, k == 1 ? std::string("LABELS") : fmt::format("LABELS{}", k), -1,
                  {static_cast<int>(width), static_cast<int>(count)}, data);
    }
    p.group(2, "ANALOG", "Analog data");
    p.int16(2, "USED", 0);
    p.float32(2, "RATE", rate);
    p.float32(2, "GEN_SCALE", 1.0);
    return p.finish();
  };
  const std::size_t blocks = section(0).size() / kBlock;
  if (blocks > 255) {
    return Error{
        fmt::format("the parameters take {} blocks of 512 bytes; C3D allows 255 (too "
                    "many or too long marker names)",
                    blocks)};
  }
  const auto data_block = static_cast<std::uint16_t>(2 + blocks);

  std::string out(kBlock, '\0');
  out[0] = 2;
  out[1] = 0x50;
  numbers.put_u16(out, 2, static_cast<std::uint16_t>(points));
  numbers.put_u16(out, 4, 0);
  numbers.put_u16(out, 6, 1);
  numbers.put_u16(out, 8, static_cast<std::uint16_t>(clip.frame_count));
  numbers.put_f32(out, 12, kScale);
  numbers.put_u16(out, 16, data_block);
  numbers.put_u16(out, 18, 0);
  if (!numbers.put_f32(out, 20, rate)) {
    return Error{fmt::format("frame rate {} Hz does not fit a float", rate)};
  }
  out += section(data_block);
  if (Status written = append_points(out, clip, numbers, Storage::floating, kScale, nullptr);
      !written) {
    return written.error();
  }
  return out;
}

}  // namespace

Result<std::string> format(const Clip& clip) {
  if (clip.markers.count() == 0) {
    return Error{"C3D holds marker points; the clip has none (joints only)"};
  }
  if (clip.frame_count > kMostFrames) {
    return Error{
        fmt::format("{} frames exceed the {} a C3D header counts", clip.frame_count, kMostFrames)};
  }
  const Source* source = clip.c3d_source.get();
  if (source && source->point_count == clip.markers.count() &&
      source->frame_count == clip.frame_count &&
      source->prefix.size() == (static_cast<std::size_t>(source->data_block) - 1) * kBlock &&
      source->residuals.size() == clip.markers.valid.size() &&
      source->analog.size() == static_cast<std::size_t>(source->analog_per_frame) *
                                   (source->storage == Storage::floating ? 4 : 2) *
                                   static_cast<std::size_t>(clip.frame_count)) {
    return format_as_source(clip, *source);
  }
  return format_fresh(clip);
}

FormatDescriptor descriptor() {
  FormatDescriptor c3d;
  c3d.name = "C3D";
  c3d.extensions = {".c3d"};
  c3d.reads.markers = true;
  c3d.writes.dense = true;
  c3d.writes.markers = true;
  c3d.read_clip = [](const std::filesystem::path& path, const ReadOptions&) {
    return read_file(path);
  };
  c3d.write_clip = single_file_writer<Clip>([](const Clip& clip) { return format(clip); });
  return c3d;
}

}  // namespace keyfit::c3d
