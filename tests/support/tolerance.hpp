#pragma once
// The one relative-tolerance helper of the test suite.
//
//   EXPECT_TRUE(primer::test::near(actual, expected, rtol));          // |a - e| <= rtol * |e|
//   EXPECT_TRUE(primer::test::near(actual, expected, rtol, atol));    // ... <= atol + rtol * |e|
//
// Tolerances are either k * machine epsilon or an explicit figure with a comment giving its reason.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <cstdlib>
#include <sstream>
#include <algorithm>

namespace primer::test {

inline constexpr double eps = std::numeric_limits<double>::epsilon();

inline ::testing::AssertionResult near(double actual, double expected, double rtol,
                                       double atol = 0.0) {
  const double err = std::abs(actual - expected);
  const double bound = atol + rtol * std::abs(expected);
  if (std::isfinite(actual) && err <= bound) return ::testing::AssertionSuccess();
  std::ostringstream os;
  os.precision(17);
  os << "actual " << actual << " vs expected " << expected << ": |diff| = " << err
     << " > bound " << bound << " (rtol " << rtol << ", atol " << atol << ")";
  return ::testing::AssertionFailure() << os.str();
}

// A scale factor for the size of randomised test sets: PRIMER_TEST_SCALE=0.1 runs a tenth of the
// trials (the sanitizer pass uses it); the default 1 runs the number the issue asks for. A test
// that asserts its sample covers a region (some saturating cases, say) gives at_least: the
// scaled run keeps that many, so the coverage check still means something.
inline double trial_scale() {
  if (const char* s = std::getenv("PRIMER_TEST_SCALE")) {
    const double v = std::atof(s);
    if (v > 0.0 && v <= 1.0) return v;
  }
  return 1.0;
}
inline int trials(int n, int at_least = 1) {
  return std::max(std::min(n, at_least), static_cast<int>(n * trial_scale()));
}

}  // namespace primer::test
