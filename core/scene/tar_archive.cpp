#include "scene/tar_archive.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <set>

#include "common/error.h"

namespace graft::scene {
namespace {

constexpr size_t kBlock = 512;
// Linux's NAME_MAX and PATH_MAX less room for the folder an upload lands in:
// longer names are the sender's fault, refused before anything is written.
constexpr size_t kMaxNamePart = 255, kMaxPath = 3072;

// Header fields (offset, length), POSIX.1-1988 ustar.
struct Field {
  size_t offset, length;
};
constexpr Field kName{0, 100}, kSize{124, 12}, kChecksum{148, 8}, kType{156, 1}, kMagic{257, 6}, kPrefix{345, 155};

[[noreturn]] void refuse(size_t offset, const std::string& problem) {
  throw Error(ErrorKind::BadArgument, "tar archive, entry at byte " + std::to_string(offset) + ": " + problem,
              {{"archive_offset", offset}});
}

std::string_view field(std::string_view header, Field f) {
  std::string_view text = header.substr(f.offset, f.length);
  return text.substr(0, std::min(text.find('\0'), text.size()));
}

// An octal number, space or NUL padded, or GNU's base-256 form (high bit of
// the first byte set) for sizes beyond 8 GiB.
std::uint64_t number(std::string_view header, Field f, size_t offset, const char* what) {
  const std::string_view raw = header.substr(f.offset, f.length);
  std::uint64_t value = 0;
  if (static_cast<unsigned char>(raw[0]) & 0x80) {
    if (static_cast<unsigned char>(raw[0]) != 0x80) refuse(offset, std::string(what) + " is negative or too large");
    for (size_t i = 1; i < raw.size(); ++i) {
      if (value >> 56) refuse(offset, std::string(what) + " is too large");
      value = value << 8 | static_cast<unsigned char>(raw[i]);
    }
    return value;
  }
  size_t i = 0;
  while (i < raw.size() && raw[i] == ' ') ++i;
  bool any = false;
  for (; i < raw.size() && raw[i] >= '0' && raw[i] <= '7'; ++i, any = true) {
    if (value >> 60) refuse(offset, std::string(what) + " is too large");
    value = value * 8 + static_cast<std::uint64_t>(raw[i] - '0');
  }
  for (; i < raw.size(); ++i) {
    if (raw[i] != ' ' && raw[i] != '\0') refuse(offset, std::string(what) + " is not an octal number");
  }
  if (!any) refuse(offset, std::string(what) + " is empty");
  return value;
}

bool zero_block(std::string_view block) {
  return std::all_of(block.begin(), block.end(), [](char c) { return c == '\0'; });
}

void check_sum(std::string_view header, size_t offset) {
  const std::uint64_t stored = number(header, kChecksum, offset, "checksum");
  // The sum of the header's bytes with the checksum field read as spaces;
  // some old writers summed signed chars, which is accepted too.
  std::uint64_t unsigned_sum = 0;
  std::int64_t signed_sum = 0;
  for (size_t i = 0; i < kBlock; ++i) {
    const bool in_field = i >= kChecksum.offset && i < kChecksum.offset + kChecksum.length;
    const char c = in_field ? ' ' : header[i];
    unsigned_sum += static_cast<unsigned char>(c);
    signed_sum += static_cast<signed char>(c);
  }
  if (stored != unsigned_sum && static_cast<std::int64_t>(stored) != signed_sum) {
    refuse(offset, "header checksum does not match (not a tar archive, or a damaged one)");
  }
}

// '/'-separated, relative, without '.', empty or '..' parts; empty when the
// path names the archive's root ("./").
std::string normalised(std::string_view path, size_t offset) {
  if (path.empty()) refuse(offset, "an entry without a name");
  if (path.front() == '/') refuse(offset, "absolute path '" + std::string(path) + "'");
  if (path.find('\0') != std::string_view::npos || path.find('\\') != std::string_view::npos) {
    refuse(offset, "path '" + std::string(path) + "' holds a NUL or a backslash");
  }
  std::string out;
  size_t start = 0;
  while (start <= path.size()) {
    const size_t end = std::min(path.find('/', start), path.size());
    const std::string_view part = path.substr(start, end - start);
    if (part == "..") refuse(offset, "path '" + std::string(path) + "' leaves the archive ('..')");
    if (part.size() > kMaxNamePart) {
      refuse(offset, "a name in path '" + std::string(path.substr(0, 64)) + "...' is " + std::to_string(part.size()) +
                         " bytes; at most " + std::to_string(kMaxNamePart) + " are accepted");
    }
    if (!part.empty() && part != ".") {
      if (!out.empty()) out += '/';
      out += part;
    }
    start = end + 1;
  }
  if (out.size() > kMaxPath) {
    refuse(offset, "a path of " + std::to_string(out.size()) + " bytes; at most " + std::to_string(kMaxPath) +
                       " are accepted");
  }
  return out;
}

[[noreturn]] void refuse_write(int error, const std::string& relative) {
  if (error == ENOSPC || error == EDQUOT) {
    throw Error(ErrorKind::DiskFull,
                "no room to write '" + relative + "' in the data directory (live.data_dir)");
  }
  if (error == ENAMETOOLONG) throw Error(ErrorKind::BadArgument, "the file system refuses the name '" + relative + "' as too long");
  throw Error(ErrorKind::Internal, "could not write '" + relative + "': " + std::strerror(error));
}

// The "path" record of a pax extended header ("LEN key=value\n" records).
std::string pax_path(std::string_view records, size_t offset) {
  std::string path;
  while (!records.empty()) {
    const size_t space = records.find(' ');
    if (space == std::string_view::npos || space == 0) refuse(offset, "malformed pax header record");
    size_t length = 0;
    for (size_t i = 0; i < space; ++i) {
      if (records[i] < '0' || records[i] > '9' || length > records.size()) refuse(offset, "malformed pax record length");
      length = length * 10 + static_cast<size_t>(records[i] - '0');
    }
    if (length <= space + 1 || length > records.size() || records[length - 1] != '\n') {
      refuse(offset, "malformed pax header record");
    }
    const std::string_view record = records.substr(space + 1, length - space - 2);
    const size_t equals = record.find('=');
    if (equals == std::string_view::npos) refuse(offset, "pax record without '='");
    if (record.substr(0, equals) == "path") path = std::string(record.substr(equals + 1));
    if (record.substr(0, equals) == "size") refuse(offset, "pax size records (files over 8 GiB) are not accepted");
    records.remove_prefix(length);
  }
  return path;
}

}  // namespace

std::vector<TarFile> read_tar(std::string_view archive, const TarLimits& limits) {
  std::vector<TarFile> files;
  std::set<std::string> seen;
  std::string long_name;  // from a GNU 'L' or pax 'x' entry, for the next entry
  size_t entries = 0;
  std::uint64_t total = 0;
  size_t at = 0;
  while (true) {
    if (at + kBlock > archive.size()) {
      if (at == archive.size() && at > 0) break;  // no end-of-archive blocks: accepted, as tar does
      refuse(at, archive.empty() ? "empty archive" : "archive ends inside a header");
    }
    const std::string_view header = archive.substr(at, kBlock);
    if (zero_block(header)) break;  // end of archive
    check_sum(header, at);
    if (++entries > limits.max_entries) refuse(at, "more than " + std::to_string(limits.max_entries) + " entries");
    const std::uint64_t size = number(header, kSize, at, "size");
    const std::uint64_t padded = (size + kBlock - 1) / kBlock * kBlock;
    if (padded > archive.size() - at - kBlock) refuse(at, "size " + std::to_string(size) + " runs past the archive's end");
    const std::string_view content = archive.substr(at + kBlock, static_cast<size_t>(size));
    const char type = header[kType.offset];
    const size_t entry_at = at;
    at += kBlock + static_cast<size_t>(padded);

    if (type == 'L' || type == 'x') {
      if (size > 65536) refuse(entry_at, "extended name header over 64 KiB");
      long_name = type == 'L' ? std::string(content.substr(0, std::min(content.find('\0'), content.size())))
                              : pax_path(content, entry_at);
      continue;
    }
    if (type == 'g' || type == 'K') continue;  // global pax settings; a long link name (links are refused below)

    std::string name;
    if (!long_name.empty()) {
      name = std::move(long_name);
      long_name.clear();
    } else {
      const bool ustar = field(header, kMagic).substr(0, 5) == "ustar";
      const std::string_view prefix = ustar ? field(header, kPrefix) : std::string_view();
      name = prefix.empty() ? std::string(field(header, kName))
                            : std::string(prefix) + "/" + std::string(field(header, kName));
    }
    const std::string path = normalised(name, entry_at);
    if (type == '5') continue;  // a folder: implied by its files' paths
    if (type != '0' && type != '\0' && type != '7') {
      const std::string what = type == '1' ? "a hard link" : type == '2' ? "a symbolic link" : "not a plain file";
      refuse(entry_at, "'" + name + "' is " + what + " (only files and folders are accepted)");
    }
    if (path.empty()) refuse(entry_at, "a file without a name");
    if (size > limits.max_file_bytes) {
      refuse(entry_at, "'" + path + "' is " + std::to_string(size) + " bytes, over the limit of " +
                           std::to_string(limits.max_file_bytes));
    }
    total += size;
    if (total > limits.max_total_bytes) {
      refuse(entry_at, "the files hold more than " + std::to_string(limits.max_total_bytes) + " bytes");
    }
    if (!seen.insert(path).second) refuse(entry_at, "'" + path + "' appears twice");
    files.push_back({path, content});
  }
  if (!long_name.empty()) refuse(at, "an extended name header with no entry after it");
  return files;
}

void write_new_file(const std::filesystem::path& folder, const std::string& relative, std::string_view bytes) {
  namespace fs = std::filesystem;
  const fs::path target = folder / fs::path(relative);
  std::error_code ec;
  fs::create_directories(target.parent_path(), ec);
  if (ec) refuse_write(ec.value(), relative);
  const int fd = ::open(target.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
  if (fd < 0) refuse_write(errno, relative);
  for (size_t written = 0; written < bytes.size();) {
    const ssize_t n = ::write(fd, bytes.data() + written, bytes.size() - written);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const int error = n < 0 ? errno : ENOSPC;
      ::close(fd);
      refuse_write(error, relative);
    }
    written += static_cast<size_t>(n);
  }
  if (::close(fd) != 0) refuse_write(errno, relative);
}

std::vector<TarFile> extract_tar(std::string_view archive, const std::filesystem::path& folder,
                                 const TarLimits& limits) {
  std::vector<TarFile> files = read_tar(archive, limits);
  namespace fs = std::filesystem;
  if (fs::exists(folder)) throw Error(ErrorKind::Internal, "extract_tar: the target folder already exists");
  std::error_code ec;
  fs::create_directories(folder, ec);
  if (ec) refuse_write(ec.value(), ".");
  std::set<std::string> file_paths;
  for (const TarFile& f : files) file_paths.insert(f.path);
  for (const TarFile& f : files) {
    // "a" as a file and "a/b" as another would need "a" to be both.
    for (size_t slash = f.path.find('/'); slash != std::string::npos; slash = f.path.find('/', slash + 1)) {
      if (file_paths.count(f.path.substr(0, slash))) {
        throw Error(ErrorKind::BadArgument, "tar archive: '" + f.path.substr(0, slash) + "' is a file and a folder");
      }
    }
    write_new_file(folder, f.path, f.bytes);
  }
  return files;
}

}  // namespace graft::scene
