// A scene upload (PUT /v1/scenes/{id}) staged exactly as the server stages it
// (server::stage_scene: the tar extracted or the JSON written into a fresh
// upload folder, then load_ready_scenes confined to it), followed by what
// GET .../frames/{i}/image reads. Byte 0 picks the body: even, the rest is a
// tar archive; odd, the rest is a JSON document (a manifest, a native scene)
// in which every "$OUT" becomes the absolute path of a folder outside the
// sandbox, so seeds can name host paths that exist.
//
// Checked, with the open family (open, openat, their 64 forms, fopen, and
// openat2 through syscall) interposed while an upload is handled: every file
// opened resolves (readlink of /proc/self/fd/N, so symbolic links count)
// inside the sandbox, and no absolute path outside it is even tried; a
// refusal is a 4xx (or 507) whose message and details hold neither the
// upload folders' absolute path nor the content of a sentinel file outside,
// unless the body itself held them.
#include <dlfcn.h>
#include <fcntl.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <csignal>
#include <cstdarg>
#include <filesystem>
#include <fstream>

#include "common/error.h"
#include "error_mapping.h"
#include "common/json_input.h"
#include "ego/ego.h"
#include "fuzz_support.h"
#include "scene_upload.h"

using namespace graft;
using graft::fuzz::fail;
namespace fs = std::filesystem;

namespace {

constexpr const char* kSentinel = "graft-fuzz-sentinel-7c1e9a";

struct Sandbox {
  fs::path top;      // removed at exit
  fs::path inside;   // where uploads go: every open must resolve beneath it
  fs::path outside;  // holds the sentinel (and a picture) no upload may read
};

const Sandbox& sandbox() {
  static const Sandbox* const box = [] {
    const fs::path dir = fs::exists("/dev/shm") ? "/dev/shm" : "/tmp";
    auto* b = new Sandbox;
    b->top = fs::canonical(dir) / ("graft_fuzz_upload_" + std::to_string(getpid()));
    b->inside = b->top / "sandbox";
    b->outside = b->top / "outside";
    fs::create_directories(b->inside / "data");
    // frames/ is a ScanNet frames folder, so a manifest's frames entry aimed at it would read it.
    const fs::path frames = b->outside / "frames";
    for (const char* sub : {"color", "pose", "intrinsic"}) fs::create_directories(frames / sub);
    for (const fs::path& file : {b->outside / "secret.json", b->outside / "secret.jpg", frames / "color" / "0.jpg"}) {
      std::ofstream(file) << kSentinel;
    }
    std::ofstream(frames / "frames.txt") << "axisAlignment = 1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1\n";
    std::ofstream(frames / "pose" / "0.txt") << "1 0 0 0\n0 1 0 0\n0 0 1 1.5\n0 0 0 1\n";
    std::ofstream(frames / "intrinsic" / "intrinsic_color.txt") << "500 0 320 0\n0 500 240 0\n0 0 1 0\n0 0 0 1\n";
    std::atexit([] { std::error_code ignored; fs::remove_all(sandbox().top, ignored); });
    return b;
  }();
  return *box;
}

// Set while an upload is handled, on this thread only (libFuzzer's own files
// are opened outside that window); cleared inside a check so it opens nothing.
thread_local bool armed = false;

bool beneath(const std::string& path, const std::string& root) {
  return path == root || (path.size() > root.size() && path.compare(0, root.size(), root) == 0 && path[root.size()] == '/');
}

// `attempt`: also refuse a failed open of an absolute path outside (not for
// openat2, whose RESOLVE_BENEATH refuses such a path in the kernel).
void check_opened(int fd, const char* asked, bool attempt = true) {
  if (!armed) return;
  const int saved = errno;
  armed = false;
  const std::string root = sandbox().inside.string();
  if (fd >= 0) {
    char target[4096];
    const std::string link = "/proc/self/fd/" + std::to_string(fd);
    const ssize_t n = readlink(link.c_str(), target, sizeof target - 1);
    if (n < 0) fail("cannot read " + link + " after opening " + asked);
    target[n] = '\0';
    if (!beneath(target, root)) fail(std::string("opened outside the sandbox: ") + target + " (asked for " + asked + ")");
  } else if (attempt && asked[0] == '/') {
    const std::string normal = fs::path(asked).lexically_normal().string();
    if (!beneath(normal, root)) fail(std::string("tried to open outside the sandbox: ") + asked);
  }
  armed = true;
  errno = saved;
}

template <typename Function>
Function real(const char* name) {
  void* symbol = dlsym(RTLD_NEXT, name);
  if (!symbol) fail(std::string("no ") + name + " to forward to");
  return reinterpret_cast<Function>(symbol);
}

mode_t mode_argument(int flags, va_list args) {
  return (flags & O_CREAT) || (flags & O_TMPFILE) == O_TMPFILE ? static_cast<mode_t>(va_arg(args, int)) : 0;
}

int checked(int fd, const char* path) {
  check_opened(fd, path);
  return fd;
}

}  // namespace

// The interposed open family: each call goes on to libc's, then is checked.
extern "C" {

using OpenFunction = int (*)(const char*, int, ...);
using OpenAtFunction = int (*)(int, const char*, int, ...);

int open(const char* path, int flags, ...) {
  static const auto next = real<OpenFunction>("open");
  va_list args;
  va_start(args, flags);
  const mode_t mode = mode_argument(flags, args);
  va_end(args);
  return checked(next(path, flags, mode), path);
}

int open64(const char* path, int flags, ...) {
  static const auto next = real<OpenFunction>("open64");
  va_list args;
  va_start(args, flags);
  const mode_t mode = mode_argument(flags, args);
  va_end(args);
  return checked(next(path, flags, mode), path);
}

int openat(int dir, const char* path, int flags, ...) {
  static const auto next = real<OpenAtFunction>("openat");
  va_list args;
  va_start(args, flags);
  const mode_t mode = mode_argument(flags, args);
  va_end(args);
  return checked(next(dir, path, flags, mode), path);
}

int openat64(int dir, const char* path, int flags, ...) {
  static const auto next = real<OpenAtFunction>("openat64");
  va_list args;
  va_start(args, flags);
  const mode_t mode = mode_argument(flags, args);
  va_end(args);
  return checked(next(dir, path, flags, mode), path);
}

FILE* fopen(const char* path, const char* mode) {
  static const auto next = real<FILE* (*)(const char*, const char*)>("fopen");
  FILE* file = next(path, mode);
  check_opened(file ? fileno(file) : -1, path);
  return file;
}

FILE* fopen64(const char* path, const char* mode) {
  static const auto next = real<FILE* (*)(const char*, const char*)>("fopen64");
  FILE* file = next(path, mode);
  check_opened(file ? fileno(file) : -1, path);
  return file;
}

// openat2 has no libc wrapper: callers reach it through syscall(). Six
// arguments are always read (the x86-64 and AArch64 ABIs pass them in
// registers), which ASan would call an overflow of the caller's frame.
__attribute__((no_sanitize("address"))) long syscall(long number, ...) {
  va_list args;
  va_start(args, number);
  long a[6];
  for (long& value : a) value = va_arg(args, long);
  va_end(args);
  static const auto next = real<long (*)(long, ...)>("syscall");
  const long result = next(number, a[0], a[1], a[2], a[3], a[4], a[5]);
#ifdef SYS_openat2
  if (number == SYS_openat2) check_opened(static_cast<int>(result), reinterpret_cast<const char*>(a[1]), false);
#endif
  return result;
}

}  // extern "C"

namespace {

const server::UploadSettings& settings() {
  static const server::UploadSettings* const s = [] {
    auto* u = new server::UploadSettings;
    u->data_dir = sandbox().inside / "data";
    u->max_scene_bytes = 1 << 20;
    u->store.complete_scene = [](const scene::Scene& scene) { return ego::compute_visible_frames(scene, ego::Params{}); };
    return u;
  }();
  return *s;
}

// The error body as server/error_mapping sends it (bad UTF-8 replaced).
std::string as_sent(const Error& e) { return graft::server::error_reply(e).body.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace); }

// `body` is what the client sent: echoing it back (a parse error's context)
// tells the client nothing new, so only text it did not send counts.
void check_refusal(int status, const std::string& text, const std::string& body) {
  // 507 is a full RAM disk, not a finding.
  if ((status < 400 || status >= 500) && status != 507) fail("a refusal that is not a 4xx (" + std::to_string(status) + "): " + text);
  const auto leaks = [&](const std::string& secret) {
    return text.find(secret) != std::string::npos && body.find(secret) == std::string::npos;
  };
  if (leaks(sandbox().inside.string())) fail("a refusal names a server path: " + text);
  if (leaks(kSentinel)) fail("a refusal holds a host file's content: " + text);
}

// What GET .../frames/{i}/image reads (the route's own reader).
void serve_images(const scene::Scene& scene, const std::string& body) {
  for (const auto& frame : scene.frames()) {
    if (frame.image_path.empty()) continue;
    try {
      const std::string bytes = ego::read_frame_image(scene, frame.index).bytes;
      if (bytes.find(kSentinel) != std::string::npos) fail("frame " + std::to_string(frame.index) + " serves a host file");
    } catch (const Error& e) {
      check_refusal(graft::server::http_status(e.kind()), as_sent(e), body);
    }
  }
}

std::string with_outside_paths(std::string text) {
  const std::string outside = sandbox().outside.string();
  for (size_t at = text.find("$OUT"); at != std::string::npos; at = text.find("$OUT", at + outside.size())) {
    text.replace(at, 4, outside);
  }
  return text;
}

// A crash while armed: libFuzzer's handler then writes the input outside the
// sandbox, so disarm first and hand the signal on to it.
struct sigaction previous[NSIG];

void disarm_and_forward(int signal, siginfo_t* info, void* context) {
  armed = false;
  const struct sigaction& next = previous[signal];
  if (next.sa_flags & SA_SIGINFO) {
    next.sa_sigaction(signal, info, context);
  } else if (next.sa_handler != SIG_IGN && next.sa_handler != SIG_DFL) {
    next.sa_handler(signal);
  } else {
    sigaction(signal, &next, nullptr);
    raise(signal);
  }
}

void disarm_on_crash() {
  for (const int signal : {SIGABRT, SIGSEGV, SIGBUS, SIGFPE, SIGILL}) {
    struct sigaction mine {};
    mine.sa_sigaction = disarm_and_forward;
    mine.sa_flags = SA_SIGINFO | SA_NODEFER;
    sigaction(signal, &mine, &previous[signal]);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  static const bool handlers = (disarm_on_crash(), true);
  (void)handlers;
  const bool tar = data[0] % 2 == 0;
  const std::string body = tar ? std::string(fuzz::as_text(data + 1, size - 1))
                               : with_outside_paths(std::string(fuzz::as_text(data + 1, size - 1)));
  static std::uint64_t counter = 0;
  const server::UploadSettings& upload = settings();
  armed = true;
  try {
    const server::StagedScene staged = server::stage_scene("fuzz", body, tar, ++counter, upload);
    serve_images(staged.scene, body);
  } catch (const Error& e) {
    check_refusal(graft::server::http_status(e.kind()), as_sent(e), body);
  } catch (const json_input::InputError& e) {
    check_refusal(400, e.what(), body);
  } catch (const std::exception& e) {
    armed = false;
    fail(std::string("an exception the server would answer with 500: ") + e.what());
  }
  armed = false;
  return 0;
}
