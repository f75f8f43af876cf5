// The vertex positions of a PLY file (a reconstruction's mesh or point cloud,
// e.g. ScanNet's <scene>_vh_clean_2.ply), as the PLY format describes them:
// a text header (`ply`, `format ascii|binary_little_endian 1.0`, `element`
// and `property` lines, `end_header`), then each element's records in order.
// The `vertex` element must have scalar x, y and z properties of any PLY
// scalar type; other properties, and elements before it (lists included),
// are skipped; elements after it are not read. Coordinates must be finite
// and within 1e6 m of the origin.
//
// A small reader rather than a library: Debian's libopen3d-dev (the one
// maintained PLY reader there, with PCL's) would pull Open3D and its
// dependency tree (GL, GLFW, Filament, ~hundreds of MB) into the image to read
// three numbers per vertex.
#pragma once

#include <filesystem>
#include <string_view>
#include <vector>

#include "scene/scene.h"

namespace graft::scene {

// At most `max_vertices` vertices. Throws SceneFormatError naming the file and
// the header or ASCII line at fault (for binary data, the byte offset).
std::vector<Vec3> read_ply_vertices(std::string_view bytes, const std::filesystem::path& file,
                                    size_t max_vertices);

}  // namespace graft::scene
