// The C library's allocator, told how this server uses it. A scene version is
// built on one worker thread and freed on whichever thread drops it last, so
// each of glibc's per-thread arenas ends up holding freed pages of some large
// version that it never hands back on its own: six PUT/DELETE cycles of a
// 100k-object scene grew the process by 1.9 GB with nothing alive. Bounding
// the arenas and trimming after a large version is freed keeps the resident
// size where the live scenes put it. Elsewhere than glibc both do nothing.
#pragma once

#include <cstddef>

#include "settings_section.h"

namespace graft::server {

// mallopt(M_ARENA_MAX) (live.malloc_arena_max); 0 keeps the library's default
// (8 per core). Call once at start, before threads allocate.
void limit_malloc_arenas(int arenas);
// live.malloc_arena_max, checked (0 to 1024).
int read_malloc_arena_max(SettingsSection& live);

// Hands free memory in every arena back to the system (malloc_trim), when the
// version just freed held at least kTrimAfterNodes objects and frames: small
// versions free too little to be worth a walk over every arena.
inline constexpr std::size_t kTrimAfterNodes = 10000;
void return_freed_memory(std::size_t freed_nodes);

}  // namespace graft::server
