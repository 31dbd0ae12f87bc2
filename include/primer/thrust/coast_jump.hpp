#pragma once
// Coasts jumped in closed form inside the shooting (issue 5: "the shooting solver jumps coasts
// with these formulas, a numerical fallback where they do not apply, and reports how much faster
// that is").
//
// A polar extremal system (pmp::extremal_system<polar_model, ...>, thrust/polar.hpp) whose mode 0
// is the engine off (u = 0, no running cost there) coasts on a Kepler orbit; its state AND costate
// along the coast are the closed forms of seed 002 section 7 (coast.hpp: coast_elements_of,
// coast_at; eqs. 7.9-7.24, any Lambda_t and K, i.e. time and polar angle free or fixed). The
// engine's costate of the fuel problem obeys the Mayer coast equations there (the running cost
// l1 |u| vanishes with u), so coast_at carries it unchanged; H = H0 of eq. (3.2).
// coast_jumping<System> adds ode/hybrid.hpp's closed_form() to such a system: the coast from
// (t, z) to the first zero of a falling guard of mode 0 (the relight: Hbar_1 of eq. 3.5 reaching
// its threshold) or to t1. The relight instant is located on the closed-form signal: samples at
// the finer of 1/64 of the span and 1/64 of the osculating period (the resolution the integrated
// propagation has with max_step_fraction = 1/64), then TOMS 748 (Boost.Math) to rounding in the
// bracket where a guard changes sign; where three samples show a local minimum of a guard that
// stays positive, Brent's minimum (Boost.Math) between them, and the root before it when that
// minimum is negative: a burn narrower than the sampling is found (the integrated propagation
// only sees sign changes at its step ends and can miss it). Section 8's algebraic relight (relight.hpp) gives the same
// instant where it applies (angle and time free), and is the test's independent reference; the
// sampled root is used here because it covers fixed time or angle too. The flow's
// state-transition matrix (at the fixed end time; ode::propagate adds the saltation) is by central
// differences of the closed form, step 1e-6 (1 + |z_i|): about 1e-9 relative, enough for the
// Newton steps it serves (the solution's evidence is always integrated: keep_trajectory
// propagations never jump). Not jumped (std::nullopt, the coast is integrated): a coast that is
// not elliptic (e >= 1), retrograde (u_theta <= 0), backward in time, or a system whose mode 0
// has u != 0.
#include <Eigen/Core>
#include <functional>
#include <optional>

#include "primer/ode/hybrid.hpp"
#include "primer/pmp/control_law.hpp"

namespace primer::thrust {

using vec10 = Eigen::Matrix<double, 10, 1>;

// The closed-form coast from (t, z) (engine polar z = [x; p]) to the first time a guard
// g(j, t, z), j < guard_count, falls through zero, or to t1; std::nullopt outside the domain.
std::optional<ode::closed_segment<10>> closed_form_coast(double t, const vec10& z, double t1, bool stm,
                                                         const std::function<double(int, double, const vec10&)>& guard,
                                                         int guard_count);

// System with its coasts (mode 0) jumped in closed form when `enabled` and mode 0 of its single
// magnitude law is u = 0.
template <class System>
class coast_jumping : public System {
 public:
  coast_jumping(const System& sys, bool enabled) : System(sys), m_enabled(enabled && engine_off(sys.law(0).at(0))) {}
  [[nodiscard]] bool enabled() const { return m_enabled; }
  std::optional<ode::closed_segment<10>> closed_form(int mode, double t, const vec10& z, double t1,
                                                     bool stm) const {
    if (!m_enabled || mode != 0) return std::nullopt;
    return closed_form_coast(
        t, z, t1, stm, [this](int j, double tt, const vec10& zz) { return this->guard(0, j, tt, zz); },
        this->guard_count(0));
  }

 private:
  static bool engine_off(const pmp::scalar_law::piece& p) { return p.a == 0.0 && p.b == 0.0; }
  bool m_enabled;
};

}  // namespace primer::thrust
