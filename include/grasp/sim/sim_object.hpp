#pragma once
// Objects for the physics of the simulated workcell (thesis §8.2–8.3, §8.5).
//
// A SimObject is what the physics needs to drop, settle and grasp an object:
// convex collision pieces (MuJoCo collides a mesh through its convex hull
// only, so a non-convex object must be a union of convex pieces), mass
// properties computed from those pieces (grasp/sim/mass_properties.hpp) and
// the outward normals of the faces it can rest on, which define its tilt.
// The visual mesh is kept for the renderer.
//
// Sources:
//  - the thesis objects (grasp/core/thesis_objects.hpp), with their convex
//    pieces and thesis masses;
//  - any mesh file that ReadMesh reads (OBJ/STL/PLY), optionally with files
//    of convex pieces (without them the mesh's convex hull collides);
//  - the bundled YCB objects (shared/objects/ycb/<name>): the
//    textured_coacd_*.stl pieces, the mass from masses.json, and the geom
//    offset `pos` of the collision geoms in <name>.xml; the files' inertias
//    are ignored (they are wrong, see the README there).
//
// Resting faces ("support normals"): the triangles of the pieces whose plane
// has every vertex of every piece on its inner side (within 0.1 mm), i.e. the
// faces of the object's convex hull. An object lies flat when one of these
// normals points straight down (tilt 0, grasp/sim/physics.hpp).
//
//   grasp::SimObject block = grasp::MakeSimThesisObject(grasp::ThesisObject::kRectangularBlock);
//   grasp::SimObject brick = grasp::LoadYcbObject("/work/shared/objects/ycb", "foam_brick");
#include <Eigen/Core>
#include <filesystem>
#include <string>
#include <vector>

#include "grasp/core/mesh.hpp"
#include "grasp/core/thesis_objects.hpp"
#include "grasp/sim/mass_properties.hpp"

namespace grasp {

struct SimObject {
  std::string name;
  /// Surface for rendering, frame o. [m]
  TriangleMesh visual_mesh_O;
  /// Convex pieces the physics collides with, frame o. [m]
  std::vector<TriangleMesh> collision_pieces_O;
  MassProperties mass;
  /// Outward unit normals (frame o) of the faces the object can rest on.
  std::vector<Eigen::Vector3d> support_normals_O;
};

/// A SimObject from pieces and a mass: computes mass properties and support
/// normals. Throws InvalidArgumentError (see ComputeMassProperties).
SimObject MakeSimObject(std::string name, TriangleMesh visual_mesh_O, std::vector<TriangleMesh> collision_pieces_O,
                        double mass_kg);

/// A thesis object with its convex pieces and thesis mass.
SimObject MakeSimThesisObject(ThesisObject object);

/// A mesh file (OBJ/STL/PLY) of `mass_kg`; `piece_paths` are convex pieces for
/// collision (empty: the mesh itself, i.e. its convex hull). Throws FileError
/// from the readers, InvalidArgumentError for a bad mass.
SimObject LoadSimObjectFromMesh(const std::filesystem::path& mesh_path, double mass_kg,
                                const std::vector<std::filesystem::path>& piece_paths = {});

/// A YCB object of `ycb_dir` (the folder holding masses.json, <name>.xml and
/// <name>/textured_coacd_*.stl). The object frame is the MJCF body frame.
/// Throws FileError naming the file for missing or malformed files.
SimObject LoadYcbObject(const std::filesystem::path& ycb_dir, const std::string& name);

}  // namespace grasp
