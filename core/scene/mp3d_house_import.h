// Importer for Matterport3D house segmentations (the ASCII `.house` file,
// version 1.1, as the dataset's house_segmentations folder holds them).
//
// house -> levels -> regions -> objects become building -> floors -> rooms ->
// objects. A region's label is decoded from its documented one-letter code; its
// floor polygon and floor area come from its floor surface (S line labelled F
// and that surface's V lines), not from its box. Objects are oriented boxes
// from centre, two axes and radii (half-extents), named by the raw category,
// with the mpcat40 category in their attributes. Image (I) lines become posed
// frames with their intrinsics and no image file. Portals, panoramas and
// segments are not used.
#pragma once

#include <filesystem>
#include <string_view>

#include "scene/scene.h"

namespace graft::scene {

// True when the text starts like a house file ("ASCII 1.1").
bool looks_like_mp3d_house(std::string_view text);

// Bounded work: one pass over the lines, at most `max_lines` lines
// and lines of at most 64 KiB. Throws SceneFormatError whose failure names the
// line at fault.
Scene parse_mp3d_house(std::string_view text, const std::filesystem::path& file,
                       size_t max_lines);

// The label a region code stands for ("k" -> "kitchen"); "region" for codes
// the documentation does not list.
std::string mp3d_region_label(const std::string& code);

}  // namespace graft::scene
