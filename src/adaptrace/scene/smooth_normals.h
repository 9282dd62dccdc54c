#pragma once
// Smooth vertex normals for meshes that have none (a mesh's "smooth": true,
// docs/scene-format.md): each vertex's normal averages the normals of the triangles around
// it, except across a crease, where the vertex is split and each side keeps its own.

#include <adaptrace/scene/scene_description.h>

namespace adaptrace {

// Replaces mesh.normals (and any it had) with smooth ones. Corners of triangles that share a
// position are smoothed together when the triangles are joined through edges whose two
// triangle normals are at most `crease_angle_degrees` (0 to 180) apart; each such fan of
// corners becomes one vertex, its normal the corners' triangle normals weighted by the
// corner angles. Positions are compared by value, so duplicated vertices in the input are
// smoothed across too. A triangle of no area joins nothing and its corners get +z (it is never
// hit). Positions are not moved; vertices no triangle uses are dropped. Throws
// std::length_error for more than 2^32 / 3 triangles.
void ComputeSmoothNormals(TriangleMesh& mesh, float crease_angle_degrees);

}  // namespace adaptrace
