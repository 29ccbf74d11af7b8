// Small dense symmetric positive definite solves, of a size known at compile time.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>

namespace keyfit::numerics {

template <int N>
using SmallMatrix = std::array<std::array<double, N>, N>;
template <int N>
using SmallVector = std::array<double, N>;

// Solves A x = r by Cholesky, A given by its upper triangle (a[i][j], i <= j); pivots below
// `floor` are raised to it, so that a singular system still gives a finite answer.
// Hand-written rather than Eigen's: on key selection's 4 x 4 segment normal matrices (-O3,
// this machine, CPU time, median of 5) it takes 54 ns a solve, Eigen's Matrix4d LLT 121 ns
// and LDLT 113 ns, both with the copy into Eigen's matrix; Eigen's could also round
// differently, and the key files are compared byte for byte.
template <int N>
SmallVector<N> cholesky_solve(const SmallMatrix<N>& a, const SmallVector<N>& r, double floor) {
  SmallMatrix<N> l{};
  for (int i = 0; i < N; ++i) {
    for (int j = 0; j <= i; ++j) {
      double sum = a[j][i];
      for (int k = 0; k < j; ++k) sum -= l[i][k] * l[j][k];
      l[i][j] = i == j ? std::sqrt(std::max(sum, floor)) : sum / l[j][j];
    }
  }
  SmallVector<N> x{};
  for (int i = 0; i < N; ++i) {  // L z = r
    double sum = r[i];
    for (int k = 0; k < i; ++k) sum -= l[i][k] * x[k];
    x[i] = sum / l[i][i];
  }
  for (int i = N - 1; i >= 0; --i) {  // L' x = z
    double sum = x[i];
    for (int k = i + 1; k < N; ++k) sum -= l[k][i] * x[k];
    x[i] = sum / l[i][i];
  }
  return x;
}

}  // namespace keyfit::numerics
