#include "keyfit/curve.h"

#include <algorithm>
#include <cmath>

namespace keyfit {

std::array<double, 4> hermite_basis(double u) {
  const double u2 = u * u;
  const double u3 = u2 * u;
  return {2 * u3 - 3 * u2 + 1, -2 * u3 + 3 * u2, u3 - 2 * u2 + u, u3 - u2};
}

Vec2 HermiteSegment::at(double u) const {
  // Written as p0 + h01 (p1 - p0) + ... (h00 = 1 - h01): a flat segment (p0 = p1, zero
  // tangents) then evaluates to exactly p0, so a hold stays exactly still.
  const auto h = hermite_basis(u);
  return {p0.frame + h[1] * (p1.frame - p0.frame) + h[2] * t0.frame + h[3] * t1.frame,
          p0.value + h[1] * (p1.value - p0.value) + h[2] * t0.value + h[3] * t1.value};
}

BezierSegment BezierSegment::from_hermite(const HermiteSegment& s) {
  return {{{s.p0,
            {s.p0.frame + s.t0.frame / 3, s.p0.value + s.t0.value / 3},
            {s.p1.frame - s.t1.frame / 3, s.p1.value - s.t1.value / 3},
            s.p1}}};
}

Vec2 BezierSegment::at(double u) const {
  std::array<Vec2, 4> p = points;
  for (int level = 3; level > 0; --level) {
    for (int i = 0; i < level; ++i) {
      p[i] = {p[i].frame + u * (p[i + 1].frame - p[i].frame),
              p[i].value + u * (p[i + 1].value - p[i].value)};
    }
  }
  return p[0];
}

bool is_monotonic_segment(const HermiteSegment& s) {
  const double a = s.t0.frame;
  const double b = s.t1.frame;
  const double d = s.p1.frame - s.p0.frame;
  return d > 0 && a > 0 && b > 0 && a + b - std::sqrt(a * b) < 3 * d;
}

namespace {

// The frame part as a cubic in u: x(u) = c0 + c1 u + c2 u^2 + c3 u^3.
struct FramePolynomial {
  double c0, c1, c2, c3;

  explicit FramePolynomial(const HermiteSegment& s)
      : c0(s.p0.frame),
        c1(s.t0.frame),
        c2(-3 * s.p0.frame + 3 * s.p1.frame - 2 * s.t0.frame - s.t1.frame),
        c3(2 * s.p0.frame - 2 * s.p1.frame + s.t0.frame + s.t1.frame) {}
  double at(double u) const { return c0 + u * (c1 + u * (c2 + u * c3)); }
  double slope(double u) const { return c1 + u * (2 * c2 + u * 3 * c3); }
};

}  // namespace

double solve_parameter(const HermiteSegment& segment, double frame) {
  const FramePolynomial x(segment);
  if (frame <= segment.p0.frame) return 0.0;
  if (frame >= segment.p1.frame) return 1.0;
  // Newton's method kept inside a shrinking bracket [lo, hi], with bisection whenever a step
  // would leave it: x is increasing, so the bracket always holds the root.
  double lo = 0.0;
  double hi = 1.0;
  double u = (frame - segment.p0.frame) / (segment.p1.frame - segment.p0.frame);
  for (int iteration = 0; iteration < 100; ++iteration) {
    const double f = x.at(u) - frame;
    if (f < 0)
      lo = u;
    else
      hi = u;
    if (std::abs(f) < 1e-13 * std::max(1.0, std::abs(frame)) || hi - lo < 1e-15) break;
    const double slope = x.slope(u);
    double next = slope > 0 ? u - f / slope : 0.5 * (lo + hi);
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    u = next;
  }
  return u;
}

namespace {

struct SubdivisionPiece {
  double x0, x1, x2, x3;  // Bezier control points of the frame part
  double u0, u1;          // the piece's parameter range in the whole segment
};

void subdivide(const SubdivisionPiece& piece, int first, int last, double tolerance, int depth,
               int offset, std::span<double> parameters) {
  if (first > last) return;
  const double span = piece.x3 - piece.x0;
  const bool linear = std::abs(piece.x1 - (2 * piece.x0 + piece.x3) / 3) <= tolerance &&
                      std::abs(piece.x2 - (piece.x0 + 2 * piece.x3) / 3) <= tolerance;
  if (linear || depth >= 48 || span <= 0) {
    for (int f = first; f <= last; ++f) {
      double s = span > 0 ? std::clamp((f - piece.x0) / span, 0.0, 1.0) : 0.5;
      // Two Newton steps on the piece's own cubic polish the linear reading, so the value
      // error no longer scales with the tolerance: a search cannot exploit it.
      for (int step = 0; step < 2 && span > 0; ++step) {
        const double t = 1 - s;
        const double x = t * t * t * piece.x0 + 3 * t * t * s * piece.x1 +
                         3 * t * s * s * piece.x2 + s * s * s * piece.x3;
        const double slope =
            3 * (t * t * (piece.x1 - piece.x0) + 2 * t * s * (piece.x2 - piece.x1) +
                 s * s * (piece.x3 - piece.x2));
        if (!(slope > 0)) break;
        s = std::clamp(s - (x - f) / slope, 0.0, 1.0);
      }
      parameters[f - offset] = piece.u0 + s * (piece.u1 - piece.u0);
    }
    return;
  }
  // de Casteljau at 1/2.
  const double a = 0.5 * (piece.x0 + piece.x1);
  const double b = 0.5 * (piece.x1 + piece.x2);
  const double c = 0.5 * (piece.x2 + piece.x3);
  const double d = 0.5 * (a + b);
  const double e = 0.5 * (b + c);
  const double mid = 0.5 * (d + e);
  const double umid = 0.5 * (piece.u0 + piece.u1);
  // Frames up to the middle go left, the rest right.
  int split = static_cast<int>(std::floor(mid));
  split = std::clamp(split, first - 1, last);
  subdivide({piece.x0, a, d, mid, piece.u0, umid}, first, split, tolerance, depth + 1, offset,
            parameters);
  subdivide({mid, e, c, piece.x3, umid, piece.u1}, split + 1, last, tolerance, depth + 1, offset,
            parameters);
}

}  // namespace

void subdivide_parameters(const HermiteSegment& segment, int first, int count, double tolerance,
                          std::span<double> parameters) {
  const BezierSegment bezier = BezierSegment::from_hermite(segment);
  subdivide({bezier.points[0].frame, bezier.points[1].frame, bezier.points[2].frame,
             bezier.points[3].frame, 0.0, 1.0},
            first, first + count - 1, tolerance, 0, first, parameters);
}

double evaluate(std::span<const Key> keys, double frame) {
  if (keys.empty()) return 0.0;
  if (frame <= keys.front().frame) return keys.front().value;
  if (frame >= keys.back().frame) return keys.back().value;
  // The segment whose span holds the frame.
  const auto after = std::upper_bound(keys.begin(), keys.end(), frame,
                                      [](double f, const Key& key) { return f < key.frame; });
  const Key& a = *(after - 1);
  const Key& b = *after;
  const HermiteSegment segment = HermiteSegment::between(a, b);
  return segment.at(solve_parameter(segment, frame)).value;
}

void sample(std::span<const Key> keys, std::span<double> out) {
  if (keys.empty()) {
    std::fill(out.begin(), out.end(), 0.0);
    return;
  }
  std::size_t k = 0;
  for (std::size_t f = 0; f < out.size(); ++f) {
    const double frame = static_cast<double>(f);
    if (frame <= keys.front().frame) {
      out[f] = keys.front().value;
      continue;
    }
    if (frame >= keys.back().frame) {
      out[f] = keys.back().value;
      continue;
    }
    while (k + 1 < keys.size() && keys[k + 1].frame <= frame) ++k;
    const HermiteSegment segment = HermiteSegment::between(keys[k], keys[k + 1]);
    out[f] = segment.at(solve_parameter(segment, frame)).value;
  }
}

}  // namespace keyfit
