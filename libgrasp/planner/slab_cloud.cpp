#include "slab_cloud.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace grasp::internal {

SlabCloud::SlabCloud(const Eigen::Matrix3Xd& points, double cell_m) {
  const std::size_t n = static_cast<std::size_t>(points.cols());
  px_.resize(n);
  py_.resize(n);
  pz_.resize(n);
  index_.resize(n);
  qx_.resize(n);
  qy_.resize(n);
  qz_.resize(n);
  kept_.resize(n);
  cell_start_.assign(1, 0);
  if (n == 0) return;
  const Eigen::Vector3d lo = points.rowwise().minCoeff();
  const Eigen::Vector3d extent = points.rowwise().maxCoeff() - lo;
  // A dense table of cells: no more than about four a point (the box of a thin or sparse cloud
  // would otherwise hold mostly empty cells).
  double cell = std::isfinite(cell_m) && cell_m > 0.0 ? cell_m : std::max(extent.maxCoeff(), 1e-9);
  const double max_cells = 4.0 * static_cast<double>(n) + 64.0;
  Eigen::Vector3d dims;
  for (;;) {
    dims = (extent / cell).array().floor() + 1.0;
    if (dims.prod() <= max_cells) break;
    cell *= 1.25;
  }
  const std::int64_t last[3] = {static_cast<std::int64_t>(dims.x()) - 1, static_cast<std::int64_t>(dims.y()) - 1,
                                static_cast<std::int64_t>(dims.z()) - 1};
  const double inverse = 1.0 / cell;
  std::vector<std::uint32_t> cell_of(n);  // at most 4n + 64 cells
  std::vector<std::size_t> count(static_cast<std::size_t>(dims.prod()) + 1, 0);
  const double* xyz = points.data();
  for (std::size_t i = 0; i < n; ++i) {
    std::int64_t id[3];
    for (int a = 0; a < 3; ++a) {  // p − lo ≥ 0: the truncation is the floor
      id[a] = std::min(static_cast<std::int64_t>((xyz[3 * i + a] - lo[a]) * inverse), last[a]);
    }
    cell_of[i] = static_cast<std::uint32_t>((id[0] * (last[1] + 1) + id[1]) * (last[2] + 1) + id[2]);
    ++count[cell_of[i] + 1];
  }
  for (std::size_t c = 1; c < count.size(); ++c) count[c] += count[c - 1];
  // Stable: ascending cloud index within a cell.
  std::vector<std::size_t> fill(count.begin(), count.end() - 1);
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t k = fill[cell_of[i]]++;
    px_[k] = xyz[3 * i];
    py_[k] = xyz[3 * i + 1];
    pz_[k] = xyz[3 * i + 2];
    index_[k] = static_cast<int>(i);
  }
  // The occupied cells, each with the box of its own points.
  for (std::size_t c = 0; c + 1 < count.size(); ++c) {
    if (count[c + 1] == count[c]) continue;
    Eigen::Vector3d box_lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
    Eigen::Vector3d box_hi = -box_lo;
    for (std::size_t k = count[c]; k < count[c + 1]; ++k) {
      const Eigen::Vector3d p(px_[k], py_[k], pz_[k]);
      box_lo = box_lo.cwiseMin(p);
      box_hi = box_hi.cwiseMax(p);
    }
    cell_centre_.push_back(0.5 * (box_lo + box_hi));
    cell_half_.push_back(0.5 * (box_hi - box_lo));
    cell_start_.push_back(count[c + 1]);
  }
}

void SlabCloud::Build(const Eigen::Matrix3d& R_WG, const Eigen::Vector3d& origin, double slab, double z_max) {
  const double ox = origin.x(), oy = origin.y(), oz = origin.z();
  const double r00 = R_WG(0, 0), r10 = R_WG(1, 0), r20 = R_WG(2, 0);
  const double r01 = R_WG(0, 1), r11 = R_WG(1, 1), r21 = R_WG(2, 1);
  const double r02 = R_WG(0, 2), r12 = R_WG(1, 2), r22 = R_WG(2, 2);
  const double* __restrict px = px_.data();
  const double* __restrict py = py_.data();
  const double* __restrict pz = pz_.data();
  double* __restrict out_x = qx_.data();
  double* __restrict out_y = qy_.data();
  double* __restrict out_z = qz_.data();
  int* __restrict kept = kept_.data();
  std::size_t m = 0;
  projected_cells_ = 0;
#if defined(__SSE2__)
  const __m128d o_x = _mm_set1_pd(ox), o_y = _mm_set1_pd(oy), o_z = _mm_set1_pd(oz);
  const __m128d a00 = _mm_set1_pd(r00), a10 = _mm_set1_pd(r10), a20 = _mm_set1_pd(r20);
  const __m128d a01 = _mm_set1_pd(r01), a11 = _mm_set1_pd(r11), a21 = _mm_set1_pd(r21);
  const __m128d a02 = _mm_set1_pd(r02), a12 = _mm_set1_pd(r12), a22 = _mm_set1_pd(r22);
  const __m128d abs_mask = _mm_castsi128_pd(_mm_set1_epi64x(0x7fffffffffffffffLL));
  const __m128d slab2 = _mm_set1_pd(slab), z_max2 = _mm_set1_pd(z_max);
  const __m128d inf2 = _mm_set1_pd(std::numeric_limits<double>::infinity());
  const __m128d minus_inf2 = _mm_set1_pd(-std::numeric_limits<double>::infinity());
  __m128d x_lo2 = inf2, x_hi2 = minus_inf2;
#endif
  // The kept points' range along x_G (a point not kept counts as ±∞).
  double x_lo = std::numeric_limits<double>::infinity();
  double x_hi = -x_lo;
  for (std::size_t c = 0; c < cell_centre_.size(); ++c) {
    // The cell's box in the frame: its centre's q_y and q_z, and the box's half extent along y_G and z_G.
    const Eigen::Vector3d& centre = cell_centre_[c];
    const Eigen::Vector3d& half = cell_half_[c];
    const double dx = centre.x() - ox, dy = centre.y() - oy, dz = centre.z() - oz;
    const double y = (r01 * dx + r11 * dy) + r21 * dz;
    const double reach_y = std::abs(r01) * half.x() + std::abs(r11) * half.y() + std::abs(r21) * half.z();
    if (std::abs(y) - reach_y > slab + kCellSlack) continue;
    const double z = (r02 * dx + r12 * dy) + r22 * dz;
    const double reach_z = std::abs(r02) * half.x() + std::abs(r12) * half.y() + std::abs(r22) * half.z();
    if (z - reach_z > z_max + kCellSlack) continue;
    ++projected_cells_;
    // The cell's points: every one projected and listed, and kept by advancing past it (no branch per
    // point: their order is random with respect to the slab). q = R_WGᵀ (p − origin), each component
    // summed as Eigen's 3-vector dot sums it, two points at a time with SSE2 (every x86-64; GCC 12 does
    // not vectorise this loop itself), the rest one at a time with the same operations in the same order.
    const std::size_t n = cell_start_[c + 1];
    std::size_t i = cell_start_[c];
#if defined(__SSE2__)
    for (; i + 2 <= n; i += 2) {
      const __m128d qdx = _mm_sub_pd(_mm_loadu_pd(px + i), o_x);
      const __m128d qdy = _mm_sub_pd(_mm_loadu_pd(py + i), o_y);
      const __m128d qdz = _mm_sub_pd(_mm_loadu_pd(pz + i), o_z);
      const __m128d qx = _mm_add_pd(_mm_add_pd(_mm_mul_pd(a00, qdx), _mm_mul_pd(a10, qdy)), _mm_mul_pd(a20, qdz));
      const __m128d qy = _mm_add_pd(_mm_add_pd(_mm_mul_pd(a01, qdx), _mm_mul_pd(a11, qdy)), _mm_mul_pd(a21, qdz));
      const __m128d qz = _mm_add_pd(_mm_add_pd(_mm_mul_pd(a02, qdx), _mm_mul_pd(a12, qdy)), _mm_mul_pd(a22, qdz));
      _mm_storeu_pd(out_x + i, qx);
      _mm_storeu_pd(out_y + i, qy);
      _mm_storeu_pd(out_z + i, qz);
      const __m128d in = _mm_and_pd(_mm_cmple_pd(_mm_and_pd(qy, abs_mask), slab2), _mm_cmple_pd(qz, z_max2));
      x_lo2 = _mm_min_pd(x_lo2, _mm_or_pd(_mm_and_pd(in, qx), _mm_andnot_pd(in, inf2)));
      x_hi2 = _mm_max_pd(x_hi2, _mm_or_pd(_mm_and_pd(in, qx), _mm_andnot_pd(in, minus_inf2)));
      const int keep = _mm_movemask_pd(in);
      kept[m] = static_cast<int>(i);
      m += static_cast<std::size_t>(keep & 1);
      kept[m] = static_cast<int>(i + 1);
      m += static_cast<std::size_t>((keep >> 1) & 1);
    }
#endif
    for (; i < n; ++i) {
      const double qdx = px[i] - ox, qdy = py[i] - oy, qdz = pz[i] - oz;
      out_x[i] = (r00 * qdx + r10 * qdy) + r20 * qdz;
      out_y[i] = (r01 * qdx + r11 * qdy) + r21 * qdz;
      out_z[i] = (r02 * qdx + r12 * qdy) + r22 * qdz;
      const bool keep = (std::abs(out_y[i]) <= slab) & (out_z[i] <= z_max);  // no short circuit
      x_lo = std::min(x_lo, keep ? out_x[i] : std::numeric_limits<double>::infinity());
      x_hi = std::max(x_hi, keep ? out_x[i] : -std::numeric_limits<double>::infinity());
      kept[m] = static_cast<int>(i);
      m += static_cast<std::size_t>(keep);
    }
  }
#if defined(__SSE2__)
  double lanes[2];
  _mm_storeu_pd(lanes, x_lo2);
  x_lo = std::min({x_lo, lanes[0], lanes[1]});
  _mm_storeu_pd(lanes, x_hi2);
  x_hi = std::max({x_hi, lanes[0], lanes[1]});
#endif
  // Bins of about kPointsPerBin points, at least kMinBin wide.
  const double extent = m > 0 ? x_hi - x_lo : 0.0;
  const std::size_t wanted = std::max<std::size_t>(1, m / kPointsPerBin);
  const double width = std::max(kMinBin, extent / static_cast<double>(wanted));
  bins_ = std::min(wanted, static_cast<std::size_t>(extent / width) + 1);
  x0_ = x_lo;
  inv_width_ = 1.0 / width;
  last_bin_ = static_cast<double>(bins_ - 1);
  // A counting sort on the bin, in kLanes interleaved counters: consecutive points (of one cell) mostly
  // share a bin, and a single counter per bin would make each increment wait for the previous one.
  // The order within a bin is therefore not the cloud's; no query depends on it.
  bin_.resize(m);
  count_.assign(bins_ * kLanes, 0);
  for (std::size_t k = 0; k < m; ++k) {
    bin_[k] = BinOf(qx_[static_cast<std::size_t>(kept_[k])]);
    ++count_[bin_[k] * kLanes + (k % kLanes)];
  }
  start_.resize(bins_ + 1);
  std::size_t offset = 0;
  for (std::size_t b = 0; b < bins_; ++b) {
    start_[b] = offset;
    for (std::size_t lane = 0; lane < kLanes; ++lane) {
      const std::size_t c = count_[b * kLanes + lane];
      count_[b * kLanes + lane] = offset;  // from here on: where the lane's next point goes
      offset += c;
    }
  }
  start_[bins_] = offset;
  points_.resize(m);
  for (std::size_t k = 0; k < m; ++k) {
    const std::size_t src = static_cast<std::size_t>(kept_[k]);
    points_[count_[bin_[k] * kLanes + (k % kLanes)]++] = {qx_[src], qy_[src], qz_[src], index_[src]};
  }
  lo_x_.resize(bins_);
  hi_x_.resize(bins_);
  min_z_.resize(bins_);
  for (std::size_t b = 0; b < bins_; ++b) {
    double lo = std::numeric_limits<double>::infinity();
    double hi = -lo;
    double z = lo;
    for (std::size_t k = start_[b]; k < start_[b + 1]; ++k) {
      lo = std::min(lo, points_[k].x);
      hi = std::max(hi, points_[k].x);
      z = std::min(z, points_[k].z);
    }
    lo_x_[b] = lo;
    hi_x_[b] = hi;
    min_z_[b] = z;
  }
}

}  // namespace grasp::internal
