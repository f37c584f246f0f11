# grasp::render — the simulated workcell's renderer: RGB images, label images
# and single rays of a RenderScene through a Tsai camera, with point lights,
# the ring light, the line laser's stripe, ring-barcode targets and the dot-grid
# card (thesis §3.1, §4.3, §5.2, §5.3, §7.6). Embree (ray casting) and fmt are
# private: the public headers show only Eigen, grasp::camera, grasp::core and
# grasp::hardware's Image (docs/render.md).
find_package(embree 3 REQUIRED CONFIG)
grasp_add_library(NAME render
  SRCS
    render_scene.cpp
    lights.cpp
    render_geometry.cpp
    render_shading.cpp
    renderer.cpp
  PUBLIC_LINK_LIBS grasp::camera grasp::hardware grasp::core Eigen3::Eigen
  PRIVATE_LINK_LIBS embree fmt::fmt)
# sqrt without the errno branch (we never read errno); no reassociation, so images stay bit-exact.
target_compile_options(grasp_render PRIVATE -fno-math-errno)
