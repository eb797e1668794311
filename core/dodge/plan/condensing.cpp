#include "dodge/plan/condensing.hpp"

#include <cmath>

#include "dodge/plan/braking_constraint.hpp"
#include "dodge/plan/chance_constraint.hpp"
#include "dodge/plan/stage_cost.hpp"

namespace dodge::plan {

namespace {
constexpr double kInfinity = INFINITY;
}  // namespace

SlackPenalty slack_penalty(const QpLayout& layout, const MpcParams& params, int s) {
  SlackPenalty p;
  const bool is_static = layout.has_static_slack() && s >= layout.slack_slot(VarKind::StaticSlack, 0);
  p.l1 = is_static ? params.static_obstacles.slack_l1 : params.weights.slack_l1;
  p.quadratic = is_static ? params.static_obstacles.slack_quadratic : params.weights.slack_quadratic;
  return p;
}

void condense(const MpcProblem& problem, const MpcParams& params, const Linearization& lin,
              CondensedQp* out) {
  const QpLayout layout = make_layout(params, problem.num_stages, problem.num_obstacles,
                                     problem.static_faces_per_stage);
  out->layout = layout;
  const int n_stages = layout.num_stages;
  const int nv = layout.num_vars;
  MpcQpData& qp = out->qp;
  qp.n = nv;
  qp.m = layout.num_rows;
  auto h = qp.H.topLeftCorner(nv, nv);
  h.setZero();
  auto g = out->g_base.head(nv);
  g.setZero();
  out->g_dx0.topRows(nv).setZero();

  // State costs, stage by stage: H += Y^T Q Y, g += Y^T q, dg/dx0 += Y^T Q dx_k/dx0 with Y the
  // rows of dx_k/dU the cost reads (position and yaw; velocity at N), over its 4k live columns.
  int rows_used[kStateDim];
  for (int k = 1; k <= n_stages; ++k) {
    StateGradient q;
    StateHessian qh;
    stage_state_cost(problem, params, k, lin.x[k], &q, &qh);
    int ny = 0;
    for (int i = 0; i < 3; ++i) rows_used[ny++] = kPx + i;
    if (k == n_stages)
      for (int i = 0; i < 3; ++i) rows_used[ny++] = kVx + i;
    rows_used[ny++] = kPsi;
    const int cols = layout.inputs_before(k);
    out->y.resize(ny, cols);
    for (int r = 0; r < ny; ++r) out->y.row(r) = lin.dx_du[k].row(rows_used[r]).head(cols);
    Eigen::Matrix<double, kStateDim, kStateDim> qy;
    Eigen::Matrix<double, kStateDim, kStateDim> ey;  // rows of dx_k/dx0
    Eigen::Matrix<double, kStateDim, 1> gy;
    for (int r = 0; r < ny; ++r) {
      gy(r) = q(rows_used[r]);
      ey.row(r) = lin.dx_dx0[k].row(rows_used[r]);
      for (int c = 0; c < ny; ++c) qy(r, c) = qh(rows_used[r], rows_used[c]);
    }
    out->t.resize(ny, cols);
    out->t.noalias() = qy.topLeftCorner(ny, ny) * out->y;
    h.topLeftCorner(cols, cols).noalias() += out->y.transpose() * out->t;
    g.head(cols).noalias() += out->y.transpose() * gy.head(ny);
    out->g_dx0.topRows(cols).noalias() += out->t.transpose() * ey.topRows(ny);
  }

  // Input cost u^T Q_u u and rate cost (u_k - u_{k-1})^T Q_r (...) with u_{-1} the last command.
  const InputVector qu = input_weights(params.weights);
  const InputVector qr = input_rate_weights(params.weights);
  for (int k = 0; k < n_stages; ++k) {
    const InputVector prev = k == 0 ? problem.u_prev : lin.u[k - 1];
    const InputVector du = lin.u[k] - prev;
    for (int i = 0; i < kInputDim; ++i) {
      const int c = layout.input_var(k, i);
      h(c, c) += 2.0 * (qu[i] + qr[i]);
      g(c) += 2.0 * qu[i] * lin.u[k][i] + 2.0 * qr[i] * du[i];
      if (k > 0) {
        const int p = c - kInputDim;
        h(p, p) += 2.0 * qr[i];
        h(c, p) -= 2.0 * qr[i];
        h(p, c) -= 2.0 * qr[i];
        g(p) -= 2.0 * qr[i] * du[i];
      }
    }
  }
  // Round-off of the products must not break the symmetry the solver relies on.
  for (int j = 0; j < layout.num_inputs; ++j)
    for (int i = j + 1; i < layout.num_inputs; ++i) {
      const double s = 0.5 * (h(i, j) + h(j, i));
      h(i, j) = s;
      h(j, i) = s;
    }
  // Slacks: rho_1 s + rho_2 s^2, s >= 0.
  for (int s = layout.slack_obstacle; s < nv; ++s) {
    const SlackPenalty penalty = slack_penalty(layout, params, s - layout.slack_obstacle);
    h(s, s) = 2.0 * penalty.quadratic;
    g(s) = penalty.l1;
    qp.lb(s) = 0.0;
    qp.ub(s) = kInfinity;
  }
  // Input bounds as bounds on du.
  const double umax[kInputDim] = {params.limits.max_tilt_rad, params.limits.max_tilt_rad,
                                  params.limits.max_vz_cmd_mps, params.limits.max_yaw_rate_rad_s};
  for (int k = 0; k < n_stages; ++k)
    for (int i = 0; i < kInputDim; ++i) {
      qp.lb(layout.input_var(k, i)) = -umax[i] - lin.u[k][i];
      qp.ub(layout.input_var(k, i)) = umax[i] - lin.u[k][i];
    }

  // Chance rows (eq. 12, erratum 3) linearised about the nominal p_k:
  //   g(p_k) + dg/dp (dp_k/dU dU + dp_k/dx0 dx0) + s_o >= 0.
  for (int k = 1; k <= n_stages; ++k) {
    const int cols = layout.inputs_before(k);
    const Vec3 p = lin.x[k].segment<3>(kPx);
    for (int o = 0; o < layout.num_obstacles; ++o) {
      const MpcObstacleStages& ob = problem.obstacles[o];
      const ChanceConstraintValue cc = evaluate_chance_constraint(
          p, ob.p_w[k], ob.sqrt_shape[k], problem.sigma_mav[k] + ob.sigma_p_w[k], problem.chance_c);
      const int r = layout.row(RowKind::Chance, k, o);
      auto row = qp.C.row(r);
      row.head(cols).noalias() = cc.gradient.transpose() * lin.dx_du[k].topRows<3>().leftCols(cols);
      row.segment(cols, nv - cols).setZero();
      row(layout.slack_var(VarKind::ChanceSlack, o)) = 1.0;
      out->row_dx0.row(r).noalias() = cc.gradient.transpose() * lin.dx_dx0[k].topRows<3>();
      out->l_base(r) = -cc.g;
      out->u_base(r) = kInfinity;
    }
  }
  // Braking rows (braking_constraint.hpp) linearised about the nominal (p_k, v_k):
  //   h + dh/dp dp_k + dh/dv dv_k + b_o >= 0; free (no coefficients, no bounds) where the gate
  //   is 0 or the obstacle is not braked for.
  const double decel = braking_deceleration(params);
  for (int k = 1; k <= n_stages; ++k) {
    const int cols = layout.inputs_before(k);
    const Vec3 p = lin.x[k].segment<3>(kPx);
    const Vec3 v = lin.x[k].segment<3>(kVx);
    for (int o = 0; o < layout.num_braking; ++o) {
      const MpcObstacleStages& ob = problem.obstacles[o];
      const int r = layout.row(RowKind::Braking, k, o);
      auto row = qp.C.row(r);
      row.head(nv).setZero();
      out->row_dx0.row(r).setZero();
      out->l_base(r) = -kInfinity;
      out->u_base(r) = kInfinity;
      if (!ob.braking) continue;
      const BrakingConstraintValue bc = evaluate_braking_constraint(
          p, v, ob.p_w[k], ob.v_w, ob.sqrt_shape[k], params.braking, decel);
      if (!(bc.gate > 0.0)) continue;
      row.head(cols).noalias() =
          bc.gradient_p.transpose() * lin.dx_du[k].topRows<3>().leftCols(cols) +
          bc.gradient_v.transpose() * lin.dx_du[k].middleRows<3>(kVx).leftCols(cols);
      row(layout.slack_var(VarKind::BrakingSlack, o)) = 1.0;
      out->row_dx0.row(r).noalias() = bc.gradient_p.transpose() * lin.dx_dx0[k].topRows<3>() +
                                      bc.gradient_v.transpose() * lin.dx_dx0[k].middleRows<3>(kVx);
      out->l_base(r) = -bc.h;
    }
  }
  // Static rows (static_constraint.hpp), linear in p_k:
  //   n^T (p_k + dp_k/dU dU + dp_k/dx0 dx0) - s_static <= offset; free where a stage has fewer faces.
  for (int k = 1; k <= n_stages; ++k) {
    const int cols = layout.inputs_before(k);
    const Vec3 p = lin.x[k].segment<3>(kPx);
    const StaticFaces& faces = problem.static_faces[k];
    for (int j = 0; j < layout.num_static_faces; ++j) {
      const int r = layout.row(RowKind::Static, k, j);
      auto row = qp.C.row(r);
      row.head(nv).setZero();
      out->row_dx0.row(r).setZero();
      out->l_base(r) = -kInfinity;
      out->u_base(r) = kInfinity;
      if (j >= faces.count) continue;
      const StaticHalfSpace& face = faces.face[j];
      row.head(cols).noalias() = face.normal_w.transpose() * lin.dx_du[k].topRows<3>().leftCols(cols);
      // Never-seen space shares the FOV slack: it yields to a walker's chance row as FOV does.
      row(face.unknown ? layout.slack_var(VarKind::FovSlack)
                       : layout.slack_var(VarKind::StaticSlack, layout.static_block(k))) = -1.0;
      out->row_dx0.row(r).noalias() = face.normal_w.transpose() * lin.dx_dx0[k].topRows<3>();
      out->u_base(r) = static_face_margin(face, p);
    }
  }
  // State rows: speed polygon, vertical speed, altitude and the workspace box, l <= a·x_k <= u.
  for (int k = 1; k <= n_stages; ++k) {
    const int cols = layout.inputs_before(k);
    for (int s = 0; s < layout.state_rows_per_stage; ++s) {
      const int r = layout.row(RowKind::State, k, s);
      const int xa = layout.state_index[s], xb = layout.state_index_b[s];
      const double wa = layout.state_weight[s], wb = layout.state_weight_b[s];
      auto row = qp.C.row(r);
      if (wb == 0.0) {
        row.head(cols) = wa * lin.dx_du[k].row(xa).head(cols);
        out->row_dx0.row(r) = wa * lin.dx_dx0[k].row(xa);
      } else {
        row.head(cols) = wa * lin.dx_du[k].row(xa).head(cols) + wb * lin.dx_du[k].row(xb).head(cols);
        out->row_dx0.row(r) = wa * lin.dx_dx0[k].row(xa) + wb * lin.dx_dx0[k].row(xb);
      }
      row.segment(cols, nv - cols).setZero();
      const double value = state_row_value(layout, s, lin.x[k]);
      out->l_base(r) = problem.state_min[k][s] - value;
      out->u_base(r) = problem.state_max[k][s] - value;
    }
  }
}

bool free_response_violates_state_rows(const CondensedQp& cqp) {
  // From the state rows to the end of the braking rows, which follow them.
  for (int r = cqp.layout.rows_begin(RowKind::State); r < cqp.layout.rows_end(RowKind::Braking); ++r)
    if (cqp.qp.l(r) > 0.0 || cqp.qp.u(r) < 0.0) return true;
  return false;
}

void embed_initial_state(MpcProblem* problem_io, const Linearization& lin,
                         const StateVector& dx0, StateBoundRelaxation relaxation,
                         const StateVector* braking, CondensedQp* out) {
  const MpcProblem& problem = *problem_io;
  const QpLayout& layout = out->layout;
  const int nv = layout.num_vars;
  MpcQpData& qp = out->qp;
  qp.g.head(nv).noalias() = out->g_base.head(nv) + out->g_dx0.topRows(nv) * dx0;
  // The rows condense() built: chance, state and braking, then static (after the FOV rows).
  auto shift_rows = [&](int begin, int end) {
    for (int r = begin; r < end; ++r) {
      const double shift = out->row_dx0.row(r).dot(dx0);
      qp.l(r) = out->l_base(r) - shift;
      qp.u(r) = out->u_base(r) - shift;
    }
  };
  shift_rows(layout.rows_begin(RowKind::Chance), layout.rows_end(RowKind::Braking));
  shift_rows(layout.rows_begin(RowKind::Static), layout.rows_end(RowKind::Static));
  if (relaxation != StateBoundRelaxation::Keep) {
    const bool envelope = relaxation == StateBoundRelaxation::BrakingEnvelope;
    int relaxed = 0;
    for (int r = layout.rows_begin(RowKind::State); r < layout.rows_end(RowKind::State); ++r) {
      const RowIndex index = layout.decode_row(r);
      const int k = index.stage, s = index.item;
      // l(r) > 0: the free response is below the lower bound by l(r); u(r) < 0: above the
      // upper bound by -u(r). Widen by that, or by no more than the braking flight's excess.
      double widen_lo = std::fmax(0.0, qp.l(r)), widen_hi = std::fmax(0.0, -qp.u(r));
      if (envelope) {
        const double v = state_row_value(layout, s, braking[k]);
        widen_lo = std::fmin(widen_lo, std::fmax(0.0, layout.state_min[s] - v));
        widen_hi = std::fmin(widen_hi, std::fmax(0.0, v - layout.state_max[s]));
      }
      problem_io->state_min[k][s] = layout.state_min[s] - widen_lo;
      problem_io->state_max[k][s] = layout.state_max[s] + widen_hi;
      qp.l(r) -= widen_lo;
      qp.u(r) += widen_hi;
      relaxed += (widen_lo > 0.0) + (widen_hi > 0.0);
    }
    out->relaxed_state_rows = relaxed;
  }
  if (!layout.has_rows(RowKind::Fov)) return;
  // FOV rows (eq. 16): n_j^T (p_k + dp_k/dU dU + dp_k/dx0 dx0) - s_fov <= m_j.
  for (int k = 1; k <= layout.num_stages; ++k) {
    const int cols = layout.inputs_before(k);
    const Vec3 p = lin.x[k].segment<3>(kPx) + lin.dx_dx0[k].topRows<3>() * dx0;
    for (int j = 0; j < kNumFovPlanes; ++j) {
      const int r = layout.row(RowKind::Fov, k, j);
      const Vec3& nj = problem.fov.normal_w[j];
      auto row = qp.C.row(r);
      row.head(cols).noalias() = nj.transpose() * lin.dx_du[k].topRows<3>().leftCols(cols);
      row.segment(cols, nv - cols).setZero();
      row(layout.slack_var(VarKind::FovSlack)) = -1.0;
      qp.l(r) = -kInfinity;
      qp.u(r) = problem.fov.offset[j] - nj.dot(p);
    }
  }
}

}  // namespace dodge::plan
