#include "fit/hermite_lsq.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "numerics/banded.h"

namespace keyfit::fit {

void KeyLayout::set_uniform_handles() {
  const int segments = std::max(0, key_count() - 1);
  out_handle.resize(segments);
  in_handle.resize(segments);
  for (int k = 0; k < segments; ++k) {
    out_handle[k] = in_handle[k] = frames[k + 1] - frames[k];
  }
  parameters.assign(segments, {});
}

void KeyLayout::refresh_parameters(int k) {
  parameters.resize(std::max(0, key_count() - 1));
  const int a = frames[k];
  const int b = frames[k + 1];
  const double d = b - a;
  std::vector<double>& u = parameters[k];
  if (out_handle[k] == d && in_handle[k] == d) {
    u.clear();
    return;
  }
  const HermiteSegment segment{{static_cast<double>(a), 0.0},
                               {static_cast<double>(b), 0.0},
                               {out_handle[k], 0.0},
                               {in_handle[k], 0.0}};
  u.resize(b - a + 1);
  for (int f = a; f <= b; ++f) u[f - a] = solve_parameter(segment, f);
}

double segment_parameter(const KeyLayout& layout, int k, int f) {
  const int a = layout.frames[k];
  if (k < static_cast<int>(layout.parameters.size()) && !layout.parameters[k].empty()) {
    return layout.parameters[k][f - a];
  }
  return (f - a) / static_cast<double>(layout.frames[k + 1] - a);
}

namespace {

// Half-bandwidth: the unknowns of two neighbouring keys, minus one.
constexpr int kBand = 5;
using BandedSystem = numerics::BandedSpd<kBand, numerics::Factor::cholesky>;

// The four coefficients of (v_k, s_out_k, v_k+1, s_in_k+1) at parameter u of segment k.
std::array<double, 4> coefficients(const KeyLayout& layout, int k, double u) {
  const auto h = hermite_basis(u);
  return {h[0], h[2] * layout.out_handle[k], h[1], h[3] * layout.in_handle[k]};
}

}  // namespace

void solve_values(std::span<const double> data, const KeyLayout& layout,
                  std::span<const double> slope_prior, const FixedKeys& fixed, int first_key,
                  int last_key, KeyValues& values) {
  const int keys = layout.key_count();
  values.value.resize(keys, 0.0);
  values.slope_in.resize(keys, 0.0);
  values.slope_out.resize(keys, 0.0);
  if (keys == 0) return;
  // Unknown indices per key: value, slope in, slope out (equal unless a corner); -1 if fixed.
  thread_local std::vector<std::array<int, 3>> index;
  // Kept between calls, so that the many small solves of key selection do not each allocate.
  thread_local numerics::BandWorkspace workspace;
  thread_local std::vector<double> rhs;
  index.assign(keys, {-1, -1, -1});
  int n = 0;
  for (int k = first_key; k <= last_key; ++k) {
    if (!fixed.fixed.empty() && fixed.fixed[k]) continue;
    index[k][0] = n++;
    index[k][1] = n++;
    index[k][2] = values.is_corner(k) ? n++ : index[k][1];
  }
  if (n == 0) return;
  BandedSystem system(n, workspace);
  rhs.assign(n, 0.0);

  auto add_row = [&](const std::array<int, 4>& unknown, const std::array<double, 4>& c,
                     double target) {
    for (int p = 0; p < 4; ++p) {
      if (unknown[p] < 0) continue;
      rhs[unknown[p]] += c[p] * target;
      for (int q = p; q < 4; ++q) {
        if (unknown[q] >= 0) system.at(unknown[p], unknown[q]) += c[p] * c[q];
      }
    }
  };
  if (first_key == last_key) {  // a single key: its value is the frame's
    const int f = layout.frames[first_key];
    add_row({index[first_key][0], -1, -1, -1}, {1, 0, 0, 0}, data[f]);
  }
  for (int k = first_key; k < last_key; ++k) {
    const int a = layout.frames[k];
    const int b = layout.frames[k + 1];
    const std::array<int, 4> unknown = {index[k][0], index[k][2], index[k + 1][0], index[k + 1][1]};
    const std::array<double, 4> known = {values.value[k], values.slope_out[k], values.value[k + 1],
                                         values.slope_in[k + 1]};
    const int end = k + 1 == last_key ? b : b - 1;
    for (int f = a; f <= end; ++f) {
      const std::array<double, 4> c = coefficients(layout, k, segment_parameter(layout, k, f));
      double target = data[f];
      for (int p = 0; p < 4; ++p) {
        if (unknown[p] < 0) target -= c[p] * known[p];
      }
      add_row(unknown, c, target);
    }
  }
  // Slopes that no frame determines (a segment without inner frames) follow the data's slope;
  // the weight is far below that of any frame, so elsewhere it changes nothing visible.
  for (int k = first_key; k <= last_key; ++k) {
    if (index[k][0] < 0) continue;
    const int f = layout.frames[k];
    const double prior = slope_prior.empty() ? 0.0 : slope_prior[f];
    double handle = 1.0;
    if (k > 0) handle = std::max(handle, layout.in_handle[k - 1]);
    if (k + 1 < keys) handle = std::max(handle, layout.out_handle[k]);
    const double weight = 1e-8 * handle * handle;
    for (int s : {index[k][1], index[k][2]}) {
      system.at(s, s) += weight;
      rhs[s] += weight * prior;
      if (!values.is_corner(k)) break;
    }
    system.at(index[k][0], index[k][0]) += 1e-12;
  }
  system.factor();
  system.solve(rhs);
  const std::vector<double>& x = rhs;
  for (int k = first_key; k <= last_key; ++k) {
    if (index[k][0] < 0) continue;
    values.value[k] = x[index[k][0]];
    values.slope_in[k] = x[index[k][1]];
    values.slope_out[k] = x[index[k][2]];
  }
}

void evaluate_layout(const KeyLayout& layout, const KeyValues& values, int first_key, int last_key,
                     std::span<double> out) {
  const int base = layout.frames[first_key];
  if (first_key == last_key) {
    out[0] = values.value[first_key];
    return;
  }
  for (int k = first_key; k < last_key; ++k) {
    const int a = layout.frames[k];
    const int b = layout.frames[k + 1];
    const int end = k + 1 == last_key ? b : b - 1;
    for (int f = a; f <= end; ++f) {
      const auto c = coefficients(layout, k, segment_parameter(layout, k, f));
      // As curve.h evaluates it, so that a flat segment is exactly flat.
      out[f - base] = values.value[k] + c[2] * (values.value[k + 1] - values.value[k]) +
                      c[1] * values.slope_out[k] + c[3] * values.slope_in[k + 1];
    }
  }
}

std::vector<Key> to_keys(const KeyLayout& layout, const KeyValues& values) {
  const int keys = layout.key_count();
  std::vector<Key> result(keys);
  for (int k = 0; k < keys; ++k) {
    Key& key = result[k];
    key.frame = layout.frames[k];
    key.value = values.value[k];
    const double in_handle = k > 0 ? layout.in_handle[k - 1] : 0.0;
    const double out_handle = k + 1 < keys ? layout.out_handle[k] : 0.0;
    // The end keys' unused tangent mirrors the used one, so in and out stay on one line.
    const double in_length = k > 0 ? in_handle : (keys > 1 ? out_handle : 1.0);
    const double out_length = k + 1 < keys ? out_handle : in_length;
    key.in = {in_length, values.slope_in[k] * in_length};
    key.out = {out_length, values.slope_out[k] * out_length};
  }
  return result;
}

}  // namespace keyfit::fit
