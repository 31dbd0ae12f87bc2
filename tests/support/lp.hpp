#pragma once
// A direct transcription of minimum-fuel problems of linear systems as a linear program, solved by
// GLPK: an optimiser independent of the PMP engine, for cross-checking its costs.
//
// The control is piecewise constant on N equal cells, u = u+ - u- with 0 <= u+-, and |u| <= 1
// per component implied (the cost sum h (u+ + u-) never uses both); the final state is linear in
// the cell controls: x(T) = e^{AT} x0 + sum_k M_k u_k, with M_k the exact cell integrals supplied
// by the caller. As a feasibility test it also brackets minimum times. The grid restricts the continuous problem, so the LP's fuel is an upper bound on
// the true minimum that converges as N grows.
#include <glpk.h>

#include <Eigen/Dense>
#include <functional>
#include <optional>
#include <vector>

namespace primer::test {

// Minimises sum_k h sum_i |u_ik| subject to free_response + sum_k M_k u_k = 0, |u_ik| <= 1, with
// cell(k) the n x m matrix M_k. Returns nothing when the LP is infeasible.
inline std::optional<double> min_fuel_lp(const Eigen::VectorXd& free_response, int cells, double h,
                                         const std::function<Eigen::MatrixXd(int)>& cell) {
  const int n = static_cast<int>(free_response.size());
  glp_term_out(GLP_OFF);  // glp_adv_basis prints regardless of msg_lev
  glp_prob* lp = glp_create_prob();
  glp_set_obj_dir(lp, GLP_MIN);
  glp_add_rows(lp, n);
  for (int i = 0; i < n; ++i) glp_set_row_bnds(lp, i + 1, GLP_FX, -free_response(i), -free_response(i));
  std::vector<int> ia(1), ja(1);
  std::vector<double> ar(1);
  int col = 0;
  for (int k = 0; k < cells; ++k) {
    const Eigen::MatrixXd mk = cell(k);
    if (k == 0) glp_add_cols(lp, 2 * static_cast<int>(mk.cols()) * cells);
    for (int c = 0; c < mk.cols(); ++c)
      for (int s = 0; s < 2; ++s) {
        ++col;
        glp_set_col_bnds(lp, col, GLP_DB, 0.0, 1.0);
        glp_set_obj_coef(lp, col, h);
        for (int i = 0; i < n; ++i) {
          ia.push_back(i + 1);
          ja.push_back(col);
          ar.push_back(s == 0 ? mk(i, c) : -mk(i, c));
        }
      }
  }
  glp_load_matrix(lp, static_cast<int>(ia.size()) - 1, ia.data(), ja.data(), ar.data());
  glp_smcp parm;
  glp_init_smcp(&parm);
  parm.msg_lev = GLP_MSG_OFF;
  parm.presolve = GLP_ON;
  std::optional<double> out;
  int rc = glp_simplex(lp, &parm);
  if (rc != 0 || glp_get_status(lp) != GLP_OPT) {
    // GLPK's presolver can give up on the near-degenerate rows of a short horizon; the plain
    // simplex from an advanced basis decides feasibility itself.
    parm.presolve = GLP_OFF;
    glp_adv_basis(lp, 0);
    rc = glp_simplex(lp, &parm);
  }
  if (rc == 0 && glp_get_status(lp) == GLP_OPT) out = glp_get_obj_val(lp);
  glp_delete_prob(lp);
  return out;
}

}  // namespace primer::test
