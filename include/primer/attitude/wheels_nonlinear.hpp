#pragma once
// The nonlinear satellite with three reaction wheels driven by armature-controlled d-c motors, and
// the open-loop application of the linear wheel controls (time-optimal, minimum energy) to it.
//
// Seed 000_1a232b0191bd1e3e.txt (Sannomiya 1968), section 2.2, eqs. (2.1)-(2.3), (2.6)-(2.8), with
// the body's nonlinear eqs. (1.4), (1.6) (attitude/nonlinear.hpp: rigid_body).
//
// Physical model (derivation in docs/SEEDS.md, "Reaction wheels on the nonlinear plant"):
//   motor torque on the body (eq. 2.1)      M = (K_t / R_a) (V + J / K_s)
//   wheel spin about its axis               I_w (w_i + J_i)' = -M_i
//   body (eq. 1.6, gyrostat form)           I w' + w x (I w) [+ w x (I_w J)] = M
// with J the wheels' speeds relative to the body (eq. 2.3's script-J), J(0) = 0. Normalised as
// eq. (2.6) (tau = t / t_m, t_m = sqrt(A R_a / (K_t V0)), u = V / V0, k = t_m K_t / (K_s I_w R_a))
// and with the wheel state y = J / (K_s V0) (the back-EMF over the supply voltage):
//     torque on the body, in units of A / t_m^2:   m = u + y
//     wheel speeds:                                  y' = -k (u + y),   y(0) = 0
//     body: rigid_body::rate with the torque m (eqs. 1.4, 1.6), general B / A, C / A.
// The seed's limit A >> I_w (eq. 2.3) is taken with k fixed: the wheels' I_w w' is dropped from
// the wheel equation. The wheels' relative momentum I_w J is, normalised by A / t_m, y / k: of the
// order of the body's momentum change (I_w J = A (w0 - w) by eq. 2.3), so the gyroscopic term
// w x (y / k) is NOT small; the seed neglects it ("the gyroscopic crosscoupling effects are
// neglected in Eq. 2.2"), and so does this plant unless `gyroscopic_coupling` is set.
//
// For A = B = C and no gyroscopic coupling, w' = m and y' = -k m, so y + k w = k w(0): this is
// eq. (2.3), and with eq. (1.4) linearised (w1 = x2 - c x3, w2 = x4 + c x1, w3 = c + x6) the
// Jacobian of this plant at rest, restricted to the invariant y = k (b - L x), is eqs. (2.4)-(2.5)
// with b of eqs. (2.7)-(2.8) (tests/attitude/test_wheels_nonlinear.cpp checks it entry by entry).
// With the coupling on, the linearisation gains the terms c (b2 - x4 - c x1) in x2' and
// -c (b1 - x2 + c x3) in x4' (from (c e3) x (y / k)).
//
// State z = (x1..x6, y1, y2, y3): x as in nonlinear.hpp (roll, roll rate, yaw, yaw rate, pitch,
// pitch rate; rates d/dtau relative to the orbiting frame), y the normalised wheel speeds.
#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "primer/attitude/nonlinear.hpp"
#include "primer/solve/summary.hpp"

namespace primer::attitude {

using vec9 = Eigen::Matrix<double, 9, 1>;

// The body plus its three wheels.
struct wheeled_body {
  rigid_body body;                   // inertia ratios, gravity gradient, orbit (circular in the seed)
  double k = 1.0;                    // motor damping t_m K_t / (K_s I_w R_a) (eq. 2.6), > 0
  bool gyroscopic_coupling = false;  // add w x (I_w J) to eq. (1.6) (the seed neglects it)

  // Throws primer::input_error naming the field.
  void validate() const;

  // dz/dtau of the plant for the motor voltages u (|u_i| <= 1 is the caller's concern).
  template <class S>
  Eigen::Matrix<S, 9, 1> rate(double tau, const Eigen::Matrix<S, 9, 1>& z,
                              const Eigen::Matrix<S, 3, 1>& u) const;

  // Total angular momentum in body axes, units A / t_m: diag(1, B/A, C/A) w + y / k. Conserved in
  // inertial space (so |h| is constant) when gyroscopic_coupling is on and the gravity gradient
  // is off.
  [[nodiscard]] Eigen::Vector3d angular_momentum(double tau, const vec9& z) const;
};

template <class S>
Eigen::Matrix<S, 9, 1> wheeled_body::rate(double tau, const Eigen::Matrix<S, 9, 1>& z,
                                          const Eigen::Matrix<S, 3, 1>& u) const {
  using std::cos;
  using std::sin;
  const Eigen::Matrix<S, 6, 1> x = z.template head<6>();
  const Eigen::Matrix<S, 3, 1> y = z.template tail<3>();
  // Eq. (2.1) normalised: the motor torque on the body.
  const Eigen::Matrix<S, 3, 1> motor = u + y;
  Eigen::Matrix<S, 3, 1> m = motor;
  if (gyroscopic_coupling) {
    const S q = body.orbit.at(tau).rate + x(5);
    const S sps = sin(x(0)), cps = cos(x(0)), sth = sin(x(2)), cth = cos(x(2));
    // Eq. (1.4).
    const Eigen::Matrix<S, 3, 1> w(x(1) - q * sth, q * sps * cth + x(3) * cps, q * cps * cth - x(3) * sps);
    m -= w.cross(y) / k;
  }
  Eigen::Matrix<S, 9, 1> dz;
  dz.template head<6>() = body.rate<S>(tau, x, m);
  dz.template tail<3>() = -k * motor;
  return dz;
}

extern template Eigen::Matrix<double, 9, 1> wheeled_body::rate<double>(double, const vec9&,
                                                                       const Eigen::Vector3d&) const;

// The Jacobian of wheeled_body::rate at z = 0, u = 0, tau (by automatic differentiation):
// z' = f0 + a z + b u near rest.
struct wheeled_linear_plant {
  Eigen::Matrix<double, 9, 9> a = Eigen::Matrix<double, 9, 9>::Zero();
  Eigen::Matrix<double, 9, 3> b = Eigen::Matrix<double, 9, 3>::Zero();
  vec9 f0 = vec9::Zero();
};
wheeled_linear_plant linearise(const wheeled_body& plant, double tau);

// A control for the wheel plant from tau = 0: pieces [breaks[j], breaks[j + 1]] on which u is
// smooth (constant for bang-bang arcs), voltage(tau, j) its value on piece j.
struct wheel_voltage_program {
  std::vector<double> breaks;  // 0 = breaks[0] < ... < breaks.back() = T
  std::function<Eigen::Vector3d(double, std::size_t)> voltage;
};
// The piecewise-constant program of arcs (bang-bang).
wheel_voltage_program piecewise_constant(const std::vector<jet_arc>& arcs);

// The response of the wheel plant to a voltage program.
struct wheeled_response {
  ode::status status = ode::status::completed;
  std::string reason;           // "" when completed
  double final_time = 0.0;
  vec9 z_final = vec9::Zero();
  double miss = 0.0;            // |x(T)| of the six attitude states (the wheel speeds are free)
  double energy = 0.0;          // int sum u_i (u_i + y_i) dtau: the motors' input energy (eq. 2.20)
  double fuel = 0.0;            // int sum |u_i| dtau
  plant_trajectory trajectory;  // the attitude states sampled at every break (and sample_step)
  std::vector<Eigen::Vector3d> wheel_speeds;  // y at the same samples
  std::int64_t steps = 0;
};

// Integrates the plant (plant_model nonlinear or linearised; seed_linear is not defined for the
// wheels) from x0 with the wheels at rest relative to the body (y(0) = 0, as the seed assumes),
// restarting at every break.
wheeled_response apply_open_loop(const wheeled_body& plant, const vec6& x0, const wheel_voltage_program& program,
                                 const plant_options& options = {});
// The same from any plant state z0 = (x, y) at tau0 (the program's breaks counted from tau0).
wheeled_response apply_open_loop(const wheeled_body& plant, const vec9& z0, const wheel_voltage_program& program,
                                 const plant_options& options, double tau0);

enum class wheels_criterion { time, energy };

// The linear optimum of the seed's wheel models from x0 (eqs. 2.4 with b of eq. 2.7 for roll/yaw,
// eq. 2.5 with b3 = x6 for pitch, at the body's orbit rate c and the plant's k) and its response
// on the plant.
struct wheels_open_loop_result {
  // The worse of the two linear solves' summaries (reason: both), or the integration's failure.
  solve::summary summary;
  std::string mode;                  // "roll/yaw mode / pitch mode"
  double settling_time = 0.0;        // time: max of the two axes; energy: T
  double linear_energy = 0.0;        // energy: the linear solvers' E (eq. 2.21, both axes); time: 0
  wheel_voltage_program program;
  std::array<std::vector<double>, 3> switch_times;  // per channel u1, u2, u3
  wheeled_response response;         // on the plant
};

// criterion time: wheels_time_optimal (roll/yaw) and wheels_pitch_time_optimal; an axis that has
// settled first holds u = -k b (zero motor torque: the voltage balances the wheel's back-EMF k b of
// eq. 2.3), since with b != 0 the origin of eq. (2.4) is an equilibrium only under that voltage. energy:
// wheels_min_energy_from_state (any x0: b of eq. 2.7; the seed's case b = 0 is eq. 2.18) and
// wheels_pitch_energy_optimal over T.
wheels_open_loop_result wheels_open_loop(const wheeled_body& plant, const vec6& x0, wheels_criterion criterion,
                                         double T = 0.0, const plant_options& options = {});

// The linear time-optimal wheel control from any plant state z = (x, y) at tau (orbit rate c(tau)
// frozen): roll/yaw by wheels_time_optimal and pitch by wheels_pitch_time_optimal with the body
// rates b = L x + y / k that the wheel speeds fix (the linear plant's invariant; eqs. 2.7-2.8 when
// y = 0), an axis that settles first holding u = -k b. settling_time: the longer axis.
linear_time_optimal wheels_linear_time_optimal(const wheeled_body& plant, const vec9& z, double tau);

// Receding-horizon time-optimal wheel control of the plant from x0 (wheels at rest): every sample
// period the linear problem above from the current (x, y), its first h applied, with the exact
// finishes of closed_loop_time_optimal (nonlinear.hpp; the same loop). fuel: int sum |u_i|;
// energy: the motors' input energy (eq. 2.20 normalised); open_loop_*: the first solve's control
// on the plant.
closed_loop_result closed_loop_wheels_time_optimal(const wheeled_body& plant, const vec6& x0,
                                                   const closed_loop_options& options = {});

// The first span of a program (the whole program when it is shorter).
wheel_voltage_program truncate(const wheel_voltage_program& program, double span);

// The linear minimum-energy wheel control (eq. 2.21) over the remaining time T from any plant state
// z = (x, y) at tau (orbit rate c(tau) frozen): roll/yaw by wheels_min_energy_from_state and pitch
// by wheels_pitch_energy_optimal with the body rates b = L x + y / k of wheels_linear_time_optimal.
// An axis whose energy solve fails (T below its minimum settling time, T <= 1e-6, no convergence)
// takes its time-optimal control instead, counted in time_optimal_fallbacks; an axis exactly at
// rest, and every axis after its end, holds u = -k b (zero motor torque).
struct wheels_energy_plan {
  solve::summary summary;            // the worse of the two axes' solves (those applied)
  std::string mode;                  // "roll/yaw mode / pitch mode", "time-optimal <mode>" for a fallback
  double duration = 0.0;             // the end of the control: T, or a fallback's settling time
  double linear_energy = 0.0;        // the energy axes' E (eq. 2.21 with b); a fallback axis adds 0
  std::array<std::vector<double>, 3> switch_times;  // per channel: saturation entries/exits, switches
  wheel_voltage_program program;
  int time_optimal_fallbacks = 0;
  std::vector<std::string> fallback_reasons;  // "axis: why" per fallback
  bool infeasible = false;           // an energy solve said T is below the axis's minimum settling time
  double infeasible_minimum = 0.0;   // the larger of the infeasible axes' minimum settling times
  std::string infeasible_reason;     // that axis's reason (with the minimum)
};
wheels_energy_plan wheels_linear_min_energy(const wheeled_body& plant, const vec9& z, double tau, double T);

// Receding-horizon MINIMUM-ENERGY wheel control of the plant from x0 (wheels at rest) with the
// overall settling time T, the design of closed_loop_fuel_optimal (nonlinear.hpp): every sample
// period the fixed-time problem above with the remaining time T - tau from the current (x, y), its
// first h applied (the control is continuous: a wheel_voltage_program cut at h); once an axis's
// energy solve fails (T - tau below its minimum settling time, or past T) that axis re-solves
// time-optimally (time_optimal_fallbacks), with the exact finishes of closed_loop_time_optimal.
// Status infeasible (reason with the minimum) when T is below an axis's minimum settling time from
// x0; input_error for T <= 0 or max_time <= T. energy: the motors' input energy (eq. 2.20
// normalised); fuel: int sum |u_i|; applied: empty (the control is not bang-bang); open_loop_*:
// the first solve's control on the plant.
closed_loop_result closed_loop_wheels_min_energy(const wheeled_body& plant, const vec6& x0, double T,
                                                 const closed_loop_options& options = {});

}  // namespace primer::attitude
