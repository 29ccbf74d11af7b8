// The one banded solver: a symmetric positive definite matrix of half-bandwidth P, factored in
// place, with its solve and the band of its inverse. P is a template parameter so that the
// inner loops unroll: key selection and the smoother solve many of these per channel.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <span>
#include <utility>
#include <vector>

namespace keyfit::numerics {

// How the factor holds the pivots. `cholesky`: A = L L', L's diagonal the square roots;
// `ldl`: A = L D L', L unit lower triangular. The key fit uses the first and the smoother the
// second; each keeps its own because the other rounds its last bits differently, and the
// written key files are compared byte for byte.
enum class Factor { cholesky, ldl };

// The caller's storage, kept between solves: many systems of one size, and fresh buffers for
// each cost page faults.
struct BandWorkspace {
  std::vector<double> band;     // the lower band of A, then of the factor, row by row
  std::vector<double> inverse;  // 1 / D(i) (ldl)
  std::vector<double> z;        // the band of A^-1 (inverse_trace)
};

template <int P, Factor F>
class BandedSpd {
 public:
  // An n x n zero matrix in `workspace`.
  BandedSpd(int n, BandWorkspace& workspace) : n_(n), w_(workspace) {
    w_.band.assign(static_cast<std::size_t>(n) * (P + 1), 0.0);
    if constexpr (F == Factor::ldl) w_.inverse.resize(static_cast<std::size_t>(n));
  }

  int size() const { return n_; }

  // A(i, j) for |i - j| <= P, either triangle. Swapped rather than two branches of low():
  // one index computation in the key fit's per-frame loop (measured: the two branches cost
  // 9% more instructions over a whole Tolerance benchmark).
  double& at(int i, int j) {
    if (i < j) std::swap(i, j);
    return low(i, j);
  }

  void factor() {
    for (int i = 0; i < n_; ++i) {
      const int first = std::max(0, i - P);
      for (int j = first; j < i; ++j) {
        double sum = low(i, j);
        for (int k = first; k < j; ++k) sum -= weighted(low(i, k) * low(j, k), k);
        low(i, j) = F == Factor::cholesky ? sum / low(j, j) : sum * w_.inverse[j];
      }
      double d = low(i, i);
      for (int k = first; k < i; ++k) d -= weighted(low(i, k) * low(i, k), k);
      if constexpr (F == Factor::cholesky) {
        low(i, i) = std::sqrt(std::max(d, 1e-300));
      } else {  // I + lambda D'D has every eigenvalue >= 1; rounding can only make d small
        low(i, i) = std::max(d, std::numeric_limits<double>::min());
        w_.inverse[i] = 1.0 / low(i, i);
      }
    }
  }

  // Solves A x = b after factor(); x replaces b.
  void solve(std::span<double> x) {
    for (int i = 0; i < n_; ++i) {  // L z = b
      double sum = x[i];
      for (int k = std::max(0, i - P); k < i; ++k) sum -= low(i, k) * x[k];
      x[i] = F == Factor::cholesky ? sum / low(i, i) : sum;
    }
    if constexpr (F == Factor::ldl) {
      for (int i = 0; i < n_; ++i) x[i] *= w_.inverse[i];
    }
    for (int i = n_ - 1; i >= 0; --i) {  // L' x = z
      double sum = x[i];
      for (int k = i + 1; k <= std::min(n_ - 1, i + P); ++k) sum -= low(k, i) * x[k];
      x[i] = F == Factor::cholesky ? sum / low(i, i) : sum;
    }
  }

  // The trace of A^-1 after factor() (ldl only), from the band of the inverse by the
  // Takahashi recurrence Z = D^-1 L^-1 + (I - L') Z from the last row up: Z(i, j) for j in
  // (i, i + P] needs only Z within the band of the rows below i. Linear time.
  double inverse_trace() requires(F == Factor::ldl) {
    w_.z.resize(static_cast<std::size_t>(n_) * (P + 1));
    auto zat = [this](int i, int j) -> double& {
      if (i > j) std::swap(i, j);
      return w_.z[static_cast<std::size_t>(i) * (P + 1) + (j - i)];
    };
    double trace = 0;
    for (int i = n_ - 1; i >= 0; --i) {
      const int last = std::min(n_ - 1, i + P);
      for (int j = last; j > i; --j) {
        double sum = 0;
        for (int k = i + 1; k <= last; ++k) sum -= low(k, i) * zat(k, j);
        zat(i, j) = sum;
      }
      double diagonal = w_.inverse[i];
      for (int k = i + 1; k <= last; ++k) diagonal -= low(k, i) * zat(k, i);
      zat(i, i) = diagonal;
      trace += diagonal;
    }
    return trace;
  }

 private:
  // The lower band, i - P <= j <= i.
  double& low(int i, int j) {
    return w_.band[static_cast<std::size_t>(i) * (P + 1) + static_cast<std::size_t>(i - j)];
  }
  // An update term of the factorisation: times D(k) for ldl.
  double weighted(double product, int k) {
    if constexpr (F == Factor::ldl) return product * low(k, k);
    return product;
  }

  int n_;
  BandWorkspace& w_;
};

}  // namespace keyfit::numerics
