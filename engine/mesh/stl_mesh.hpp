// Triangle meshes read from STL files (what a designer exports from CAD or CT segmentation).
//
// TriangleMesh: an indexed mesh in its own mesh frame M (for the DM implants, the implant frame:
// x anterior, y superior, z lateral). Vertices are welded: corners of the file's triangle soup
// that lie within weld_tolerance_m of an earlier vertex become that vertex (a spatial hash with
// cells of the tolerance, first-come representative, so the result is deterministic). Per
// triangle the mesh stores the unit normal from the vertex winding by the right-hand rule,
// n = (b - a) x (c - a) / |(b - a) x (c - a)|, and the area A = |(b - a) x (c - a)| / 2 [m^2].
// The facet normals stored in an STL file are not used for geometry: exporters often write
// zeros, and the DM implant files carry stale ones (the winding normal turned 90 deg about x,
// as if the vertices were rotated from z-up to y-up after the normals were written; their
// winding is outward and consistent). stored_normal_mismatches counts facets whose stored normal
// points against the winding (n_stored . n < 0): zero for a consistent file, large for inverted
// winding, anything for stale normals.
// Triangles that collapse when welded (two equal vertex indices) or have zero area are dropped
// and counted in dropped_degenerate; file_triangle_count is the count in the file.
//
// readStl(path, scale_to_m): binary or ASCII STL. The format is decided by size, not by the word
// "solid" (binary headers often begin with it, or with "MESHMIXER..."): a file of exactly
// 84 + 50 n bytes, n being the little-endian uint32 triangle count at byte 80, is binary (a text
// file cannot match: its bytes 80-83 would declare at least 0x09090909 triangles). Otherwise a
// file of text bytes (no NUL or control characters) must begin with "solid" and follow the grammar
//   solid [name] { facet normal nx ny nz  outer loop  vertex x y z (x3)  endloop  endfacet }
//   endsolid [name]
// (keywords in any case; the rest of a 'solid' or 'endsolid' line is its name; several solids in
// one file are accepted and all their facets read), and any other file is a damaged binary STL,
// whose size is diagnosed against its declared count (truncated, wrong count, trailing bytes).
// Coordinates are multiplied by scale_to_m (metres per file unit: 1 for the DM files, which are
// in metres; 1e-3 for files in mm). Every defect throws InputError naming the file and what is
// wrong: missing or unreadable, empty, not an STL, binary size that does not match the
// declared triangle count (truncated or wrong count), NaN/Inf coordinates (with the triangle),
// ASCII syntax errors (with the line), no triangles.
#pragma once

#include <array>
#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include "engine/common/pose.hpp"

namespace tkasim {

struct TriangleMesh {
  std::string name;                           // where it came from (file path), for messages
  std::vector<Vec3> vertices_M;               // welded vertex positions in M [m]
  std::vector<std::array<int, 3>> triangles;  // vertex indices, counter-clockwise about normal
  std::vector<Vec3> normals_M;                // unit triangle normals in M (from the winding)
  std::vector<double> areas;                  // triangle areas [m^2], > 0
  std::size_t file_triangle_count = 0;        // triangles in the source (before dropping)
  std::size_t dropped_degenerate = 0;         // collapsed or zero-area triangles dropped
  std::size_t stored_normal_mismatches = 0;   // stored facet normals against the winding

  std::size_t triangleCount() const { return triangles.size(); }
  std::size_t vertexCount() const { return vertices_M.size(); }
  const Vec3& getVertex(std::size_t triangle, int corner) const {
    return vertices_M[static_cast<std::size_t>(triangles[triangle][corner])];
  }
  Vec3 calcCentroid(std::size_t triangle) const;  // in M [m]
  double calcTotalArea() const;                   // [m^2]
  // Smallest axis-aligned box around the vertices, in M [m].
  void calcBoundingBox(Vec3& min_M, Vec3& max_M) const;
};

// One triangle of a soup: three corners in M [m].
using TriangleCorners = std::array<Vec3, 3>;

// Welds a triangle soup into a TriangleMesh (see the header comment). Throws InputError when a
// corner is not finite (naming the triangle), the tolerance is negative, or no triangle is left.
// stored_normals_M, when not empty, holds one stored facet normal per triangle (for the count of
// mismatches; zero or non-finite stored normals are ignored).
TriangleMesh buildTriangleMesh(const std::vector<TriangleCorners>& soup_M, std::string name,
                               double weld_tolerance_m = 1e-9,
                               const std::vector<Vec3>& stored_normals_M = {});

// Reads a binary or ASCII STL (see the header comment). scale_to_m: metres per file unit (> 0).
TriangleMesh readStl(const std::filesystem::path& path, double scale_to_m = 1.0,
                     double weld_tolerance_m = 1e-9);

// Writes a binary STL (80-byte header, facets as float32 in file units = metres / scale_to_m),
// for tests and for exporting selected regions. Throws InputError when the file cannot be written.
void writeBinaryStl(const std::filesystem::path& path, const TriangleMesh& mesh,
                    double scale_to_m = 1.0);

}  // namespace tkasim
