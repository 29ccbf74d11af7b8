#include "c3d_parameters.h"

#include <fmt/format.h>

#include <algorithm>
#include <map>

#include "c3d_quirks.h"

namespace keyfit::c3d {
namespace {

char upper(char c) {
  return c >= 'a' && c <= 'z' ? static_cast<char>(c - 'a' + 'A') : c;
}

std::string upper(std::string_view text) {
  std::string out(text);
  std::transform(out.begin(), out.end(), out.begin(), [](char c) { return upper(c); });
  return out;
}

bool iequals(std::string_view a, std::string_view b) {
  return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(),
                                            [](char x, char y) { return upper(x) == upper(y); });
}

// C3D names are letters, digits and underscores; a name with anything else (control bytes) is
// garbage, as a corrupted section holds.
bool well_formed_name(std::string_view text) {
  return !text.empty() && std::all_of(text.begin(), text.end(), [](char c) {
    return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' ||
           c == ' ' || c == '-';
  });
}

std::string printable(std::string_view text) {
  std::string out;
  for (char c : text) {
    const auto byte = static_cast<unsigned char>(c);
    out += byte >= 0x20 && byte < 0x7F ? std::string(1, c) : fmt::format("\\x{:02x}", byte);
  }
  return out;
}

constexpr std::size_t kMostElements = std::size_t{1} << 40;

class SectionReader {
 public:
  explicit SectionReader(const ParameterContext& context) : c_(context) {}

  Result<ParameterSection> read();

 private:
  Error error_at(std::size_t at, std::string_view message) const {
    return Error{fmt::format("{}: byte {}: parameter section: {}", c_.name, at, message)};
  }
  void warn(Quirk quirk, std::string_view message) const {
    if (c_.warnings) c_.warnings->push_back(quirk_warning(c_.name, quirk, message));
  }
  std::uint8_t byte(std::size_t at) const { return static_cast<std::uint8_t>(c_.bytes[at]); }
  std::int8_t signed_byte(std::size_t at) const { return static_cast<std::int8_t>(byte(at)); }

  const ParameterContext& c_;
};

Result<ParameterSection> SectionReader::read() {
  const std::string_view bytes = c_.bytes;
  ParameterSection section;
  section.start = c_.start;
  if (c_.start + 4 > bytes.size()) {
    return error_at(c_.start, fmt::format("starts beyond the file's {} bytes", bytes.size()));
  }
  const std::optional<Processor> processor = processor_from_byte(byte(c_.start + 3));
  if (!processor) {
    return error_at(c_.start + 3,
                    fmt::format("unknown processor type {} (expected 84 Intel, 85 DEC or 86 "
                                "SGI/MIPS)",
                                byte(c_.start + 3)));
  }
  section.processor = *processor;
  const Numbers numbers(*processor);
  section.block_count_at = c_.start + 2;
  const std::size_t blocks = byte(c_.start + 2);
  section.claimed_end = c_.start + 512 * blocks;
  std::size_t limit = section.claimed_end;
  if (c_.data_start > c_.start) limit = std::max(limit, c_.data_start);
  limit = std::min(limit, bytes.size());

  std::map<int, std::string> groups;  // group id -> name
  struct Pending {
    int group_id;
    Parameter parameter;
  };
  std::vector<Pending> pending;
  std::size_t furthest = c_.start + 4;
  std::size_t at = c_.start + 4;
  while (true) {
    if (at + 2 > limit) {
      if (at != limit) {
        warn(Quirk::parameters_unterminated,
             fmt::format("byte {}: the parameters end without a last record; read the {} "
                         "found",
                         at, pending.size()));
      }
      break;
    }
    const std::int8_t length_byte = signed_byte(at);
    const std::int8_t id = signed_byte(at + 1);
    if (length_byte == 0) break;  // the documented end
    if (id == 0) {
      warn(Quirk::parameters_unterminated,
           fmt::format("byte {}: a record of group id 0 taken as the end of the parameters", at));
      break;
    }
    const std::size_t name_length = length_byte < 0 ? static_cast<std::size_t>(-length_byte)
                                                    : static_cast<std::size_t>(length_byte);
    const std::size_t offset_at = at + 2 + name_length;
    if (offset_at + 2 > limit) {
      return error_at(at, fmt::format("the record's name and offset run past the section's end "
                                      "at byte {}",
                                      limit));
    }
    const std::string_view name = bytes.substr(at + 2, name_length);
    const std::int16_t next = numbers.i16(bytes, offset_at);
    if (id < 0) {
      // A group: its description follows; nothing of it is needed.
      if (!well_formed_name(name) || next < 0) {
        warn(Quirk::corrupt_group,
             fmt::format("byte {}: group '{}' (id {}) with next offset {} is not a valid "
                         "group; it and what follows are ignored",
                         at, printable(name), -id, next));
        break;
      }
      if (groups.contains(-id)) {
        warn(Quirk::duplicate_parameter,
             fmt::format("byte {}: group id {} ('{}') defined again; the first ('{}') kept", at,
                         -id, printable(name), groups[-id]));
      } else {
        groups[-id] = upper(name);
      }
      furthest = std::max(furthest, offset_at + 2);
      section.records.push_back({at, offset_at + 2});
    } else {
      if (offset_at + 4 > limit) {
        return error_at(at, fmt::format("parameter '{}' runs past the section's end at byte {}",
                                        printable(name), limit));
      }
      Parameter parameter;
      parameter.name = upper(name);
      parameter.record_at = at;
      parameter.type = signed_byte(offset_at + 2);
      if (parameter.type != -1 && parameter.type != 1 && parameter.type != 2 &&
          parameter.type != 4) {
        return error_at(offset_at + 2,
                        fmt::format("parameter '{}' has data type {} (expected -1, 1, 2 or 4)",
                                    printable(name), parameter.type));
      }
      const std::size_t dimension_count = byte(offset_at + 3);
      const std::size_t dimensions_at = offset_at + 4;
      if (dimensions_at + dimension_count > limit) {
        return error_at(offset_at + 3,
                        fmt::format("parameter '{}': its {} dimensions run past the section's "
                                    "end at byte {}",
                                    printable(name), dimension_count, limit));
      }
      std::size_t elements = 1;
      for (std::size_t d = 0; d < dimension_count; ++d) {
        const int dimension = byte(dimensions_at + d);
        parameter.dimensions.push_back(dimension);
        // Saturated far above any file's size, so that 255^255 cannot overflow.
        elements = std::min(elements * static_cast<std::size_t>(dimension), kMostElements);
      }
      parameter.data_at = dimensions_at + dimension_count;
      parameter.data_size = elements * parameter.element_size();
      if (parameter.data_size > limit - parameter.data_at) {
        return error_at(parameter.data_at,
                        fmt::format("parameter '{}': its data ({} bytes) runs past the "
                                    "section's end at byte {}",
                                    printable(name), parameter.data_size, limit));
      }
      furthest = std::max(furthest, parameter.data_at + parameter.data_size);
      section.records.push_back({at, parameter.data_at + parameter.data_size});
      pending.push_back({id, std::move(parameter)});
      if (next < 0) {
        warn(Quirk::corrupt_group,
             fmt::format("byte {}: parameter '{}' has next offset {}; the parameters after it "
                         "are ignored",
                         at, printable(name), next));
        break;
      }
    }
    if (next == 0) break;  // the last record
    at = offset_at + static_cast<std::size_t>(next);
  }
  if (furthest > section.claimed_end) {
    warn(Quirk::parameter_blocks_overrun,
         fmt::format("the section's header says {} blocks (to byte {}) but its parameters run "
                     "to byte {}; read on to the data section",
                     blocks, section.claimed_end, furthest));
  }
  for (Pending& p : pending) {
    const auto group = groups.find(p.group_id);
    if (group == groups.end()) {
      warn(Quirk::orphan_parameter,
           fmt::format("byte {}: parameter '{}' belongs to group id {}, which the file does "
                       "not define; ignored",
                       p.parameter.record_at, p.parameter.name, p.group_id));
      continue;
    }
    p.parameter.group = group->second;
    if (section.find(p.parameter.group, p.parameter.name)) {
      warn(Quirk::duplicate_parameter,
           fmt::format("byte {}: parameter {}:{} defined again; the first kept",
                       p.parameter.record_at, p.parameter.group, p.parameter.name));
      continue;
    }
    section.parameters.push_back(std::move(p.parameter));
  }
  return section;
}

}  // namespace

const Parameter* ParameterSection::find(std::string_view group, std::string_view name) const {
  for (const Parameter& parameter : parameters) {
    if (iequals(parameter.group, group) && iequals(parameter.name, name)) return &parameter;
  }
  return nullptr;
}

bool ParameterSection::shared_with_another_record(const Parameter& owner, std::size_t at,
                                                  std::size_t size) const {
  return std::any_of(records.begin(), records.end(), [&](const RecordSpan& record) {
    return record.begin != owner.record_at && record.begin < at + size && at < record.end;
  });
}

Result<ParameterSection> read_parameters(const ParameterContext& context) {
  return SectionReader(context).read();
}

std::optional<double> number(std::string_view bytes, const Numbers& numbers,
                             const Parameter& parameter, std::size_t index) {
  if (parameter.type < 0 || index >= parameter.element_count()) return std::nullopt;
  const std::size_t at = parameter.data_at + index * parameter.element_size();
  switch (parameter.type) {
    case 1:
      return static_cast<double>(static_cast<std::uint8_t>(bytes[at]));
    case 2:
      return static_cast<double>(numbers.i16(bytes, at));
    default:
      return numbers.f32(bytes, at);
  }
}

std::vector<std::string> strings(std::string_view bytes, const Parameter& parameter) {
  if (parameter.type != -1) return {};
  const auto trimmed = [](std::string_view text) {
    std::size_t end = text.size();
    while (end > 0 && (text[end - 1] == ' ' || text[end - 1] == '\0')) --end;
    std::size_t begin = 0;
    while (begin < end && text[begin] == ' ') ++begin;
    return std::string(text.substr(begin, end - begin));
  };
  const std::string_view data = bytes.substr(parameter.data_at, parameter.data_size);
  if (parameter.dimensions.size() <= 1) return {trimmed(data)};
  const auto length = static_cast<std::size_t>(parameter.dimensions[0]);
  // Strings of length 0 take no bytes, so their count is bounded here, not by the file.
  constexpr std::size_t kMostEmpty = 65535;
  std::size_t count = 1;
  for (std::size_t d = 1; d < parameter.dimensions.size(); ++d) {
    count = std::min(count * static_cast<std::size_t>(parameter.dimensions[d]), kMostEmpty + 1);
  }
  std::vector<std::string> out;
  if (length == 0) return std::vector<std::string>(std::min(count, kMostEmpty));
  count = std::min(count, data.size() / length);
  out.reserve(count);
  for (std::size_t i = 0; i < count; ++i) out.push_back(trimmed(data.substr(i * length, length)));
  return out;
}

}  // namespace keyfit::c3d
