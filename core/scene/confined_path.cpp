#include "scene/confined_path.h"

#include <fcntl.h>
#include <linux/openat2.h>
#include <sys/stat.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <cerrno>

namespace graft::scene {

namespace fs = std::filesystem;

namespace {

constexpr const char* kLeaves = "leaves the folder it must stay in";

// Closes a descriptor on every path out.
struct Descriptor {
  int fd;
  explicit Descriptor(int value) : fd(value) {}
  Descriptor(const Descriptor&) = delete;
  Descriptor& operator=(const Descriptor&) = delete;
  ~Descriptor() {
    if (fd >= 0) ::close(fd);
  }
};

// ENOSYS when the kernel (or a seccomp filter) has no openat2.
int open_beneath(int root_fd, const std::string& relative) {
#ifdef SYS_openat2
  open_how how{};
  how.flags = O_PATH | O_CLOEXEC;
  how.resolve = RESOLVE_BENEATH | RESOLVE_NO_MAGICLINKS;
  return static_cast<int>(::syscall(SYS_openat2, root_fd, relative.c_str(), &how, sizeof how));
#else
  errno = ENOSYS;
  return -1;
#endif
}

// The fallback: every part opened without following a link; a link anywhere
// on the way is refused (EXDEV, as openat2 says for an escape).
int open_walk(int root_fd, const fs::path& normal) {
  int current = ::fcntl(root_fd, F_DUPFD_CLOEXEC, 0);
  for (const fs::path& part : normal) {
    if (current < 0) return -1;
    Descriptor parent(current);
    current = ::openat(parent.fd, part.c_str(), O_PATH | O_NOFOLLOW | O_CLOEXEC);
    struct stat info {};
    if (current >= 0 && ::fstat(current, &info) == 0 && S_ISLNK(info.st_mode)) {
      ::close(current);
      errno = EXDEV;
      return -1;
    }
  }
  return current;
}

}  // namespace

std::optional<std::string> lexical_confinement_problem(const std::string& relative) {
  if (relative.empty()) return std::string("is empty");
  if (relative.find('\0') != std::string::npos) return std::string("holds a NUL");
  const fs::path path(relative);
  if (path.is_absolute() || path.has_root_name()) return std::string("is absolute; paths are relative to the document's folder");
  const fs::path normal = path.lexically_normal();
  if (!normal.empty() && *normal.begin() == "..") return std::string(kLeaves);
  return std::nullopt;
}

std::optional<std::string> confinement_problem(const fs::path& root, const std::string& relative) {
  if (auto problem = lexical_confinement_problem(relative)) return problem;
  const Descriptor root_fd(::open(root.c_str(), O_PATH | O_DIRECTORY | O_CLOEXEC));
  if (root_fd.fd < 0) return std::string("cannot be checked: its folder cannot be opened");
  const fs::path normal = fs::path(relative).lexically_normal();
  if (normal.empty() || normal == ".") return std::nullopt;  // the folder itself
  int fd = open_beneath(root_fd.fd, normal.string());
  if (fd < 0 && (errno == ENOSYS || errno == EPERM)) fd = open_walk(root_fd.fd, normal);
  const int error = fd < 0 ? errno : 0;
  if (fd >= 0) ::close(fd);
  if (error == EXDEV || error == ELOOP) return std::string(kLeaves) + " (through a symbolic link)";
  return std::nullopt;  // absent or unreadable: the reader says so
}

}  // namespace graft::scene
