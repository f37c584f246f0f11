#pragma once
// The objects of the thesis experiments (ch. 8) as triangle meshes.
//
// §8.2 names the grasp repeatability object, a rectangular block of
// 85 x 57 x 40 mm and 0.057 kg; §8.3 the graspability objects: a cube of
// 50.5 mm and 0.1376 kg (§8.3.1), an L-shaped block of 0.0164 kg (§8.3.2), a
// T-shaped block of 0.0204 kg (§8.3.3) and a hexagonal nut of 0.42 kg
// (§8.3.4). The thesis gives no sizes for the last three; the sizes here are
// chosen so that each can be grasped by the thesis gripper (jaw opening about
// 42-70 mm, §10.2) in some orientation, and the nut's match its mass in steel.
// docs/objects.md gives every dimension with the reasoning:
//
//   block    85 x 57 x 40 mm box
//   cube     50.5 mm cube
//   l_block  L profile 60 x 45 mm with 20 mm thick legs, 25 mm deep
//   t_block  T profile: bar 60 x 20 mm, stem 20 mm wide, 50 mm overall, 25 mm deep
//   hex_nut  55 mm across flats, 28 mm thick, 30 mm bore (a 24-sided prism)
//
// Object frame o: origin at the centre of the bottom face's bounding
// rectangle, z up, the object resting flat on its largest face at z = 0
// (the L and T blocks lie on their L/T-shaped face, the nut on a hexagonal
// face). X_WO = identity therefore places the object flat on the table at the
// world origin. Meshes are closed and oriented outward (grasp/core/mesh.hpp).
//
// The L and T blocks and the nut are not convex. MuJoCo collides a mesh through
// its convex hull only, so each model also carries convex pieces whose union
// is the object: one box for the block and the cube, two boxes for the L and
// the T, and 24 convex hexahedra around the nut's bore (one per bore segment).
//
//   grasp::ObjectModel nut = grasp::MakeThesisObject(grasp::ThesisObject::kHexNut);
//   grasp::ObjectModel same = grasp::MakeThesisObject(grasp::ThesisObjectFromName("hex_nut"));
#include <array>
#include <string>
#include <string_view>
#include <vector>

#include "grasp/core/mesh.hpp"

namespace grasp {

enum class ThesisObject { kRectangularBlock, kCube, kLBlock, kTBlock, kHexNut };

/// All five, in thesis order (§8.2, §8.3.1 ... §8.3.4).
inline constexpr std::array<ThesisObject, 5> kAllThesisObjects = {ThesisObject::kRectangularBlock, ThesisObject::kCube,
                                                                  ThesisObject::kLBlock, ThesisObject::kTBlock,
                                                                  ThesisObject::kHexNut};

/// Segments of the polygon that stands in for the nut's circular bore; it
/// deviates from the 15 mm circle by at most 15 mm * (1 - cos 7.5°) = 0.13 mm.
inline constexpr int kHexNutBoreSegments = 24;

/// Points in the thesis's example object model (Figure 6-4, §6.2.1: 2704
/// points); with the nut's surface area this fixes the areal density of the
/// bundled clouds (ThesisCloudDensityPerM2).
inline constexpr int kThesisModelPoints = 2704;

struct ObjectModel {
  /// Short name: "block", "cube", "l_block", "t_block" or "hex_nut".
  std::string name;
  /// One line of ASCII (fit for file headers): what it is, its size, the thesis section.
  std::string description;
  /// Mass from the thesis. [kg]
  double mass_kg = 0.0;
  /// Closed, outward-oriented surface in the object frame o. [m]
  TriangleMesh mesh;
  /// Closed convex meshes in frame o whose union is the object and whose
  /// volumes sum to the mesh's volume.
  std::vector<TriangleMesh> convex_pieces;
};

ObjectModel MakeThesisObject(ThesisObject object);

/// "block", "cube", "l_block", "t_block" or "hex_nut".
const char* ThesisObjectName(ThesisObject object);

/// Inverse of ThesisObjectName; throws InvalidArgumentError listing the valid names.
ThesisObject ThesisObjectFromName(std::string_view name);

/// kThesisModelPoints divided by the hex nut's surface area: about 2.29e5
/// points per m², a mean spacing of about 2.1 mm. [1/m²]
double ThesisCloudDensityPerM2();

}  // namespace grasp
