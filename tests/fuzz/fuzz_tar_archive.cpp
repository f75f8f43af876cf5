// read_tar on any bytes. Checked: it returns or throws graft::Error
// BadArgument (400), nothing else; every file it returns is a view inside
// the input, under a relative path with no empty, '.' or '..' part, and no
// path comes twice.
#include <set>
#include <string>

#include "common/error.h"
#include "fuzz_support.h"
#include "scene/tar_archive.h"

using graft::fuzz::fail;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view archive(reinterpret_cast<const char*>(data), size);
  graft::scene::TarLimits limits;
  limits.max_entries = 64;
  limits.max_file_bytes = 1 << 20;
  limits.max_total_bytes = 1 << 20;
  std::vector<graft::scene::TarFile> files;
  try {
    files = graft::scene::read_tar(archive, limits);
  } catch (const graft::Error& e) {
    if (e.kind() != graft::ErrorKind::BadArgument) fail(std::string("a refusal that is not a 400: ") + e.what());
    return 0;
  }
  std::set<std::string> seen;
  for (const auto& f : files) {
    if (f.bytes.data() < archive.data() || f.bytes.data() + f.bytes.size() > archive.data() + archive.size())
      fail("a file's bytes lie outside the archive: " + f.path);
    if (f.path.empty() || f.path.front() == '/' || f.path.back() == '/') fail("a bad path: " + f.path);
    size_t start = 0;
    while (start <= f.path.size()) {
      const size_t end = std::min(f.path.find('/', start), f.path.size());
      const std::string part = f.path.substr(start, end - start);
      if (part.empty() || part == "." || part == "..") fail("a path part '" + part + "' in " + f.path);
      start = end + 1;
    }
    if (!seen.insert(f.path).second) fail("a path twice: " + f.path);
  }
  return 0;
}
