// Include cpp-httplib through here. It pulls in <resolv.h>, whose `_res` macro
// rewrites a parameter name inside Eigen's headers and breaks any file that
// includes Eigen afterwards; nothing here uses the resolver state.
//
// httplib's listen backlog is 5 by default: a burst of new connections beyond
// it has its SYNs dropped and retried a second later by the client's kernel,
// which reads as a 1 s stall. The kernel caps the value at net.core.somaxconn.
#pragma once

#ifndef CPPHTTPLIB_LISTEN_BACKLOG
#define CPPHTTPLIB_LISTEN_BACKLOG 1024
#endif
#include <httplib.h>

#undef _res
