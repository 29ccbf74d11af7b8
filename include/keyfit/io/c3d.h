// C3D (c3d.org) marker trajectories: reading and writing.
//
// Reading: the header, the parameter section and the 3D point data of files written by Intel
// (PC), DEC (VAX) and SGI/MIPS processors, with integer storage (POINT:SCALE > 0, each value
// times the scale) or float storage (POINT:SCALE < 0). Points become Clip::markers, named by
// POINT:LABELS, LABELS2, LABELS3, ... (an empty or repeated label is renamed, with a
// warning); the frame time comes from POINT:RATE, the unit from POINT:UNITS. A point whose
// residual (the fourth word) is negative is a gap; see docs/c3d-quirks.md for the vendors'
// other markings. Analog samples are read past and kept, byte for byte, for the writer; events
// are ignored with a warning. What the reader repaired or ignored is in Clip::warnings.
//
// Errors name the file and the byte offset: "x.c3d: byte 515: parameter section: unknown
// processor type 99 (expected 84 Intel, 85 DEC or 86 SGI/MIPS)". No input crashes the reader
// or makes it allocate more than the file's size warrants: every count is checked against the
// bytes present and against ReadLimits before anything is allocated.
//
// Writing (format): a clip read from a C3D (Clip::c3d_source set, the same markers and frame
// count) is written in the source's layout: its header, parameter section, processor type,
// storage and scale, its analog bytes unchanged, the points replaced by the clip's. Any other
// marker clip is written as a fresh, minimal C3D: Intel float, a POINT and an ANALOG group, no
// analog data. Details in docs/user-guide.md ("C3D").
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "keyfit/clip.h"
#include "keyfit/result.h"

namespace keyfit::c3d {

// The processor type byte of the parameter section: the byte order and float format of every
// number in the file.
enum class Processor : std::uint8_t {
  intel = 84,  // little-endian, IEEE floats
  dec = 85,    // little-endian 16-bit words, VAX F floats
  sgi = 86,    // big-endian (SGI/MIPS), IEEE floats
};
std::string_view processor_name(Processor processor);  // "Intel", "DEC", "SGI/MIPS"

enum class Storage : std::uint8_t { integer, floating };
std::string_view storage_name(Storage storage);  // "integer", "float"

// Limits that keep a hostile file from asking for absurd allocations; each has its own
// message ("x.c3d: byte 2: 70000 points exceed the limit of 65535 (c3d::ReadLimits::max_points)").
struct ReadLimits {
  int max_points = 65535;             // 3D points (the header's word 2 can hold no more)
  int max_frames = 65535;             // frames read (the header's frame words hold no more)
  long long max_samples = 1LL << 27;  // points x frames read
  long long max_file_bytes = 1LL << 31;
};

// What the writer needs of the file a clip came from, so that it can write the same layout
// (kept by Clip::c3d_source). Offsets are into `prefix`.
struct Source {
  Processor processor = Processor::intel;
  Storage storage = Storage::floating;
  double scale = -1.0;      // POINT:SCALE as read (negative: float storage)
  std::string prefix;       // every byte before the data section: header, parameters
  int parameter_block = 2;  // 1-based 512-byte block of the parameter section
  // 1-based block of the data section as written: the header's word 9, or the block after the
  // parameters when they run into the source's data section (prefix then ends there).
  int data_block = 3;
  int point_count = 0;           // points per frame in the data (the header's word 2)
  int frame_count = 0;           // frames read (fewer than claimed when the file is cut short)
  int analog_per_frame = 0;      // analog values per 3D frame, all channels (header word 3)
  int analog_channels = 0;       // ANALOG:USED (or from the header when absent)
  double analog_rate = 0.0;      // Hz; 0 without analog data
  std::string analog;            // frame_count x analog_per_frame values, as stored
  std::vector<float> residuals;  // the fourth word of each point, point by point, frame by frame
  // Where the writer patches the values it changes (std::string::npos when absent): the data
  // of POINT:FRAMES and POINT:DATA_START (int16 parameters; npos too when another record of a
  // damaged section reads the same bytes) and the parameter section's block count byte.
  std::size_t frames_at = std::string::npos;
  std::size_t data_start_at = std::string::npos;
  std::size_t block_count_at = std::string::npos;
};

// `name` is used in messages only (usually the file name). A fuzz target calls this.
Result<Clip> parse(std::string_view bytes, std::string_view name, const ReadLimits& limits = {});
Result<Clip> read_file(const std::filesystem::path& path, const ReadLimits& limits = {});

// The bytes of a C3D file holding the markers of a valid clip (see the file comment). Errors:
// the clip has no markers; more than 65535 frames or points; a label longer than 255 bytes;
// with integer storage, a coordinate that no longer fits a 16-bit word at the source's scale
// ("marker LASI, frame 0: y = 4012.5 mm does not fit integer storage at scale 0.1 (at most
// 3276.7); ..."): keyfit never switches a source's integer storage to float, because the
// analog data shares the storage type and stays unchanged. A point seen keeps the source's
// residual word when the source saw it too (else 0); a gap is (0, 0, 0) with residual -1.
Result<std::string> format(const Clip& clip);

}  // namespace keyfit::c3d
