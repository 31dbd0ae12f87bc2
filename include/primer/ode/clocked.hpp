#pragma once
// A hybrid system (hybrid.hpp) with its switches held at given values of the independent
// variable instead of at the events of its own guards: the arcs of a solution kept fixed while
// their switch times (or angles) are the unknowns of a scheduled shooting. In the mode it leaves,
// switch j's guard is the clock times[j] - s (elsewhere a constant), and the modes are those held,
// from modes.front(). Everything else is System's, from which it derives, so it serves wherever
// System does (propagation, the PMP engine's evidence with its maximum-condition check). Held by
// value: the dense output of a kept segment calls rhs after the propagation has returned.
#include <utility>
#include <vector>

namespace primer::ode {

template <class System>
struct clocked : System {
  std::vector<int> modes;     // one per arc
  std::vector<double> times;  // modes.size() - 1 increasing switch values

  clocked(const System& sys, std::vector<int> m, std::vector<double> t)
      : System(sys), modes(std::move(m)), times(std::move(t)) {}

  template <class... Args>
  [[nodiscard]] int mode_at(const Args&...) const {
    return modes.front();
  }
  [[nodiscard]] int guard_count(int) const { return static_cast<int>(times.size()); }
  template <class S, class Z>
  S guard(int mode, int j, const S& s, const Z&) const {
    return mode == modes[j] ? S(times[j]) - s : S(1.0);
  }
  [[nodiscard]] int next_mode(int, int j) const { return modes[j + 1]; }
};

}  // namespace primer::ode
