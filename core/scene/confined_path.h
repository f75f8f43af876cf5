// Paths a document names (a manifest's scene files and frames folders, a
// frame's image) must stay inside the folder the document is confined to: an
// upload's own folder, or the folder an operator allows configured manifests
// to reach (scenes_root). A path is refused when it is absolute, when '..'
// leaves the folder, or when a symbolic link on the way leads out of it.
#pragma once

#include <filesystem>
#include <optional>
#include <string>

namespace graft::scene {

// Why `relative` may not be read beneath `root` (worded without either path,
// so it can be shown to whoever sent the document), or nothing when it may.
// After the lexical checks the path is opened beneath `root` with openat2's
// RESOLVE_BENEATH, which resolves relative symbolic links but never out of
// `root`, and refuses absolute ones (a link to /x, even inside `root`);
// where the kernel lacks openat2, each part is opened with O_NOFOLLOW and any
// symbolic link on the way is refused. A path that does not exist is not an
// escape: the reader reports it as missing.
std::optional<std::string> confinement_problem(const std::filesystem::path& root, const std::string& relative);

// The lexical checks alone (absolute, '..' leaving the folder), for paths
// read later through a check of their own (frame images at serving time).
std::optional<std::string> lexical_confinement_problem(const std::string& relative);

}  // namespace graft::scene
