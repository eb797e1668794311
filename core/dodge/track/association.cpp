#include "dodge/track/association.hpp"

#include <cmath>

#include "dodge/track/assignment.hpp"

namespace dodge {

bool make_measurements(const DetectionList& detections, const TrackerParams& params,
                       MeasurementSet& out) {
  out.size = detections.size();
  for (int j = 0; j < detections.size(); ++j) {
    const Detection& d = detections[j];
    out.z[j] = measurement_of(d);
    out.r[j] = measurement_covariance_of(d, params);
    out.usable[j] = !d.structure;
    out.inner_edge_axis[j] = side_cut_inner_edge_axis(d, params);
    out.visible_w[j] = d.size_w(1);
    const Eigen::LLT<MeasurementCovariance> llt(out.r[j]);
    if (llt.info() != Eigen::Success) return false;
    double log_det = 0.0;
    for (int i = 0; i < kTrackMeasurementDim; ++i) log_det += 2.0 * std::log(llt.matrixLLT()(i, i));
    out.log_det_r[j] = log_det;
  }
  return true;
}

void Association::clear() {
  for (int i = 0; i < kMaxTracks; ++i) {
    track_to_det[i] = -1;
    d2[i] = 0.0;
  }
  for (int j = 0; j < kMaxDetections; ++j) det_to_track[j] = -1;
  num_gated_pairs = 0;
  num_matched = 0;
  assignment_iterations = 0;
}

Status associate(const TrackList& tracks, const bool (&eligible)[kMaxTracks],
                 const MeasurementSet& m, const TrackerParams& params, Association& a) {
  // Compact the eligible, unmatched tracks (rows) and free detections (columns).
  int row_track[kMaxTracks];
  int col_det[kMaxDetections];
  int rows = 0;
  int cols = 0;
  for (int i = 0; i < tracks.size(); ++i)
    if (eligible[i] && a.track_to_det[i] < 0) row_track[rows++] = i;
  for (int j = 0; j < m.size; ++j)
    if (m.usable[j] && a.det_to_track[j] < 0) col_det[cols++] = j;
  if (rows == 0 || cols == 0) return Status::Ok;

  AssignmentProblem problem;
  problem.rows = rows;
  problem.cols = cols;
  double d2[kMaxAssignmentSize][kMaxAssignmentSize];
  Innovation innovation;
  for (int r = 0; r < rows; ++r) {
    const Track& t = tracks[row_track[r]];
    for (int c = 0; c < cols; ++c) {
      const int j = col_det[c];
      problem.allowed[r][c] = false;
      MeasurementVector z = m.z[j];
      shift_to_inner_edge(m.inner_edge_axis[j], m.visible_w[j], t.x, z);
      // Cheap exact pre-gate: d² ≥ ν_pᵀS_pp⁻¹ν_p ≥ ‖ν_p‖² / trace(S_pp).
      const double trace_spp = t.P.block<3, 3>(kTrackP, kTrackP).trace() + m.r[j].block<3, 3>(0, 0).trace();
      if ((z.head<3>() - t.x.segment<3>(kTrackP)).squaredNorm() > params.gate_chi2 * trace_spp)
        continue;
      if (!compute_innovation(t.x, t.P, z, m.r[j], innovation)) continue;
      if (!(innovation.d2 <= params.gate_chi2)) continue;
      double cost = innovation.d2 + (innovation.log_det_s - m.log_det_r[j]);
      if (cost < 0.0) cost = 0.0;  // rounding only: S ≥ R
      if (cost > kMaxAssignmentCost) cost = kMaxAssignmentCost;
      problem.cost[r][c] = cost;
      problem.allowed[r][c] = true;
      d2[r][c] = innovation.d2;
      ++a.num_gated_pairs;
    }
  }
  AssignmentResult result;
  const Status status = solve_assignment(problem, result);
  if (status != Status::Ok) return status;
  a.assignment_iterations += result.iterations;
  for (int r = 0; r < rows; ++r) {
    const int c = result.row_to_col[r];
    if (c < 0) continue;
    const int i = row_track[r];
    const int j = col_det[c];
    a.track_to_det[i] = j;
    a.det_to_track[j] = i;
    a.d2[i] = d2[r][c];
    ++a.num_matched;
  }
  return Status::Ok;
}

}  // namespace dodge
