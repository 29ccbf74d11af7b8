#include "keyfit/fit/paper.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>

#include "numerics/robust_stats.h"
#include "parallel.h"

namespace keyfit {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

int digit(int choice, int place) {  // place 3 = frame ... 0 = tangent value; -1, 0 or +1
  for (int i = 0; i < place; ++i) choice /= 3;
  return choice % 3 - 1;
}

// The integer frames a segment covers: [first, last].
void covered_frames(double frame_a, double frame_b, bool last_segment, int& first, int& last) {
  first = static_cast<int>(std::ceil(frame_a));
  last = last_segment ? static_cast<int>(std::floor(frame_b))
                      : static_cast<int>(std::ceil(frame_b)) - 1;
}

// Squared error of one candidate segment, evaluated directly.
double direct_segment_error(std::span<const double> values, const HermiteSegment& segment,
                            bool last_segment, double tolerance, std::vector<double>& parameters) {
  if (!is_monotonic_segment(segment)) return kInfinity;
  int first = 0;
  int last = 0;
  covered_frames(segment.p0.frame, segment.p1.frame, last_segment, first, last);
  first = std::max(first, 0);
  last = std::min(last, static_cast<int>(values.size()) - 1);
  if (last < first) return 0.0;
  const int count = last - first + 1;
  parameters.resize(count);
  subdivide_parameters(segment, first, count, tolerance, parameters);
  double error = 0;
  for (int i = 0; i < count; ++i) {
    const double residual = segment.at(parameters[i]).value - values[first + i];
    error += residual * residual;
  }
  return error;
}

}  // namespace

bool paper_candidate(const Key& key, int choice, const PaperSteps& steps, bool frame_fixed,
                     Key& candidate) {
  const int df = digit(choice, 3);
  if (frame_fixed && df != 0) return false;
  candidate = key;
  candidate.frame += df * steps.frame;
  candidate.out.frame += digit(choice, 2) * steps.tangent_frame;
  candidate.value += digit(choice, 1) * steps.value;
  candidate.out.value += digit(choice, 0) * steps.tangent_value;
  candidate.in = candidate.out;
  return true;
}

void paper_segment_costs(std::span<const double> values, std::span<const Key> keys, int segment,
                         const PaperSteps& steps, double tolerance, bool fast,
                         std::span<double> out) {
  const int key_count = static_cast<int>(keys.size());
  const bool first_fixed = segment == 0;
  const bool last_fixed = segment + 1 == key_count - 1;
  const bool last_segment = last_fixed;
  const Key& a = keys[segment];
  const Key& b = keys[segment + 1];
  std::vector<double> parameters;

  if (!fast) {
    for (int ca = 0; ca < kPaperChoices; ++ca) {
      Key ka;
      const bool valid_a = paper_candidate(a, ca, steps, first_fixed, ka);
      for (int cb = 0; cb < kPaperChoices; ++cb) {
        Key kb;
        const bool valid_b = paper_candidate(b, cb, steps, last_fixed, kb);
        out[ca * kPaperChoices + cb] =
            valid_a && valid_b ? direct_segment_error(values, HermiteSegment::between(ka, kb),
                                                      last_segment, tolerance, parameters)
                               : kInfinity;
      }
    }
    return;
  }

  // The value components enter linearly: with basis weights h at a frame and
  // v = (value_a, value_b, tangent_a, tangent_b), the curve is h . v. Around the unmoved
  // values v0 the error of v0 + D delta is  sum r^2 - 2 (D g) . delta + delta' (D M D) delta,
  // with r the residual of v0, g = sum h r and M = sum h h'. Residuals keep it well
  // conditioned for values far from zero.
  const double scale[4] = {steps.value, steps.value, steps.tangent_value, steps.tangent_value};
  for (int xa = 0; xa < 9; ++xa) {
    for (int xb = 0; xb < 9; ++xb) {
      // Frame digits: choice = x * 9 + y with x = df * 3 + dtf.
      Key ka;
      Key kb;
      const bool valid = paper_candidate(a, xa * 9 + 4, steps, first_fixed, ka) &&
                         paper_candidate(b, xb * 9 + 4, steps, last_fixed, kb);
      const HermiteSegment candidate = HermiteSegment::between(ka, kb);
      auto store = [&](int ya, int yb, double cost) {
        out[(xa * 9 + ya) * kPaperChoices + xb * 9 + yb] = cost;
      };
      if (!valid || !is_monotonic_segment(candidate)) {
        for (int ya = 0; ya < 9; ++ya) {
          for (int yb = 0; yb < 9; ++yb) store(ya, yb, kInfinity);
        }
        continue;
      }
      int first = 0;
      int last = 0;
      covered_frames(candidate.p0.frame, candidate.p1.frame, last_segment, first, last);
      first = std::max(first, 0);
      last = std::min(last, static_cast<int>(values.size()) - 1);
      double m[4][4] = {};
      double g[4] = {};
      double rr = 0;
      if (last >= first) {
        const int count = last - first + 1;
        parameters.resize(count);
        subdivide_parameters(candidate, first, count, tolerance, parameters);
        for (int i = 0; i < count; ++i) {
          const auto h = hermite_basis(parameters[i]);
          const double r = values[first + i] - candidate.at(parameters[i]).value;
          rr += r * r;
          for (int p = 0; p < 4; ++p) {
            g[p] += h[p] * r;
            for (int q = p; q < 4; ++q) m[p][q] += h[p] * h[q];
          }
        }
      }
      // In delta space: linear term l = -2 D g, quadratic Q = D M D.
      double l[4];
      double qm[4][4];
      for (int p = 0; p < 4; ++p) {
        l[p] = -2 * scale[p] * g[p];
        for (int q = p; q < 4; ++q) qm[p][q] = qm[q][p] = scale[p] * scale[q] * m[p][q];
      }
      // delta = (dv_a, dv_b, dt_a, dt_b); y = dv * 3 + dt.
      for (int ya = 0; ya < 9; ++ya) {
        const double va = ya / 3 - 1;
        const double ta = ya % 3 - 1;
        const double part_a = rr + l[0] * va + l[2] * ta + qm[0][0] * va * va + qm[2][2] * ta * ta +
                              2 * qm[0][2] * va * ta;
        // Cross terms with b's components, linear in (vb, tb).
        const double cross_v = 2 * (qm[0][1] * va + qm[2][1] * ta);
        const double cross_t = 2 * (qm[0][3] * va + qm[2][3] * ta);
        for (int yb = 0; yb < 9; ++yb) {
          const double vb = yb / 3 - 1;
          const double tb = yb % 3 - 1;
          const double cost = part_a + (l[1] + cross_v) * vb + (l[3] + cross_t) * tb +
                              qm[1][1] * vb * vb + qm[3][3] * tb * tb + 2 * qm[1][3] * vb * tb;
          store(ya, yb, std::max(cost, 0.0));
        }
      }
    }
  }
}

double paper_total_error(std::span<const double> values, std::span<const Key> keys,
                         double tolerance) {
  if (keys.size() < 2) {
    double error = 0;
    for (double v : values) {
      const double r = v - (keys.empty() ? 0.0 : keys[0].value);
      error += r * r;
    }
    return error;
  }
  std::vector<double> parameters;
  double total = 0;
  for (std::size_t s = 0; s + 1 < keys.size(); ++s) {
    total += direct_segment_error(values, HermiteSegment::between(keys[s], keys[s + 1]),
                                  s + 2 == keys.size(), tolerance, parameters);
  }
  return total;
}

namespace {

bool same_key(const Key& a, const Key& b) {
  return a.frame == b.frame && a.value == b.value && a.in.frame == b.in.frame &&
         a.in.value == b.in.value && a.out.frame == b.out.frame && a.out.value == b.out.value;
}

bool same_steps(const PaperSteps& a, const PaperSteps& b) {
  return a.frame == b.frame && a.value == b.value && a.tangent_frame == b.tangent_frame &&
         a.tangent_value == b.tangent_value;
}

}  // namespace

PaperSearch paper_search(std::span<const double> values, std::span<const Key> keys,
                         const PaperSteps& steps, const PaperOptions& options,
                         PaperCostCache* cache) {
  const int key_count = static_cast<int>(keys.size());
  PaperSearch result;
  result.keys.assign(keys.begin(), keys.end());
  if (key_count < 2) {
    result.total_error = paper_total_error(values, keys, options.subdivision_tolerance);
    return result;
  }
  // best[c]: least accumulated error of the segments so far with the current key at choice c.
  std::vector<double> best(kPaperChoices, kInfinity);
  std::vector<double> next(kPaperChoices);
  std::vector<std::uint8_t> back(static_cast<std::size_t>(key_count) * kPaperChoices, 0);
  std::vector<double> scratch(kPaperChoices * kPaperChoices);
  if (cache && cache->segments.size() != keys.size() - 1) {
    cache->segments.assign(keys.size() - 1, {});
  }
  for (int c = 0; c < kPaperChoices; ++c) {
    Key unused;
    if (paper_candidate(keys[0], c, steps, true, unused)) best[c] = 0.0;
  }
  for (int s = 0; s + 1 < key_count; ++s) {
    std::vector<double>* table = &scratch;
    if (cache) {
      PaperCostCache::Entry& entry = cache->segments[s];
      table = &entry.costs;
      if (entry.costs.empty() || !same_key(entry.a, keys[s]) || !same_key(entry.b, keys[s + 1]) ||
          !same_steps(entry.steps, steps)) {
        entry.costs.resize(kPaperChoices * kPaperChoices);
        entry.a = keys[s];
        entry.b = keys[s + 1];
        entry.steps = steps;
        paper_segment_costs(values, keys, s, steps, options.subdivision_tolerance, options.fast,
                            entry.costs);
      }
    } else {
      paper_segment_costs(values, keys, s, steps, options.subdivision_tolerance, options.fast,
                          scratch);
    }
    const std::vector<double>& costs = *table;
    for (int b = 0; b < kPaperChoices; ++b) {
      // Ties keep the unmoved choice, so an estimate that cannot improve stays as it is.
      int arg = kPaperKeepChoice;
      double least = best[arg] + costs[arg * kPaperChoices + b];
      for (int a = 0; a < kPaperChoices; ++a) {
        const double total = best[a] + costs[a * kPaperChoices + b];
        if (total < least) {
          least = total;
          arg = a;
        }
      }
      next[b] = least;
      back[static_cast<std::size_t>(s + 1) * kPaperChoices + b] = static_cast<std::uint8_t>(arg);
    }
    std::swap(best, next);
  }
  int choice = kPaperKeepChoice;
  for (int c = 0; c < kPaperChoices; ++c) {
    if (best[c] < best[choice]) choice = c;
  }
  result.total_error = best[choice];
  for (int k = key_count - 1; k >= 0; --k) {
    paper_candidate(keys[k], choice, steps, k == 0 || k == key_count - 1, result.keys[k]);
    choice = back[static_cast<std::size_t>(k) * kPaperChoices + choice];
  }
  return result;
}

PaperStart paper_start(std::span<const double> values, const PaperOptions& options) {
  PaperStart start;
  start.initial = find_initial_keys(values, options.initial);
  const std::vector<int>& frames = start.initial.frames;
  const int n = static_cast<int>(frames.size());
  std::vector<double> spacing;
  for (int k = 0; k + 1 < n; ++k) spacing.push_back(frames[k + 1] - frames[k]);
  const double typical = std::max(1.0, numerics::upper_median(spacing));
  for (int k = 0; k < n; ++k) {
    // The shared tangent's frame part: the harmonic mean of the neighbouring intervals keeps
    // both segments monotonic (it is below twice the shorter one).
    const double left = k > 0 ? frames[k] - frames[k - 1] : 0.0;
    const double right = k + 1 < n ? frames[k + 1] - frames[k] : 0.0;
    double tangent_frame =
        left > 0 && right > 0 ? 2 * left * right / (left + right) : std::max(left, right);
    if (!(tangent_frame > 0)) tangent_frame = 1.0;
    Key key;
    key.frame = frames[k];
    // The smoothed value, unless smoothing moved it far beyond the noise (across a jump).
    const double raw = values[frames[k]];
    const double smooth = start.initial.smoothed[frames[k]];
    key.value = std::abs(smooth - raw) > 4 * start.initial.jitter + 1e-12 ? raw : smooth;
    key.out = {tangent_frame, start.initial.slope[frames[k]] * tangent_frame};
    key.in = key.out;
    start.keys.push_back(key);
  }
  // The data's slope at a key next to a jump or a sharp turn can be far steeper than the
  // segments it starts: limit it as Fritsch and Carlson do (no more than three times either
  // neighbouring secant, zero between secants of opposite sign) so the first estimate does not
  // overshoot.
  for (int k = 0; k < n; ++k) {
    Key& key = start.keys[k];
    const double slope = key.out.value / key.out.frame;
    double limit = std::abs(slope);
    for (int side : {-1, 1}) {
      const int j = k + side;
      if (j < 0 || j >= n) continue;
      const double secant = (start.keys[j].value - key.value) / (start.keys[j].frame - key.frame);
      if (secant * slope < 0) limit = 0;
      limit = std::min(limit, 3 * std::abs(secant));
    }
    key.out.value = std::copysign(limit, slope) * key.out.frame;
    key.in = key.out;
  }
  const auto [lo, hi] = std::minmax_element(values.begin(), values.end());
  const double range = values.empty() ? 0.0 : *hi - *lo;
  PaperSteps& steps = start.steps;
  steps.frame = options.frame_step > 0 ? options.frame_step : std::min(1.0, 0.25 * typical);
  steps.value = options.value_step > 0 ? options.value_step
                                       : std::max({2 * start.initial.jitter, 1e-4 * range, 1e-9});
  steps.tangent_frame =
      options.tangent_frame_step > 0 ? options.tangent_frame_step : 0.25 * typical;
  steps.tangent_value =
      options.tangent_value_step > 0 ? options.tangent_value_step : 3 * steps.value;
  return start;
}

PaperChannelFit fit_channel_paper(std::span<const double> values, const PaperOptions& options) {
  PaperStart start = paper_start(values, options);
  PaperChannelFit fit;
  fit.initial_keys = static_cast<int>(start.keys.size());
  fit.jitter = start.initial.jitter;
  fit.smoothing_frames = start.initial.smoothing_frames;
  fit.keys = std::move(start.keys);
  PaperSteps steps = start.steps;
  PaperCostCache cache;
  double error = paper_total_error(values, fit.keys, options.subdivision_tolerance);
  fit.total_error.push_back(error);
  while (fit.iterations < options.max_iterations && steps.frame >= options.accuracy && error > 0) {
    PaperSearch search = paper_search(values, fit.keys, steps, options, &cache);
    ++fit.iterations;
    // Measured again on its own: the estimate is kept only if it is no worse.
    const double searched = paper_total_error(values, search.keys, options.subdivision_tolerance);
    const bool better = searched <= error;
    const double gain = better ? error - searched : 0.0;
    if (better) {
      fit.keys = std::move(search.keys);
      error = searched;
    }
    fit.total_error.push_back(error);
    if (gain < options.refine_below * fit.total_error[fit.total_error.size() - 2]) {
      steps.frame *= 0.5;
      steps.value *= 0.5;
      steps.tangent_frame *= 0.5;
      steps.tangent_value *= 0.5;
    }
  }
  return fit;
}

PaperClipFit reduce_paper(const Clip& clip, const PaperOptions& options) {
  PaperClipFit result;
  const int channels = clip.channel_count();
  result.channels.resize(channels);
  std::atomic<int> fitted{0};
  parallel_for(channels, options.threads, [&](int c) {
    result.channels[c] = fit_channel_paper(clip.channel(c), options);
    const int done = ++fitted;
    if (options.progress) options.progress(static_cast<double>(done) / channels);
  });
  KeyedClip& keyed = result.keyed;
  keyed.skeleton = clip.skeleton;
  keyed.frame_time = clip.frame_time;
  keyed.frame_count = clip.frame_count;
  for (PaperChannelFit& channel : result.channels) {
    keyed.channels.push_back({std::move(channel.keys)});
    channel.keys.clear();
  }
  return result;
}

}  // namespace keyfit
