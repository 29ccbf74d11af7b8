// Reading C3D files: the header, the parameter section (c3d_parameters) and the point data,
// in the processor's number formats (c3d_numbers), repairing what c3d_quirks lists.
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <system_error>

#include "c3d_numbers.h"
#include "c3d_parameters.h"
#include "c3d_quirks.h"
#include "keyfit/io/c3d.h"
#include "keyfit/io/file.h"

namespace keyfit::c3d {
namespace {

constexpr std::size_t kBlock = 512;

// Header words as byte offsets (the C3D User Guide numbers the 16-bit words from 1).
constexpr std::size_t kParameterBlockAt = 0;  // a byte
constexpr std::size_t kKeyAt = 1;             // a byte, 0x50
constexpr std::size_t kPointsAt = 2;          // word 2
constexpr std::size_t kAnalogPerFrameAt = 4;  // word 3: analog values per 3D frame
constexpr std::size_t kFirstFrameAt = 6;      // word 4
constexpr std::size_t kLastFrameAt = 8;       // word 5
constexpr std::size_t kScaleAt = 12;          // words 7-8, a float
constexpr std::size_t kDataBlockAt = 16;      // word 9
constexpr std::size_t kAnalogSamplesAt = 18;  // word 10: analog samples per 3D frame
constexpr std::size_t kRateAt = 20;           // words 11-12, a float
constexpr std::size_t kEventCountAt = 300;    // word 151

// A parameter's value as a whole number, -1 when absent, not finite or out of int16 range
// (a cast of such a double to an integer would be undefined).
long long whole(std::optional<double> value) {
  if (!value || !std::isfinite(*value) || *value < -32768 || *value > 65535) return -1;
  return static_cast<long long>(std::llround(*value));
}

bool differ(double a, double b) {
  return std::fabs(a - b) > 1e-6 * std::max(std::fabs(a), std::fabs(b));
}

class Reader {
 public:
  Reader(std::string_view bytes, std::string_view name, const ReadLimits& limits)
      : bytes_(bytes), name_(name), limits_(limits), numbers_(Processor::intel) {}

  Result<Clip> read();

 private:
  Error error_at(std::size_t at, std::string_view message) const {
    return Error{fmt::format("{}: byte {}: {}", name_, at, message)};
  }
  void warn(Quirk quirk, std::string_view message) {
    warnings_.push_back(quirk_warning(name_, quirk, message));
  }
  std::uint8_t byte(std::size_t at) const { return static_cast<std::uint8_t>(bytes_[at]); }
  std::optional<double> number(std::string_view name, std::size_t index = 0) const {
    const Parameter* parameter = parameters_.find("POINT", name);
    return parameter ? c3d::number(bytes_, numbers_, *parameter, index) : std::nullopt;
  }
  std::vector<std::string> labels(int count);
  std::vector<std::string> repaired_names(std::vector<std::string> labels);
  void read_units(Clip& clip);
  void read_analog(Source& source, double rate);
  void note_events();

  std::string_view bytes_;
  std::string_view name_;
  ReadLimits limits_;
  Numbers numbers_;
  ParameterSection parameters_;
  std::vector<std::string> warnings_;
};

std::vector<std::string> Reader::labels(int count) {
  std::vector<std::string> out;
  const auto add = [&](const Parameter* parameter) {
    if (!parameter) return false;
    for (std::string& label : strings(bytes_, *parameter)) {
      if (static_cast<int>(out.size()) >= count) break;
      out.push_back(std::move(label));
    }
    return true;
  };
  add(parameters_.find("POINT", "LABELS"));
  for (int k = 2; static_cast<int>(out.size()) < count && k < 1000; ++k) {
    if (!add(parameters_.find("POINT", fmt::format("LABELS{}", k)))) break;
  }
  return out;
}

std::vector<std::string> Reader::repaired_names(std::vector<std::string> names) {
  const std::size_t count = names.size();
  std::set<std::string> taken;
  for (const std::string& n : names) {
    if (!n.empty()) taken.insert(n);
  }
  std::vector<std::string> empty;
  std::vector<std::string> renamed;
  std::set<std::string> seen;
  for (std::size_t i = 0; i < count; ++i) {
    std::string& n = names[i];
    if (n.empty()) {
      std::string made = fmt::format("point{}", i + 1);
      for (int k = 2; taken.contains(made); ++k) made = fmt::format("point{}_{}", i + 1, k);
      empty.push_back(fmt::format("point {} named {}", i + 1, made));
      n = made;
      taken.insert(n);
      seen.insert(n);
      continue;
    }
    if (!seen.insert(n).second) {
      std::string made;
      for (int k = 2;; ++k) {
        made = fmt::format("{}_{}", n, k);
        if (!taken.contains(made)) break;
      }
      renamed.push_back(fmt::format("point {} ({}) renamed {}", i + 1, n, made));
      n = made;
      taken.insert(n);
      seen.insert(n);
    }
  }
  const auto listed = [](const std::vector<std::string>& items) {
    std::string out;
    const std::size_t shown = std::min<std::size_t>(items.size(), 12);
    for (std::size_t i = 0; i < shown; ++i) out += (i ? ", " : "") + items[i];
    if (items.size() > shown) out += fmt::format(" and {} more", items.size() - shown);
    return out;
  };
  if (!renamed.empty()) {
    warn(Quirk::duplicate_label,
         fmt::format("POINT:LABELS: {} repeated labels: {}", renamed.size(), listed(renamed)));
  }
  if (!empty.empty()) {
    warn(Quirk::empty_label,
         fmt::format("POINT:LABELS: {} points without a label: {}", empty.size(), listed(empty)));
  }
  return names;
}

void Reader::read_units(Clip& clip) {
  const Parameter* units = parameters_.find("POINT", "UNITS");
  if (!units) return;
  const std::vector<std::string> values = strings(bytes_, *units);
  if (values.empty() || values[0].empty()) return;
  std::string unit = values[0];
  std::transform(unit.begin(), unit.end(), unit.begin(), [](char c) {
    return c >= 'A' && c <= 'Z' ? static_cast<char>(c - 'A' + 'a') : c;
  });
  clip.length_unit = length_unit_named(unit);
  if (!clip.length_unit) {
    warn(Quirk::unknown_unit,
         fmt::format("POINT:UNITS '{}' is not mm, cm, m, in or ft; no unit set", values[0]));
  }
}

void Reader::read_analog(Source& source, double rate) {
  const int per_frame = source.analog_per_frame;
  source.analog_channels = 0;
  source.analog_rate = 0.0;
  if (per_frame == 0) return;
  const int samples = numbers_.u16(bytes_, kAnalogSamplesAt);
  const int from_header = samples > 0 ? per_frame / samples : 0;
  const Parameter* used = parameters_.find("ANALOG", "USED");
  const long long channels = used ? whole(c3d::number(bytes_, numbers_, *used)) : -1;
  if (channels < 0 || channels * samples != per_frame) {
    warn(Quirk::analog_mismatch,
         fmt::format("ANALOG:USED ({}) times the header's {} analog samples per frame is not "
                     "the header's {} analog values per frame; the header's layout used ({} "
                     "channels)",
                     channels >= 0 ? std::to_string(channels) : std::string("absent"), samples,
                     per_frame, from_header));
    source.analog_channels = from_header;
  } else {
    source.analog_channels = static_cast<int>(channels);
  }
  const Parameter* analog_rate = parameters_.find("ANALOG", "RATE");
  const double given =
      analog_rate ? c3d::number(bytes_, numbers_, *analog_rate).value_or(0.0) : 0.0;
  source.analog_rate = std::isfinite(given) && given > 0 ? given : rate * std::max(samples, 1);
}

void Reader::note_events() {
  const std::int16_t header_events = numbers_.i16(bytes_, kEventCountAt);
  const Parameter* used = parameters_.find("EVENT", "USED");
  const long long in_parameters = used ? whole(c3d::number(bytes_, numbers_, *used)) : 0;
  const int in_header = header_events > 0 && header_events <= 18 ? header_events : 0;
  if (in_parameters > 0 || in_header > 0) {
    warn(Quirk::events_ignored,
         fmt::format("{} events in the header and {} in EVENT:USED ignored (keyfit reads "
                     "points only)",
                     in_header, in_parameters));
  }
}

Result<Clip> Reader::read() {
  if (static_cast<long long>(bytes_.size()) > limits_.max_file_bytes) {
    return error_at(0, fmt::format("the file's {} bytes exceed the limit of {} "
                                   "(c3d::ReadLimits::max_file_bytes)",
                                   bytes_.size(), limits_.max_file_bytes));
  }
  if (bytes_.size() < kBlock) {
    return error_at(0, fmt::format("a C3D file starts with a 512-byte header; the file has {} "
                                   "bytes",
                                   bytes_.size()));
  }
  if (byte(kKeyAt) != 0x50) {
    return error_at(kKeyAt, fmt::format("not a C3D file: the header's key byte is 0x{:02x} "
                                        "(expected 0x50)",
                                        byte(kKeyAt)));
  }
  const int parameter_block = byte(kParameterBlockAt);
  if (parameter_block < 2) {
    return error_at(kParameterBlockAt,
                    fmt::format("the parameter section's block is {} (expected 2 or more: "
                                "block 1 is the header)",
                                parameter_block));
  }
  const std::size_t parameter_start = (static_cast<std::size_t>(parameter_block) - 1) * kBlock;
  if (parameter_start + 4 > bytes_.size()) {
    return error_at(kParameterBlockAt,
                    fmt::format("the parameter section (block {}, byte {}) starts beyond the "
                                "file's {} bytes",
                                parameter_block, parameter_start, bytes_.size()));
  }
  const std::optional<Processor> processor = processor_from_byte(byte(parameter_start + 3));
  if (!processor) {
    return error_at(parameter_start + 3,
                    fmt::format("parameter section: unknown processor type {} (expected 84 "
                                "Intel, 85 DEC or 86 SGI/MIPS)",
                                byte(parameter_start + 3)));
  }
  numbers_ = Numbers(*processor);

  // The header, in the processor's formats.
  const int points = numbers_.u16(bytes_, kPointsAt);
  const int analog_per_frame = numbers_.u16(bytes_, kAnalogPerFrameAt);
  const int first_frame = numbers_.u16(bytes_, kFirstFrameAt);
  const int last_frame = numbers_.u16(bytes_, kLastFrameAt);
  const double header_scale = numbers_.f32(bytes_, kScaleAt);
  int data_block = numbers_.u16(bytes_, kDataBlockAt);
  const double header_rate = numbers_.f32(bytes_, kRateAt);

  ParameterContext context;
  context.bytes = bytes_;
  context.name = name_;
  context.start = parameter_start;
  context.data_start = data_block >= 1 ? (static_cast<std::size_t>(data_block) - 1) * kBlock : 0;
  context.warnings = &warnings_;
  Result<ParameterSection> section = read_parameters(context);
  if (!section) return section.error();
  parameters_ = std::move(*section);

  // Points: the header gives the layout, the parameters are checked against it.
  if (points == 0) {
    return error_at(kPointsAt,
                    "the header lists no 3D points; keyfit reads marker "
                    "trajectories");
  }
  if (points > limits_.max_points) {
    return error_at(kPointsAt, fmt::format("{} points exceed the limit of {} "
                                           "(c3d::ReadLimits::max_points)",
                                           points, limits_.max_points));
  }
  if (const std::optional<double> used = number("USED"); used && *used != points) {
    warn(Quirk::point_count_mismatch,
         fmt::format("POINT:USED says {} points, the header {}; the header's {} read", *used,
                     points, points));
  }
  if (const std::optional<double> start = number("DATA_START"); start && *start != data_block) {
    warn(Quirk::data_start_mismatch,
         fmt::format("POINT:DATA_START is {}, the header's data block {}; the header's used",
                     *start, data_block));
  }
  if (data_block <= parameter_block) {
    return error_at(kDataBlockAt, fmt::format("the data section's block is {}; it must follow "
                                              "the parameter section (block {})",
                                              data_block, parameter_block));
  }

  double scale = header_scale;
  std::size_t scale_at = kScaleAt;
  if (const Parameter* parameter = parameters_.find("POINT", "SCALE")) {
    if (const std::optional<double> value = c3d::number(bytes_, numbers_, *parameter)) {
      if (differ(*value, header_scale)) {
        warn(Quirk::scale_mismatch,
             fmt::format("POINT:SCALE is {:.6g}, the header's scale {:.6g}; POINT:SCALE used",
                         *value, header_scale));
      }
      scale = *value;
      scale_at = parameter->data_at;
    }
  }
  if (!std::isfinite(scale) || scale == 0.0) {
    return error_at(scale_at,
                    fmt::format("the point scale {} is not a finite non-zero number", scale));
  }
  const Storage storage = scale < 0 ? Storage::floating : Storage::integer;

  double rate = header_rate;
  if (const std::optional<double> value = number("RATE");
      value && std::isfinite(*value) && *value > 0) {
    if (differ(*value, header_rate)) {
      warn(Quirk::rate_mismatch, fmt::format("POINT:RATE is {:.6g} Hz, the header's rate "
                                             "{:.6g} Hz; POINT:RATE used",
                                             *value, header_rate));
    }
    rate = *value;
  }
  if (!std::isfinite(rate) || rate <= 0 || !std::isfinite(1.0 / rate)) {
    return error_at(kRateAt, fmt::format("the frame rate {} Hz (header, and POINT:RATE) is not "
                                         "a positive number",
                                         rate));
  }

  if (last_frame < first_frame) {
    return error_at(kLastFrameAt, fmt::format("the header's last frame {} comes before its "
                                              "first frame {}",
                                              last_frame, first_frame));
  }
  const int header_frames = last_frame - first_frame + 1;
  if (const std::optional<double> frames = number("FRAMES")) {
    // An int16 that writers use up to 65535 frames: read as unsigned.
    const long long counted = whole(frames);
    const long long value = counted < 0 ? counted + 65536 : counted;
    if (value != header_frames) {
      warn(Quirk::frame_count_mismatch,
           fmt::format("POINT:FRAMES says {} frames, the header {} (frames {} to {}); the "
                       "header's used",
                       value, header_frames, first_frame, last_frame));
    }
  }

  // The data section: frames of points (x, y, z, residual) then analog values.
  const std::size_t value_size = storage == Storage::floating ? 4 : 2;
  const std::size_t frame_bytes =
      (4 * static_cast<std::size_t>(points) + static_cast<std::size_t>(analog_per_frame)) *
      value_size;
  const std::size_t data_start = (static_cast<std::size_t>(data_block) - 1) * kBlock;
  const std::size_t available = data_start < bytes_.size() ? bytes_.size() - data_start : 0;
  const std::size_t complete = available / frame_bytes;
  int frames = header_frames;
  if (complete < static_cast<std::size_t>(header_frames)) {
    if (complete == 0) {
      return error_at(data_start,
                      fmt::format("the data section holds no complete frame: each takes {} "
                                  "bytes, {} remain (the header claims {} frames)",
                                  frame_bytes, available, header_frames));
    }
    frames = static_cast<int>(complete);
    warn(Quirk::truncated_data,
         fmt::format("byte {}: the header claims {} frames, the file ends after {} complete "
                     "ones; those read",
                     data_start + complete * frame_bytes, header_frames, frames));
  }
  if (frames > limits_.max_frames) {
    return error_at(kLastFrameAt, fmt::format("{} frames exceed the limit of {} "
                                              "(c3d::ReadLimits::max_frames)",
                                              frames, limits_.max_frames));
  }
  if (static_cast<long long>(points) * frames > limits_.max_samples) {
    return error_at(kPointsAt, fmt::format("{} points x {} frames exceed the limit of {} "
                                           "samples (c3d::ReadLimits::max_samples)",
                                           points, frames, limits_.max_samples));
  }

  Clip clip;
  clip.frame_time = 1.0 / rate;
  clip.frame_count = frames;
  clip.markers.names = repaired_names([&] {
    std::vector<std::string> found = labels(points);
    found.resize(static_cast<std::size_t>(points));
    return found;
  }());
  read_units(clip);

  auto source = std::make_shared<Source>();
  source->processor = *processor;
  source->storage = storage;
  source->scale = scale;
  // The parameters were read up to the data section's start or the section's claimed end,
  // whichever is further, so they may lie in bytes that are point data too (a block count
  // past the data's start: c3dorg_MACsample_sgi_int.c3d; records past it:
  // c3dorg_bad_parameter_section.c3d). The writer keeps all of those bytes and writes the data
  // section in the block after them, so that its points never overwrite a parameter.
  const std::size_t parameters_end =
      std::min(std::max(parameters_.claimed_end, context.data_start), bytes_.size());
  std::size_t prefix_size = data_start;
  if (parameters_end > data_start) prefix_size = (parameters_end + kBlock - 1) / kBlock * kBlock;
  source->prefix = std::string(bytes_.substr(0, std::min(prefix_size, bytes_.size())));
  source->prefix.resize(prefix_size, '\0');
  source->parameter_block = parameter_block;
  source->data_block = static_cast<int>(prefix_size / kBlock) + 1;
  source->point_count = points;
  source->frame_count = frames;
  source->analog_per_frame = analog_per_frame;
  read_analog(*source, rate);
  note_events();
  // A value whose bytes another record also reads (overlapping records) is left as it is: the
  // reader repairs it the same way when it reads the written file back.
  const auto int16_at = [&](std::string_view name) {
    const Parameter* p = parameters_.find("POINT", name);
    const bool patchable = p && p->type == 2 && p->data_size >= 2 &&
                           !parameters_.shared_with_another_record(*p, p->data_at, 2);
    return patchable ? p->data_at : std::string::npos;
  };
  source->frames_at = int16_at("FRAMES");
  source->data_start_at = int16_at("DATA_START");
  source->block_count_at = parameters_.block_count_at;

  const auto n = static_cast<std::size_t>(frames);
  const auto m_count = static_cast<std::size_t>(points);
  clip.markers.samples.assign(3 * m_count * n, 0.0);
  clip.markers.valid.assign(m_count * n, 0);
  source->residuals.assign(m_count * n, -1.0f);
  const std::size_t analog_bytes = static_cast<std::size_t>(analog_per_frame) * value_size;
  source->analog.reserve(analog_bytes * n);
  long long zero_points = 0;
  long long non_finite = 0;
  for (std::size_t f = 0; f < n; ++f) {
    const std::size_t frame_at = data_start + f * frame_bytes;
    for (std::size_t m = 0; m < m_count; ++m) {
      const std::size_t at = frame_at + 4 * m * value_size;
      double xyz[3];
      double residual = 0;
      if (storage == Storage::floating) {
        for (std::size_t a = 0; a < 3; ++a) xyz[a] = numbers_.f32(bytes_, at + 4 * a);
        residual = numbers_.f32(bytes_, at + 12);
      } else {
        for (std::size_t a = 0; a < 3; ++a) xyz[a] = numbers_.i16(bytes_, at + 2 * a) * scale;
        residual = numbers_.i16(bytes_, at + 6);
      }
      source->residuals[m * n + f] = static_cast<float>(residual);
      if (!(residual >= 0)) continue;  // negative (or NaN): a gap
      if (xyz[0] == 0 && xyz[1] == 0 && xyz[2] == 0 && residual == 0) {
        ++zero_points;
        continue;
      }
      if (!std::isfinite(xyz[0]) || !std::isfinite(xyz[1]) || !std::isfinite(xyz[2])) {
        ++non_finite;
        continue;
      }
      clip.markers.valid[m * n + f] = 1;
      for (std::size_t a = 0; a < 3; ++a) clip.markers.samples[(3 * m + a) * n + f] = xyz[a];
    }
    source->analog.append(bytes_.substr(frame_at + 4 * m_count * value_size, analog_bytes));
  }
  if (zero_points > 0) {
    warn(Quirk::zero_point, fmt::format("{} point samples at exactly (0, 0, 0) with residual 0 "
                                        "taken as gaps",
                                        zero_points));
  }
  if (non_finite > 0) {
    warn(
        Quirk::non_finite_point,
        fmt::format("{} point samples with NaN or infinite coordinates taken as gaps", non_finite));
  }
  clip.warnings = std::move(warnings_);
  clip.c3d_source = std::move(source);
  return clip;
}

}  // namespace

Result<Clip> parse(std::string_view bytes, std::string_view name, const ReadLimits& limits) {
  return Reader(bytes, name, limits).read();
}

Result<Clip> read_file(const std::filesystem::path& path, const ReadLimits& limits) {
  std::error_code ec;
  const auto size = std::filesystem::file_size(path, ec);
  if (!ec && static_cast<long long>(size) > limits.max_file_bytes) {
    return Error{
        fmt::format("{}: byte 0: the file's {} bytes exceed the limit of {} "
                    "(c3d::ReadLimits::max_file_bytes)",
                    path.string(), size, limits.max_file_bytes)};
  }
  Result<std::string> bytes = read_text_file(path);
  if (!bytes) return bytes.error();
  return parse(*bytes, path.string(), limits);
}

}  // namespace keyfit::c3d
