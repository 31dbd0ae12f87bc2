#pragma once
// A direct transcription of minimum-fuel problems of linear systems as a linear program, solved by
// GLPK: an optimiser independent of the PMP engine, for cross-checking its costs.
//
// The control is piecewise constant on N equal cells, u = u+ - u- with 0 <= u+-, u+ + u- <= 1
// per component implied (the cost sum h (u+ + u-) never uses both); the final state is linear in
// the cell controls: x(T) = e^{AT} x0 + sum_k M_k u_k, with M_k the exact cell integrals supplied
// by the caller. The grid restricts the continuous problem, so the LP's fuel is an upper bound on
// the true minimum that converges as N grows.
#include <glpk.h>

#include <Eigen/Dense>
#include <functional>
#include <optional>
#include <vector>

namespace primer::test {

// Minimises sum_k h |u_k| subject to free_response + sum_k M_k u_k = 0, |u_k| <= 1 (scalar u).
// cell(k) returns M_k (an n-vector). Returns nothing when the LP is infeasible.
inline std::optional<double> min_fuel_lp(const Eigen::VectorXd& free_response, int cells, double h,
                                         const std::function<Eigen::VectorXd(int)>& cell) {
  const int n = static_cast<int>(free_response.size());
  glp_prob* lp = glp_create_prob();
  glp_set_obj_dir(lp, GLP_MIN);
  glp_add_rows(lp, n);
  for (int i = 0; i < n; ++i) glp_set_row_bnds(lp, i + 1, GLP_FX, -free_response(i), -free_response(i));
  glp_add_cols(lp, 2 * cells);
  std::vector<int> ia(1), ja(1);
  std::vector<double> ar(1);
  for (int k = 0; k < cells; ++k) {
    const Eigen::VectorXd m = cell(k);
    for (int s = 0; s < 2; ++s) {
      const int col = 2 * k + s + 1;
      glp_set_col_bnds(lp, col, GLP_DB, 0.0, 1.0);
      glp_set_obj_coef(lp, col, h);
      for (int i = 0; i < n; ++i) {
        ia.push_back(i + 1);
        ja.push_back(col);
        ar.push_back(s == 0 ? m(i) : -m(i));
      }
    }
  }
  glp_load_matrix(lp, static_cast<int>(ia.size()) - 1, ia.data(), ja.data(), ar.data());
  glp_smcp parm;
  glp_init_smcp(&parm);
  parm.msg_lev = GLP_MSG_OFF;
  parm.presolve = GLP_ON;
  std::optional<double> out;
  if (glp_simplex(lp, &parm) == 0 && glp_get_status(lp) == GLP_OPT) out = glp_get_obj_val(lp);
  glp_delete_prob(lp);
  return out;
}

}  // namespace primer::test
