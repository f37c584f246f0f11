# grasp::hull — convex hull with coplanar facet merging (thesis §6.2).
# CGAL and Qhull are private: the public header shows only Eigen and std types.
# CGAL is confined to cgal_hull.cpp, Qhull (reentrant C API) to qhull_hull.cpp.
grasp_add_library(NAME hull
  SRCS
    cgal_hull.cpp
    convex_hull.cpp
    facet_members.cpp
    facet_merging.cpp
    hull_prefilter.cpp
    qhull_hull.cpp
    quickhull.cpp
  PUBLIC_LINK_LIBS grasp::core
  PRIVATE_LINK_LIBS CGAL::CGAL Qhull::qhull_r fmt::fmt)
