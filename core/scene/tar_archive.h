// Scene formats made of folders (a manifest with its frames, a ScanNet
// export, a .house file with its images) travel as one tar archive. This
// reads POSIX ustar, pax and GNU tar archives held in memory, as GNU tar and
// bsdtar write them, and refuses anything that is not plain files and
// folders: links, devices, absolute paths, '..', duplicate paths, and sizes
// beyond the archive or the limits.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace graft::scene {

struct TarLimits {
  size_t max_entries = 100000;             // files and folders together
  std::uint64_t max_file_bytes = std::uint64_t{1} << 30;
  std::uint64_t max_total_bytes = std::uint64_t{4} << 30;  // of all files
};

struct TarFile {
  std::string path;        // relative, '/'-separated, normalised ("a/b.json")
  std::string_view bytes;  // a view into the archive
};

// The archive's regular files in archive order. Throws Error(BadArgument)
// naming the entry and its byte offset for anything refused.
std::vector<TarFile> read_tar(std::string_view archive, const TarLimits& limits = {});

// Writes `bytes` to folder/relative, creating the folders on the way. Errors
// name `relative`, never `folder`: DiskFull (507) when the disk or
// quota is full, BadArgument when the file system refuses the name as too
// long, Internal otherwise.
void write_new_file(const std::filesystem::path& folder, const std::string& relative, std::string_view bytes);

// read_tar, then each file written under `folder` (created; it must not exist)
// by write_new_file.
std::vector<TarFile> extract_tar(std::string_view archive, const std::filesystem::path& folder,
                                 const TarLimits& limits = {});

}  // namespace graft::scene
