#include "primer/attitude/problem_file.hpp"

#include <cmath>
#include <cstdio>
#include <limits>

#include "primer/attitude/pitch.hpp"
#include "primer/error.hpp"

namespace primer::attitude {

namespace {

constexpr double inf = std::numeric_limits<double>::infinity();
const std::vector<std::string> accepted_keys = {"problem", "actuator", "axes", "criterion",
                                                "x0",      "T",        "method"};

// Pitch response sampled along the arcs (both sides of every switch), exact.
io::table trajectory(double x5, double x6, const std::vector<control_arc>& arcs) {
  io::table t{"trajectory", {"tau", "x5", "x6", "u3"}, {}};
  double tau = 0.0, x = x5, v = x6;
  constexpr int per_arc = 40;
  for (const auto& a : arcs) {
    for (int k = 0; k <= per_arc; ++k) {
      const double s = a.duration * k / per_arc;
      t.rows.push_back({tau + s, x + v * s + 0.5 * a.u * s * s, v + a.u * s, a.u});
    }
    x += v * a.duration + 0.5 * a.u * a.duration * a.duration;
    v += a.u * a.duration;
    tau += a.duration;
  }
  if (arcs.empty()) t.rows.push_back({0.0, x5, x6, 0.0});
  return t;
}

std::string fmt(double v, const char* f = "%.6g") {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

}  // namespace

io::report solve_file(const io::json& doc) {
  io::key_reader keys(doc, "attitude");
  keys.ignore("problem");
  keys.choice("actuator", {"jets"}, "jets");
  keys.choice("axes", {"pitch"}, "pitch");
  const std::string crit = keys.choice("criterion", {"time", "fuel"});
  const std::string meth = keys.choice("method", {"closed_form", "shooting"}, "closed_form");
  const auto x0 = keys.vector("x0", 2, -inf, inf);
  double T = 0.0;
  if (crit == "fuel") {
    T = keys.number("T", 0.0, inf);
    if (T == 0.0) throw_input_error("attitude", "T", "> 0", T);
  } else if (keys.has("T")) {
    throw input_error("T", "attitude: 'T' applies only to criterion: fuel (the time-optimal settling "
                           "time is the result), got T with criterion: time");
  }
  keys.finish(accepted_keys);

  const criterion c = crit == "time" ? criterion::time : criterion::fuel;
  const pitch_solution s = meth == "shooting" ? pitch_shooting(c, x0[0], x0[1], T)
                           : c == criterion::time ? pitch_time_optimal(x0[0], x0[1])
                                                  : pitch_fuel_optimal(x0[0], x0[1], T);
  io::report r;
  r.problem = "attitude";
  r.summary = s.summary;
  const bool solved = s.summary.status == solve::status::optimal;
  r.cost = solved ? s.cost : std::numeric_limits<double>::quiet_NaN();
  if (std::abs(x0[0]) > 0.5)
    r.warnings.push_back("|x5| = " + format_number(std::abs(x0[0])) +
                         " rad exceeds 0.5: the linearised model of eq. (1.7) is a rough guide there");
  r.fields = {{"actuator", "jets"}, {"axes", "pitch"}, {"criterion", crit}, {"method", meth}, {"x0", x0}};
  if (c == criterion::fuel) r.fields["T"] = T;
  r.fields["min_settling_time"] = s.min_settling_time;
  r.fields["units"] = "normalised: tau = t / t_m, t_m = sqrt(A / M0); u3 = M3 / M0 (eq. 1.8)";
  if (!solved) return r;
  io::json arcs = io::json::array();
  for (const auto& a : s.arcs) arcs.push_back({{"duration", a.duration}, {"u3", a.u}});
  r.fields["mode"] = s.mode;
  r.fields["settling_time"] = s.settling_time;
  r.fields["fuel"] = s.fuel;
  r.fields["switch_times"] = s.switch_times;
  r.fields["arcs"] = arcs;
  r.tables.push_back(trajectory(x0[0], x0[1], s.arcs));
  return r;
}

std::vector<std::vector<std::string>> demo_rows() {
  std::vector<std::vector<std::string>> rows;
  auto add = [&](const char* label, const char* method, double x5, double x6, double T,
                 const pitch_solution& s) {
    std::string detail;
    if (s.summary.status == solve::status::optimal) {
      detail.append("mode ").append(s.mode).append(", switches at");
      for (double t : s.switch_times) detail.append(" ").append(fmt(t, "%.10f"));
    } else {
      detail.append("minimum settling time ").append(fmt(s.min_settling_time, "%.4f"));
    }
    std::string x0;
    x0.append("(").append(fmt(x5)).append(", ").append(fmt(x6)).append(")");
    rows.push_back({label, method, x0, T > 0 ? fmt(T) : "-", solve::to_string(s.summary.status),
                    s.summary.status == solve::status::optimal ? fmt(s.cost, "%.12f") : "-", detail});
  };
  add("pitch, time-optimal", "closed form (1.20)", 0.3, -0.1, 0, pitch_time_optimal(0.3, -0.1));
  add("pitch, time-optimal", "shooting", 0.3, -0.1, 0, pitch_shooting(criterion::time, 0.3, -0.1));
  add("pitch, fuel-optimal", "closed form (1.30)", 0.3, -0.1, 2.0, pitch_fuel_optimal(0.3, -0.1, 2.0));
  add("pitch, fuel-optimal", "shooting", 0.3, -0.1, 2.0, pitch_shooting(criterion::fuel, 0.3, -0.1, 2.0));
  add("pitch, fuel-optimal", "closed form (1.30)", 0.3, 0.0, 0.5, pitch_fuel_optimal(0.3, 0.0, 0.5));
  return rows;
}

}  // namespace primer::attitude
