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

// Valid objects (checked by MakeSimObject and both loaders before any mass
// property is computed; InvalidArgumentError naming the object or file and
// the value):
//  - mass in [kMinSimObjectMassKg, kMaxSimObjectMassKg];
//  - the largest extent of the collision pieces' bounding box in
//    [kMinSimObjectExtentM, kMaxSimObjectExtentM], every vertex within
//    kMaxSimObjectReachM of the object frame's origin;
//  - each collision piece encloses at least kMinSimPieceVolumeM3 (MuJoCo
//    computes every mesh's own inertia and fails on flat or tiny ones);
//  - the principal moments of inertia positive, the smallest at least
//    kMinSimInertiaRatio of the largest.
/// 1 g: a fiftieth of the lightest thesis object (the 57 g block); lighter
/// objects are far outside what a 26 N parallel-jaw gripper is for. [kg]
inline constexpr double kMinSimObjectMassKg = 0.001;
/// 20 kg: 30 times the heaviest bundled YCB object (0.67 kg), 50 times the
/// 420 g nut; more than any grasp of a 0.5 m object with these jaws lifts. [kg]
inline constexpr double kMaxSimObjectMassKg = 20.0;
/// 5 mm: a fifth of the thinnest thesis object (the 25 mm L- and T-blocks);
/// catches specks and meshes written in the wrong unit (a 50 mm part in km). [m]
inline constexpr double kMinSimObjectExtentM = 0.005;
/// 0.5 m: beyond the 0.32 × 0.44 m playfield and 7× the 70 mm opening; a mesh
/// in millimetres (1000× too large) is refused. [m]
inline constexpr double kMaxSimObjectExtentM = 0.5;
/// Geometry this far from the object frame's origin (the MuJoCo body frame). [m]
inline constexpr double kMaxSimObjectReachM = 1.0;
/// Volume of each collision piece: a 0.1 mm cube. [m³]
inline constexpr double kMinSimPieceVolumeM3 = 1e-12;
/// Smallest / largest principal moment of inertia. [-]
inline constexpr double kMinSimInertiaRatio = 1e-6;

struct SimObject {
  std::string name;
  /// Surface for rendering, frame o. [m]
  TriangleMesh visual_mesh_O;
  /// Convex pieces the physics collides with, frame o. [m]
  std::vector<TriangleMesh> collision_pieces_O;
  MassProperties mass;
  /// Outward unit normals (frame o) of the faces the object can rest on.
  std::vector<Eigen::Vector3d> support_normals_O;
  /// What a loader changed in its input, one sentence each (e.g. an inside-out
  /// mesh turned outward); empty for the thesis objects.
  std::vector<std::string> notes;
};

/// A SimObject from pieces and a mass: computes mass properties and support
/// normals. Throws InvalidArgumentError naming the object for a mass, size or
/// inertia out of range ("Valid objects") or pieces that are not closed and
/// outward (see ComputeMassProperties).
SimObject MakeSimObject(std::string name, TriangleMesh visual_mesh_O, std::vector<TriangleMesh> collision_pieces_O,
                        double mass_kg);

/// A thesis object with its convex pieces and thesis mass.
SimObject MakeSimThesisObject(ThesisObject object);

/// A mesh file (OBJ/STL/PLY) of `mass_kg`; `piece_paths` are convex pieces for
/// collision (empty: the mesh itself, i.e. its convex hull). The mesh and each
/// piece must be closed solids (RequireClosedSolid, grasp/core/mesh.hpp;
/// docs/formats.md): a consistently inward mesh is turned outward and noted in
/// SimObject::notes, an open, non-manifold, mixed-orientation or flat one is
/// refused with DegenerateInputError naming the file and the bad edges.
/// Throws FileError from the readers, InvalidArgumentError for a bad mass or
/// size (see "Valid objects"), each starting with the file's path.
SimObject LoadSimObjectFromMesh(const std::filesystem::path& mesh_path, double mass_kg,
                                const std::vector<std::filesystem::path>& piece_paths = {});

/// A YCB object of `ycb_dir` (the folder holding masses.json, <name>.xml and
/// <name>/textured_coacd_*.stl). The object frame is the MJCF body frame.
/// Throws FileError naming the file for missing or malformed files.
SimObject LoadYcbObject(const std::filesystem::path& ycb_dir, const std::string& name);

}  // namespace grasp
