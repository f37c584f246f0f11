// The Qhull backend: the thesis's own tool (§6.2.4, qconvex with an off-plane
// allowance), through Qhull's reentrant C API (the C++ wrapper of Qhull 2020.2
// does not compile as C++20). The only translation unit that includes Qhull.
//
// Qhull is run as "qhull C-<allowance>": centrum pre-merging, so a facet whose
// centrum lies within the allowance of a neighbour's hyperplane is merged with
// it (see docs/hull.md for how this differs from our vertex-distance merging).
#include <algorithm>
#include <csetjmp>
#include <cstdio>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "grasp/core/error.hpp"
#include "hull_internal.hpp"

extern "C" {
#include <libqhull_r/qhull_ra.h>
}

namespace grasp::internal {
namespace {

/// Reads the merged facets of a finished Qhull run into `out`. Qhull reports
/// errors by longjmp to qh->errexit, so this function sets its own jump point
/// and keeps no automatic objects with destructors (the output lives in the
/// caller). Returns 0 or Qhull's exit code.
int ReadQhullFacets(qhT* qh, QhullHullData* out) {
  const int code = setjmp(qh->errexit);  // NOLINT(cert-err52-cpp): Qhull's error protocol
  if (code != 0) {
    qh->NOerrexit = True;
    return code;
  }
  qh->NOerrexit = False;
  qh_getarea(qh, qh->facet_list);  // facet->f.area, qh->totarea, qh->totvol
  facetT* facet = nullptr;
  vertexT* vertex = nullptr;
  vertexT** vertexp = nullptr;
  FORALLfacets {
    // In 3-d, qh_facet3vertex walks the facet's ridges and returns its
    // vertices in order around it.
    setT* vertices = qh_facet3vertex(qh, facet);
    out->facets.emplace_back();
    QhullFacetData* data = &out->facets.back();
    FOREACHvertex_(vertices) { data->vertex_indices.push_back(qh_pointid(qh, vertex->point)); }
    qh_settempfree(qh, &vertices);
    data->normal = Eigen::Vector3d(facet->normal[0], facet->normal[1], facet->normal[2]);
    data->offset = facet->offset;
    data->qhull_area = facet->f.area;
  }
  FORALLvertices { out->vertex_indices.push_back(qh_pointid(qh, vertex->point)); }
  out->total_area = qh->totarea;
  out->total_volume = qh->totvol;
  out->max_outside = qh->max_outside;
  out->min_vertex = qh->min_vertex;
  qh->NOerrexit = True;
  return 0;
}

/// Qhull's messages: the first non-empty line, or a note that there was none.
std::string FirstMessageLine(std::FILE* file) {
  if (file == nullptr) return "(no message)";
  std::rewind(file);
  char line[512];
  while (std::fgets(line, sizeof line, file) != nullptr) {
    std::string text(line);
    while (!text.empty() && (text.back() == '\n' || text.back() == '\r')) text.pop_back();
    if (!text.empty()) return text;
  }
  return "(no message)";
}

}  // namespace

QhullHullData RunQhull(const Eigen::Matrix3Xd& points, double allowance) {
  const int n = static_cast<int>(points.cols());
  // Qhull wants a mutable, contiguous x y z array; Matrix3Xd is one, but a
  // copy keeps the caller's points untouched whatever Qhull does with them.
  std::vector<coordT> coordinates(points.data(), points.data() + 3 * static_cast<std::size_t>(n));
  QhullHullData out;
  out.command = fmt::format("qhull C-{:.17g}", allowance);
  std::vector<char> command(out.command.begin(), out.command.end());
  command.push_back('\0');

  // Qhull writes errors and warnings to errfile (never stderr): a temporary
  // file whose first line becomes the exception message.
  std::FILE* errfile = std::tmpfile();
  if (errfile == nullptr) errfile = std::fopen("/dev/null", "w");
  if (errfile == nullptr) throw Error("Qhull backend: cannot open a temporary file for Qhull's messages");

  qhT qh_storage;
  qhT* qh = &qh_storage;
  qh_zero(qh, errfile);
  int exitcode = qh_new_qhull(qh, 3, n, coordinates.data(), False, command.data(), nullptr, errfile);
  if (exitcode == 0) exitcode = ReadQhullFacets(qh, &out);
  const std::string message = exitcode != 0 ? FirstMessageLine(errfile) : std::string();
  qh_freeqhull(qh, !qh_ALL);
  int still_long = 0;
  int total_long = 0;
  qh_memfreeshort(qh, &still_long, &total_long);
  std::fclose(errfile);
  GRASP_CHECK(still_long == 0 && total_long == 0, "Qhull did not free all of its memory");
  if (exitcode != 0) {
    throw DegenerateInputError(fmt::format("Qhull (\"{}\") failed on {} points with exit code {}: {}", out.command,
                                           n, exitcode, message));
  }

  // Orient every facet's vertex loop counter-clockwise about Qhull's outward
  // normal (qh_facet3vertex's direction depends on the facet's orientation flag).
  for (auto& facet : out.facets) {
    Eigen::Vector3d vector_area = Eigen::Vector3d::Zero();
    const std::size_t count = facet.vertex_indices.size();
    GRASP_CHECK(count >= 3, "Qhull returned a facet with fewer than 3 vertices");
    const Eigen::Vector3d first = points.col(facet.vertex_indices[0]);
    for (std::size_t i = 1; i + 1 < count; ++i) {
      vector_area += (points.col(facet.vertex_indices[i]) - first).cross(points.col(facet.vertex_indices[i + 1]) - first);
    }
    if (vector_area.dot(facet.normal) < 0.0) std::reverse(facet.vertex_indices.begin(), facet.vertex_indices.end());
  }
  std::sort(out.vertex_indices.begin(), out.vertex_indices.end());
  return out;
}

}  // namespace grasp::internal
