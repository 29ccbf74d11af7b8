// The curve every method fits: a piecewise cubic Hermite curve in the plane (frame, value).
//
// Key k has a position (frame_k, value_k) and two tangent vectors, `in` and `out`, each
// (d frame, d value) per unit of segment parameter. The segment from key k to key k+1 is
//
//   v(u) = [u^3 u^2 u 1] * H * [P0; P1; T0; T1],  u in [0, 1],
//   H = [[2,-2,1,1], [-3,3,-2,-1], [0,0,1,0], [1,0,0,0]],
//
// with P0 = (frame_k, value_k), P1 = (frame_k+1, value_k+1), T0 = out_k, T1 = in_k+1. The
// time handles are free, as in Maya's weighted tangents and Blender's F-curves; the curve is
// a function of time only while each segment's frame part is monotonic in u, which
// is_monotonic_segment checks. Before the first key and after the last the value holds.
#pragma once

#include <array>
#include <span>
#include <vector>

namespace keyfit {

struct Vec2 {
  double frame = 0.0;
  double value = 0.0;
};

struct Key {
  double frame = 0.0;  // time in frames, 0 = first sample; fractions allowed
  double value = 0.0;  // in the channel's unit
  Vec2 in;             // tangent arriving at the key, per unit of segment parameter
  Vec2 out;            // tangent leaving the key
};

// The four Hermite basis weights (for P0, P1, T0, T1) at parameter u.
std::array<double, 4> hermite_basis(double u);

// One segment as its four Hermite inputs.
struct HermiteSegment {
  Vec2 p0, p1, t0, t1;

  static HermiteSegment between(const Key& a, const Key& b) {
    return {{a.frame, a.value}, {b.frame, b.value}, a.out, b.in};
  }
  Vec2 at(double u) const;
};

// The same segment as a cubic Bezier: B0 = P0, B1 = P0 + T0/3, B2 = P1 - T1/3, B3 = P1.
struct BezierSegment {
  std::array<Vec2, 4> points;

  static BezierSegment from_hermite(const HermiteSegment& segment);
  Vec2 at(double u) const;  // de Casteljau
};

// True when the frame part of the segment increases with u, so that each frame in
// [p0.frame, p1.frame] has exactly one value. With a = t0.frame, b = t1.frame and
// d = p1.frame - p0.frame, the derivative of the frame part is a Bernstein quadratic with
// coefficients a, 3d - a - b, b, which stays positive exactly when a > 0, b > 0 and
// a + b - sqrt(a b) < 3d.
bool is_monotonic_segment(const HermiteSegment& segment);

// The parameter u at which the segment's frame part equals `frame`, solved exactly
// (safeguarded Newton iteration to 1e-13); frame is clamped to the segment's span.
double solve_parameter(const HermiteSegment& segment, double frame);

// Evaluation at the integer frames of a segment by recursive subdivision of its Bezier form,
// as in Önder et al.: the curve is split at u = 1/2 until the frame part of a piece is linear
// to within `tolerance` frames, then the parameter of each frame inside the piece is read off
// linearly and polished by two Newton steps on the piece's cubic. Writes the parameter u of frames
// first, first+1, ..., first+count-1 into `parameters` (which must have `count` elements). The
// segment must be monotonic and the frames inside its span.
void subdivide_parameters(const HermiteSegment& segment, int first, int count, double tolerance,
                          std::span<double> parameters);

// The curve's value at `frame` (exact evaluation). `keys` must be sorted by frame and every
// segment monotonic.
double evaluate(std::span<const Key> keys, double frame);

// The curve at frames 0, 1, ..., out.size()-1 (exact evaluation, one pass).
void sample(std::span<const Key> keys, std::span<double> out);

}  // namespace keyfit
