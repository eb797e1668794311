#pragma once
// Reader of the plain-text .qp format of the Maros–Meszaros set (tests/qp/data/maros_meszaros/
// README.md): minimise ½xᵀPx + qᵀx + r s.t. l ≤ Cx ≤ u, lb ≤ x ≤ ub. Host code (std::vector).
#include <string>
#include <vector>

#include "dodge/qp/qp_types.hpp"

namespace dodge::qp::file {

struct Triplet {
  int row = 0, col = 0;
  double value = 0.0;
};

struct QpFile {
  std::string name, status;
  int n = 0, m = 0;
  double r = 0.0;          // objective constant
  double objective = 0.0;  // reference optimum (with r)
  std::vector<Triplet> P;  // upper triangle with diagonal
  std::vector<Triplet> C;
  std::vector<double> q, l, u, lb, ub;
};

// Reads path into out. On failure returns false and sets error to "path:line: what".
bool read_qp_file(const std::string& path, QpFile& out, std::string& error);

// Copies a file's problem into a solver's data; false when it exceeds the capacities.
template <int NMax, int MMax>
bool to_qp_data(const QpFile& f, QpData<NMax, MMax>& d) {
  if (f.n > NMax || f.m > MMax) return false;
  d.n = f.n;
  d.m = f.m;
  d.H.topLeftCorner(f.n, f.n).setZero();
  if (f.m > 0) d.C.topLeftCorner(f.m, f.n).setZero();
  for (const Triplet& t : f.P) {
    d.H(t.row, t.col) += t.value;
    if (t.row != t.col) d.H(t.col, t.row) += t.value;
  }
  for (const Triplet& t : f.C) d.C(t.row, t.col) += t.value;
  for (int i = 0; i < f.n; ++i) {
    d.g(i) = f.q[i];
    d.lb(i) = f.lb[i];
    d.ub(i) = f.ub[i];
  }
  for (int i = 0; i < f.m; ++i) {
    d.l(i) = f.l[i];
    d.u(i) = f.u[i];
  }
  return true;
}

}  // namespace dodge::qp::file
