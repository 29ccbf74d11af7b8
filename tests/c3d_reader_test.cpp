// The C3D reader on tiny files built byte by byte (c3d_builder.h): every processor type and
// storage, scale, LABELS2, gaps, each repaired quirk with its warning and every error with its
// byte offset.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "c3d_builder.h"
#include "keyfit/io/c3d.h"

namespace keyfit {
namespace {

using testing::C3dBuilder;
using testing::C3dBytes;

// Two points over three frames; B is a gap in frame 1.
C3dBuilder two_points(std::uint8_t processor, double scale) {
  C3dBuilder b;
  b.processor = processor;
  b.scale = scale;
  b.labels = {"A", "B"};
  b.frames = 3;
  for (int f = 0; f < 3; ++f) {
    b.points.push_back({10.0 + f, -20.5 + f, 300.25, 1.0});
    b.points.push_back({-5.0 * f, 7.5, 0.5 * f + 1, f == 1 ? -1.0 : 2.0});
  }
  return b;
}

Clip read_ok(const std::string& bytes) {
  Result<Clip> clip = c3d::parse(bytes, "t.c3d");
  EXPECT_TRUE(clip.ok()) << (clip ? "" : clip.error().message);
  return clip ? std::move(*clip) : Clip{};
}

std::string error_of(const std::string& bytes, const c3d::ReadLimits& limits = {}) {
  Result<Clip> clip = c3d::parse(bytes, "t.c3d", limits);
  EXPECT_FALSE(clip.ok());
  return clip ? std::string() : clip.error().message;
}

bool has_warning(const Clip& clip, std::string_view quirk) {
  for (const std::string& w : clip.warnings) {
    if (w.find("[quirk " + std::string(quirk) + "]") != std::string::npos) return true;
  }
  return false;
}

struct Encoding {
  std::uint8_t processor;
  double scale;
};

class C3dEncodings : public ::testing::TestWithParam<Encoding> {};

TEST_P(C3dEncodings, ReadsPointsGapsRateAndUnits) {
  const Encoding e = GetParam();
  const C3dBuilder built = two_points(e.processor, e.scale);
  const Clip clip = read_ok(built.build().bytes);
  ASSERT_EQ(clip.frame_count, 3);
  ASSERT_EQ(clip.markers.names, (std::vector<std::string>{"A", "B"}));
  EXPECT_DOUBLE_EQ(clip.frame_time, 0.01);
  EXPECT_EQ(clip.length_unit, LengthUnit::millimetre);
  EXPECT_TRUE(clip.skeleton.joints.empty());
  EXPECT_TRUE(clip.warnings.empty()) << clip.warnings.front();
  // Integer storage keeps values to within half the scale; float storage to float precision.
  const double tolerance = e.scale > 0 ? e.scale / 2 + 1e-9 : 1e-4;
  for (int f = 0; f < 3; ++f) {
    for (int m = 0; m < 2; ++m) {
      const auto& p = built.points[static_cast<std::size_t>(f * 2 + m)];
      const bool gap = p[3] < 0;
      EXPECT_EQ(clip.marker_valid(m)[f], gap ? 0 : 1) << "frame " << f << " point " << m;
      for (int a = 0; a < 3; ++a) {
        EXPECT_NEAR(clip.marker_channel(m, a)[f], gap ? 0.0 : p[a], tolerance)
            << "frame " << f << " point " << m << " axis " << a;
      }
    }
  }
  ASSERT_TRUE(clip.c3d_source);
  EXPECT_EQ(static_cast<int>(clip.c3d_source->processor), e.processor);
  EXPECT_EQ(clip.c3d_source->storage, e.scale < 0 ? c3d::Storage::floating : c3d::Storage::integer);
}

INSTANTIATE_TEST_SUITE_P(C3dReader, C3dEncodings,
                         ::testing::Values(Encoding{84, -0.1}, Encoding{84, 0.01},
                                           Encoding{85, -0.1}, Encoding{85, 0.01},
                                           Encoding{86, -0.1}, Encoding{86, 0.01}));

TEST(C3dReader, IntegerStorageMultipliesByTheScale) {
  C3dBuilder b = two_points(84, 0.5);
  const Clip clip = read_ok(b.build().bytes);
  // 10 / 0.5 = 20 stored; read back 20 * 0.5.
  EXPECT_DOUBLE_EQ(clip.marker_channel(0, 0)[0], 10.0);
  EXPECT_DOUBLE_EQ(clip.marker_channel(0, 1)[0], -20.5);
}

TEST(C3dReader, LabelsContinueInLabels2) {
  C3dBuilder b;
  b.frames = 1;
  for (int m = 0; m < 300; ++m) {
    b.labels.push_back("M" + std::to_string(m));
    b.points.push_back({1.0 * m, 0, 0, 0.5});
  }
  const Clip clip = read_ok(b.build().bytes);
  ASSERT_EQ(clip.markers.count(), 300);
  EXPECT_EQ(clip.markers.names[254], "M254");
  EXPECT_EQ(clip.markers.names[255], "M255");
  EXPECT_EQ(clip.markers.names[299], "M299");
  EXPECT_DOUBLE_EQ(clip.marker_channel(299, 0)[0], 299.0);
}

TEST(C3dReader, AnalogIsKeptByteForByte) {
  C3dBuilder b = two_points(84, -0.1);
  b.analog_channels = 2;
  b.analog_samples = 3;
  for (int i = 0; i < 3 * 6; ++i) b.analog.push_back(0.25 * i);
  const C3dBytes built = b.build();
  const Clip clip = read_ok(built.bytes);
  ASSERT_TRUE(clip.c3d_source);
  EXPECT_EQ(clip.c3d_source->analog_channels, 2);
  EXPECT_DOUBLE_EQ(clip.c3d_source->analog_rate, 300.0);
  ASSERT_EQ(clip.c3d_source->analog.size(), 3u * 6 * 4);
  // Frame 1's analog bytes follow its two points (8 floats) in the file.
  const std::size_t frame1 = built.data_start + (8 + 6) * 4 + 8 * 4;
  EXPECT_EQ(clip.c3d_source->analog.substr(24, 24), built.bytes.substr(frame1, 24));
  EXPECT_TRUE(clip.warnings.empty());
}

TEST(C3dReader, ZeroPointWithZeroResidualIsAGap) {
  C3dBuilder b = two_points(84, -0.1);
  b.points[0] = {0, 0, 0, 0};
  const Clip clip = read_ok(b.build().bytes);
  EXPECT_EQ(clip.marker_valid(0)[0], 0);
  EXPECT_TRUE(has_warning(clip, "zero_point"));
}

TEST(C3dReader, NonFiniteCoordinatesAreGaps) {
  C3dBuilder b = two_points(84, -0.1);
  b.points[2] = {std::numeric_limits<double>::quiet_NaN(), 1, 2, 0.5};
  const Clip clip = read_ok(b.build().bytes);
  EXPECT_EQ(clip.marker_valid(0)[1], 0);
  EXPECT_EQ(clip.marker_channel(0, 0)[1], 0.0);
  EXPECT_TRUE(has_warning(clip, "non_finite_point"));
}

TEST(C3dReader, RepeatedAndEmptyLabelsAreRenamed) {
  C3dBuilder b;
  b.labels = {"A", "A", "", "A_2"};
  b.frames = 1;
  for (int m = 0; m < 4; ++m) b.points.push_back({1, 2, 3, 0});
  const Clip clip = read_ok(b.build().bytes);
  EXPECT_EQ(clip.markers.names, (std::vector<std::string>{"A", "A_3", "point3", "A_2"}));
  EXPECT_TRUE(has_warning(clip, "duplicate_label"));
  EXPECT_TRUE(has_warning(clip, "empty_label"));
}

TEST(C3dReader, UnknownUnitIsWarnedAndUnset) {
  C3dBuilder b = two_points(84, -0.1);
  b.units = "furlong";
  const Clip clip = read_ok(b.build().bytes);
  EXPECT_FALSE(clip.length_unit);
  EXPECT_TRUE(has_warning(clip, "unknown_unit"));
}

TEST(C3dReader, EventsAreIgnoredWithAWarning) {
  C3dBuilder b = two_points(84, -0.1);
  b.header_events = 2;
  b.extra_int16["EVENT:USED"] = 3;
  const Clip clip = read_ok(b.build().bytes);
  ASSERT_TRUE(has_warning(clip, "events_ignored"));
  EXPECT_NE(clip.warnings.front().find("2 events in the header and 3 in EVENT:USED"),
            std::string::npos)
      << clip.warnings.front();
}

TEST(C3dReader, TruncatedDataReadsTheCompleteFrames) {
  const C3dBytes built = two_points(84, -0.1).build();
  // Two frames and half of the third.
  const std::string cut = built.bytes.substr(0, built.data_start + 2 * 32 + 16);
  const Clip clip = read_ok(cut);
  EXPECT_EQ(clip.frame_count, 2);
  ASSERT_TRUE(has_warning(clip, "truncated_data"));
  EXPECT_EQ(clip.warnings.front(),
            "t.c3d: byte " + std::to_string(built.data_start + 64) +
                ": the header claims 3 frames, the file ends after 2 complete ones; those "
                "read [quirk truncated_data]");
}

TEST(C3dReader, HeaderWinsOverMismatchedParameters) {
  C3dBytes built = two_points(84, -0.1).build();
  std::string& b = built.bytes;
  testing::put_u16(b, built.data_at["POINT:FRAMES"], 4, 84);
  testing::put_u16(b, built.data_at["POINT:DATA_START"], 0, 84);
  testing::put_u16(b, built.data_at["POINT:USED"], 3, 84);
  testing::put_f32(b, 20, 50.0, 84);   // header rate; POINT:RATE says 100
  testing::put_f32(b, 12, -0.25, 84);  // header scale; POINT:SCALE says -0.1
  const Clip clip = read_ok(b);
  EXPECT_EQ(clip.frame_count, 3);
  EXPECT_EQ(clip.markers.count(), 2);
  EXPECT_DOUBLE_EQ(clip.frame_time, 0.01);
  for (const char* quirk : {"frame_count_mismatch", "data_start_mismatch", "point_count_mismatch",
                            "rate_mismatch", "scale_mismatch"}) {
    EXPECT_TRUE(has_warning(clip, quirk)) << quirk;
  }
}

TEST(C3dReader, AnalogCountMismatchUsesTheHeader) {
  C3dBuilder b = two_points(84, -0.1);
  b.analog_channels = 2;
  b.analog_samples = 2;
  b.analog.assign(3 * 4, 1.0);
  C3dBytes built = b.build();
  testing::put_u16(built.bytes, built.data_at["ANALOG:USED"], 5, 84);
  const Clip clip = read_ok(built.bytes);
  EXPECT_EQ(clip.c3d_source->analog_channels, 2);
  EXPECT_TRUE(has_warning(clip, "analog_mismatch"));
  EXPECT_DOUBLE_EQ(clip.marker_channel(1, 1)[2], 7.5);
}

TEST(C3dReader, ParametersRunningPastTheirBlockCountAreReadToTheData) {
  C3dBytes built = two_points(84, -0.1).build();
  // The section is one block; claim none, as a writer that forgets to count does.
  built.bytes[512 + 2] = 0;
  const Clip clip = read_ok(built.bytes);
  EXPECT_EQ(clip.markers.count(), 2);
  EXPECT_TRUE(has_warning(clip, "parameter_blocks_overrun"));
}

TEST(C3dReader, CorruptGroupEndsTheParameters) {
  C3dBytes built = two_points(84, -0.1).build();
  std::string& b = built.bytes;
  // The ANALOG group's record: a name of control bytes and next offset -1.
  const std::size_t group = 512 + 4 + 2 + 5 + 2 + 1;  // after "POINT" (name, offset, desc)
  ASSERT_EQ(b.substr(group + 2, 6), "ANALOG");
  b.replace(group + 2, 6, std::string("\x01\x02\x03\x04\x05\x06", 6));
  testing::put_u16(b, group + 8, 0xFFFF, 84);
  const Clip clip = read_ok(b);
  ASSERT_TRUE(has_warning(clip, "corrupt_group"));
  EXPECT_NE(clip.warnings.front().find("byte " + std::to_string(group)), std::string::npos)
      << clip.warnings.front();
  // Without its parameters (after the group) the header's values are used, warned.
  EXPECT_EQ(clip.markers.names, (std::vector<std::string>{"point1", "point2"}));
}

TEST(C3dReader, OrphanParameterIsIgnored) {
  C3dBytes built = two_points(84, -0.1).build();
  built.bytes[built.record_at["POINT:UNITS"] + 1] = 9;  // group id 9: no such group
  const Clip clip = read_ok(built.bytes);
  EXPECT_FALSE(clip.length_unit);
  EXPECT_TRUE(has_warning(clip, "orphan_parameter"));
}

TEST(C3dReader, DuplicateParameterKeepsTheFirst) {
  C3dBuilder b = two_points(84, -0.1);
  b.extra_int16["POINT:USED"] = 7;
  const Clip clip = read_ok(b.build().bytes);
  EXPECT_TRUE(has_warning(clip, "duplicate_parameter"));
  EXPECT_FALSE(has_warning(clip, "point_count_mismatch"));
}

TEST(C3dReader, UnterminatedParametersAreWarned) {
  C3dBytes built = two_points(84, -0.1).build();
  // The last record (ANALOG:RATE) points 3 bytes short of the section's end instead of 0.
  const std::size_t offset_at = built.record_at["ANALOG:RATE"] + 2 + 4;
  const std::size_t end = built.data_start;
  testing::put_u16(built.bytes, offset_at, static_cast<std::uint16_t>(end - 1 - offset_at), 84);
  const Clip clip = read_ok(built.bytes);
  EXPECT_TRUE(has_warning(clip, "parameters_unterminated"));
}

// ----- errors, each naming its byte offset

TEST(C3dReaderErrors, ShortFile) {
  EXPECT_EQ(error_of(std::string(100, '\0')),
            "t.c3d: byte 0: a C3D file starts with a 512-byte header; the file has 100 bytes");
}

TEST(C3dReaderErrors, WrongKey) {
  std::string b = two_points(84, -0.1).build().bytes;
  b[1] = 0x51;
  EXPECT_EQ(error_of(b),
            "t.c3d: byte 1: not a C3D file: the header's key byte is 0x51 "
            "(expected 0x50)");
}

TEST(C3dReaderErrors, ParameterBlockInTheHeader) {
  std::string b = two_points(84, -0.1).build().bytes;
  b[0] = 1;
  EXPECT_EQ(error_of(b),
            "t.c3d: byte 0: the parameter section's block is 1 (expected 2 or "
            "more: block 1 is the header)");
}

TEST(C3dReaderErrors, ParameterBlockBeyondTheFile) {
  std::string b = two_points(84, -0.1).build().bytes;
  b[0] = 100;
  EXPECT_EQ(error_of(b),
            "t.c3d: byte 0: the parameter section (block 100, byte 50688) starts "
            "beyond the file's 1536 bytes");
}

TEST(C3dReaderErrors, UnknownProcessor) {
  std::string b = two_points(84, -0.1).build().bytes;
  b[515] = 99;
  EXPECT_EQ(error_of(b),
            "t.c3d: byte 515: parameter section: unknown processor type 99 "
            "(expected 84 Intel, 85 DEC or 86 SGI/MIPS)");
}

TEST(C3dReaderErrors, NoPoints) {
  C3dBuilder builder;
  builder.frames = 1;
  EXPECT_EQ(error_of(builder.build().bytes),
            "t.c3d: byte 2: the header lists no 3D points; keyfit reads marker trajectories");
}

TEST(C3dReaderErrors, ZeroScale) {
  C3dBytes built = two_points(84, -0.1).build();
  testing::put_f32(built.bytes, built.data_at["POINT:SCALE"], 0.0, 84);
  testing::put_f32(built.bytes, 12, 0.0, 84);
  EXPECT_EQ(error_of(built.bytes), "t.c3d: byte " + std::to_string(built.data_at["POINT:SCALE"]) +
                                       ": the point scale 0 is not a finite non-zero number");
}

TEST(C3dReaderErrors, NoFrameRate) {
  C3dBytes built = two_points(84, -0.1).build();
  testing::put_f32(built.bytes, built.data_at["POINT:RATE"], 0.0, 84);
  testing::put_f32(built.bytes, 20, -3.0, 84);
  EXPECT_EQ(error_of(built.bytes),
            "t.c3d: byte 20: the frame rate -3 Hz (header, and "
            "POINT:RATE) is not a positive number");
}

TEST(C3dReaderErrors, LastFrameBeforeFirst) {
  std::string b = two_points(84, -0.1).build().bytes;
  testing::put_u16(b, 6, 10, 84);
  EXPECT_EQ(error_of(b),
            "t.c3d: byte 8: the header's last frame 3 comes before its first frame 10");
}

TEST(C3dReaderErrors, NoCompleteFrame) {
  const C3dBytes built = two_points(84, -0.1).build();
  const std::string cut = built.bytes.substr(0, built.data_start + 20);
  EXPECT_EQ(error_of(cut), "t.c3d: byte " + std::to_string(built.data_start) +
                               ": the data section holds no complete frame: each takes 32 "
                               "bytes, 20 remain (the header claims 3 frames)");
}

TEST(C3dReaderErrors, DataBeforeParameters) {
  std::string b = two_points(84, -0.1).build().bytes;
  testing::put_u16(b, 16, 2, 84);
  EXPECT_EQ(error_of(b),
            "t.c3d: byte 16: the data section's block is 2; it must follow the "
            "parameter section (block 2)");
}

TEST(C3dReaderErrors, ParameterDataPastTheSection) {
  C3dBytes built = two_points(84, -0.1).build();
  // POINT:LABELS claims 200 x 2 chars: beyond the section and the data.
  const std::size_t labels = built.data_at["POINT:LABELS"];
  built.bytes[labels - 2] = static_cast<char>(200);
  built.bytes[labels - 1] = static_cast<char>(200);
  EXPECT_EQ(error_of(built.bytes.substr(0, built.data_start)),
            "t.c3d: byte " + std::to_string(labels) +
                ": parameter section: parameter 'LABELS': its data (40000 bytes) runs past the "
                "section's end at byte 1024");
}

TEST(C3dReaderErrors, BadParameterType) {
  C3dBytes built = two_points(84, -0.1).build();
  const std::size_t type_at = built.data_at["POINT:RATE"] - 2;
  built.bytes[type_at] = 3;
  EXPECT_EQ(error_of(built.bytes), "t.c3d: byte " + std::to_string(type_at) +
                                       ": parameter section: parameter 'RATE' has data type 3 "
                                       "(expected -1, 1, 2 or 4)");
}

TEST(C3dReaderErrors, EachLimitHasItsOwnMessage) {
  const std::string b = two_points(84, -0.1).build().bytes;
  c3d::ReadLimits points;
  points.max_points = 1;
  EXPECT_EQ(error_of(b, points),
            "t.c3d: byte 2: 2 points exceed the limit of 1 (c3d::ReadLimits::max_points)");
  c3d::ReadLimits frames;
  frames.max_frames = 2;
  EXPECT_EQ(error_of(b, frames),
            "t.c3d: byte 8: 3 frames exceed the limit of 2 (c3d::ReadLimits::max_frames)");
  c3d::ReadLimits samples;
  samples.max_samples = 5;
  EXPECT_EQ(error_of(b, samples),
            "t.c3d: byte 2: 2 points x 3 frames exceed the limit of 5 "
            "samples (c3d::ReadLimits::max_samples)");
  c3d::ReadLimits bytes;
  bytes.max_file_bytes = 1000;
  EXPECT_EQ(error_of(b, bytes),
            "t.c3d: byte 0: the file's 1536 bytes exceed the limit of 1000 "
            "(c3d::ReadLimits::max_file_bytes)");
}

TEST(C3dReaderErrors, EveryCutOfAFileEndsInAnErrorOrAWarnedRepair) {
  C3dBuilder builder = two_points(86, 0.01);
  builder.analog_channels = 1;
  builder.analog_samples = 2;
  builder.analog.assign(6, 3.0);
  const C3dBytes built = builder.build();
  const std::string& b = built.bytes;
  const std::size_t data_end = built.data_start + 3 * (2 * 4 + 2) * 2;  // 3 frames, int16
  for (std::size_t size = 0; size < b.size(); ++size) {
    Result<Clip> clip = c3d::parse(std::string_view(b).substr(0, size), "t.c3d");
    if (clip) {
      EXPECT_TRUE(size >= data_end || !clip->warnings.empty()) << "cut at " << size;
    } else {
      EXPECT_EQ(clip.error().message.rfind("t.c3d: byte ", 0), 0u) << clip.error().message;
    }
  }
}

// Found by c3d_fuzz: a block count past the data section's start lets the parameters run into
// bytes that are point data too (as in c3dorg_bad_parameter_section.c3d). The writer wrote its
// points over them, and its file did not read back ("parameter '...' has data type -65"). It
// now keeps every byte the parameters were read from and writes the points after them.
TEST(C3dWriterRegression, ParametersInTheDataSectionAreNotWrittenOver) {
  C3dBuilder builder = two_points(84, -0.1);
  // Point A on frame 0 is a gap whose residual's bytes, 00 00 00 ff, end the record below: its
  // next offset (0: the last record) and its data type (-1, characters).
  builder.points[0][3] = static_cast<double>(std::bit_cast<float>(std::uint32_t{0xff000000}));
  C3dBytes built = builder.build();
  std::string& b = built.bytes;
  ASSERT_EQ(built.data_start, 1024u);
  // A parameter record at byte 1000 whose 35-byte name runs into the data section: 1000 length,
  // 1001 group, 1002-1036 name, 1037-1038 next offset, 1039 type, 1040 dimensions (point B's x
  // on frame 0, 0.0), 1041 its character. The last record of the builder points at it, and the
  // block count says two blocks, to byte 1536.
  bool linked = false;
  for (const auto& [name, at] : built.record_at) {
    if (at < 512) continue;
    const std::size_t offset_at = at + 2 + static_cast<std::size_t>(std::abs(b[at]));
    if (b[offset_at] == 0 && b[offset_at + 1] == 0) {
      testing::put_u16(b, offset_at, static_cast<std::uint16_t>(1000 - offset_at), 84);
      linked = true;
    }
  }
  ASSERT_TRUE(linked);
  b[1000] = 35;
  b[1001] = 1;
  b[512 + 2] = 2;
  const Clip clip = read_ok(b);
  ASSERT_EQ(clip.frame_count, 3);
  ASSERT_EQ(clip.markers.valid[0], 0);
  Result<std::string> written = c3d::format(clip);
  ASSERT_TRUE(written.ok()) << written.error().message;
  // The record's bytes, the data section's first 18 included, are kept; the points follow, in
  // block 4.
  EXPECT_EQ(written->substr(1000, 42), b.substr(1000, 42));
  EXPECT_EQ((*written)[16], 4) << "the data section's block (header word 9)";
  const Clip back = read_ok(*written);
  EXPECT_EQ(back.markers.names, clip.markers.names);
  EXPECT_EQ(back.markers.valid, clip.markers.valid);
  EXPECT_EQ(back.markers.samples, clip.markers.samples);
}

TEST(C3dWriterRegression, ValuesOtherRecordsAlsoReadAreNotPatched) {
  // Found by c3d_fuzz: a damaged section whose POINT:LABELS data runs over the POINT:FRAMES
  // record. Patching FRAMES to the frame count changed a marker's name in the written file.
  // Here the FRAMES record (its value 99 against the header's 3 frames) lies inside label B,
  // and LABELS' next offset points at it, so both records read the same bytes.
  const std::string frames_record(
      "\x06\x01"
      "FRAMES\x00\x00\x02\x00\x63\x00\x00",
      15);
  C3dBuilder builder = two_points(84, -0.1);
  builder.omit = {"POINT:FRAMES"};
  builder.labels = {"A", frames_record};
  C3dBytes built = builder.build();
  std::string& b = built.bytes;
  const std::size_t labels_at = built.record_at.at("POINT:LABELS");
  const std::size_t labels_next_at = labels_at + 2 + 6;  // after the length, id and "LABELS"
  const std::size_t following = labels_next_at + static_cast<std::uint8_t>(b[labels_next_at]) +
                                256 * static_cast<std::uint8_t>(b[labels_next_at + 1]);
  const std::size_t planted = built.data_at.at("POINT:LABELS") + frames_record.size();
  testing::put_u16(b, labels_next_at, static_cast<std::uint16_t>(planted - labels_next_at), 84);
  testing::put_u16(b, planted + 8, static_cast<std::uint16_t>(following - (planted + 8)), 84);

  const Clip clip = read_ok(b);
  ASSERT_EQ(clip.frame_count, 3);
  ASSERT_EQ(clip.markers.names.at(1), b.substr(planted, 13)) << "its trailing NULs trimmed";
  ASSERT_TRUE(std::any_of(clip.warnings.begin(), clip.warnings.end(), [](const std::string& w) {
    return w.find("POINT:FRAMES says 99 frames") != std::string::npos;
  }));
  Result<std::string> written = c3d::format(clip);
  ASSERT_TRUE(written.ok()) << written.error().message;
  const Clip back = read_ok(*written);
  EXPECT_EQ(back.markers.names, clip.markers.names);
  EXPECT_EQ(back.markers.valid, clip.markers.valid);
  EXPECT_EQ(back.markers.samples, clip.markers.samples);
}

TEST(C3dReaderErrors, FlippedBytesEndInAnErrorOrAValidClip) {
  C3dBuilder builder = two_points(84, -0.1);
  builder.analog_channels = 1;
  builder.analog_samples = 1;
  builder.analog.assign(3, 2.0);
  const std::string original = builder.build().bytes;
  std::uint32_t state = 12345;
  const auto next = [&] {
    state = state * 1664525u + 1013904223u;
    return state >> 8;
  };
  for (int run = 0; run < 3000; ++run) {
    std::string b = original;
    for (int k = 0; k < 1 + run % 4; ++k) {
      // Mostly the header and parameters, where the counts and offsets are.
      const std::size_t at = next() % (run % 3 == 0 ? b.size() : 1100);
      b[at] = static_cast<char>(next());
    }
    Result<Clip> clip = c3d::parse(b, "t.c3d");
    if (!clip) {
      EXPECT_EQ(clip.error().message.rfind("t.c3d: byte ", 0), 0u) << clip.error().message;
      continue;
    }
    ASSERT_TRUE(validate_clip(*clip).ok())
        << "run " << run << ": " << validate_clip(*clip).error().message;
    Result<std::string> written = c3d::format(*clip);
    if (written) {
      EXPECT_TRUE(c3d::parse(*written, "w.c3d").ok()) << "run " << run;
    }
  }
}

}  // namespace
}  // namespace keyfit
