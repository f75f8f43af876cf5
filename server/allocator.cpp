#include "allocator.h"

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace graft::server {

void limit_malloc_arenas(int arenas) {
#if defined(__GLIBC__)
  if (arenas > 0) mallopt(M_ARENA_MAX, arenas);
#else
  (void)arenas;
#endif
}

void return_freed_memory(std::size_t freed_nodes) {
#if defined(__GLIBC__)
  if (freed_nodes >= kTrimAfterNodes) malloc_trim(0);
#else
  (void)freed_nodes;
#endif
}

int read_malloc_arena_max(SettingsSection& live) {
  return static_cast<int>(live.integer("malloc_arena_max", 0, 1024));
}

}  // namespace graft::server
