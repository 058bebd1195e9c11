// Closed, outward-facing triangle meshes of the mockup-kitchen objects, built
// from stacked convex rings. Metres; every object's origin is the centre of
// its bottom face, z up, so it rests on the table with z = 0.
#pragma once

#include "reasoning/types.h"

#include <string>
#include <vector>

namespace motive {

/// A box of size_x × size_y × size_z.
TriangleMesh MakeBoxMesh(double size_x, double size_y, double size_z);

/// A prism whose footprint is a size_x × size_y rectangle with corners
/// rounded to `corner_radius` (< half the smaller side).
TriangleMesh MakeRoundedBoxMesh(double size_x, double size_y, double size_z, double corner_radius);

/// A cylinder of `radius` and `height`.
TriangleMesh MakeCylinderMesh(double radius, double height, int segments = 32);

/// A solid truncated cone: `bottom_radius` at z = 0, `top_radius` at `height`.
TriangleMesh MakeFrustumMesh(double bottom_radius, double top_radius, double height, int segments = 40);

/// A bottle: a rounded-box body of size_x × size_y up to `shoulder_height`,
/// narrowing to a round neck of `neck_radius` that ends at `height`.
TriangleMesh MakeBottleMesh(double size_x, double size_y, double height, double shoulder_height,
                            double neck_radius);

/// The mesh of a mockup-kitchen object by its domain name (cracker_box,
/// sugar_box, tomato_soup_can, mustard_bottle, potted_meat_can, bowl), with
/// the YCB objects' sizes. Throws std::invalid_argument for another name.
TriangleMesh MakeKitchenObjectMesh(const std::string& object_name);

/// The symmetries of a mockup-kitchen object's mesh, as models_info.json
/// declares them (BOP): the round ones (tomato_soup_can, a cylinder; bowl, a
/// frustum) look the same after any turn about their z axis through the
/// origin; the boxes, the bottle and the rounded box get none (the printed
/// objects they stand for are not symmetric). Throws std::invalid_argument
/// for another name.
ObjectSymmetries KitchenObjectSymmetries(const std::string& object_name);

}  // namespace motive
