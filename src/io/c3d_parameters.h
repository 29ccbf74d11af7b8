// The parameter section of a C3D file: groups and parameters found by name, their values read
// as numbers or strings. Parsing is strict about bounds (every record inside the section, or
// a clear error naming its byte offset) and repairs what real files get wrong, each repair a
// quirk of c3d_quirks.h reported as a warning.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "c3d_numbers.h"
#include "keyfit/result.h"

namespace keyfit::c3d {

struct Parameter {
  std::string group;            // upper case, as the file spells it
  std::string name;             // upper case
  std::int8_t type = 0;         // -1 char, 1 byte, 2 int16, 4 float
  std::vector<int> dimensions;  // empty for a single value
  std::size_t record_at = 0;    // file offset of the parameter's record
  std::size_t data_at = 0;      // file offset of its data
  std::size_t data_size = 0;    // bytes of data: |type| x the product of the dimensions

  std::size_t element_size() const { return type < 0 ? 1 : static_cast<std::size_t>(type); }
  std::size_t element_count() const { return data_size / element_size(); }
};

// The bytes a record occupies that a reader interprets: its name, id and next offset, and a
// parameter's type, dimensions and data (a group's description is not read).
struct RecordSpan {
  std::size_t begin = 0;
  std::size_t end = 0;  // one past the last byte
};

struct ParameterSection {
  Processor processor = Processor::intel;
  std::size_t start = 0;           // file offset of the section (its 4-byte header)
  std::size_t claimed_end = 0;     // start + 512 x the block count its header gives
  std::size_t block_count_at = 0;  // file offset of that block count byte
  std::vector<Parameter> parameters;
  std::vector<RecordSpan> records;  // every record read, groups and ignored ones included

  // By group and name, in any letter case; null when absent.
  const Parameter* find(std::string_view group, std::string_view name) const;
  // Whether bytes [at, at + size) of `owner`'s data are also read as part of another record,
  // as in a damaged section whose records overlap: changing them would change that record.
  bool shared_with_another_record(const Parameter& owner, std::size_t at, std::size_t size) const;
};

// What read_parameters needs to know and reports.
struct ParameterContext {
  std::string_view bytes;  // the whole file
  std::string_view name;   // for messages
  std::size_t start = 0;   // file offset of the section
  // Where the parameters may run to: the data section's start when it follows the parameter
  // section (real files overrun their block count, see quirk parameter_blocks_overrun), else the
  // section's claimed end; never past the file's end.
  std::size_t data_start = 0;
  std::vector<std::string>* warnings = nullptr;
};

Result<ParameterSection> read_parameters(const ParameterContext& context);

// The value at `index` of a byte, int16 or float parameter as a double; unset when the
// parameter is a char array or has no such element.
std::optional<double> number(std::string_view bytes, const Numbers& numbers,
                             const Parameter& parameter, std::size_t index = 0);
// A char parameter's strings, trailing blanks and NULs removed: one string for 0 or 1
// dimensions; for more, the first dimension is the length of each and the others count them.
// Empty for a parameter that is not of type char.
std::vector<std::string> strings(std::string_view bytes, const Parameter& parameter);

}  // namespace keyfit::c3d
