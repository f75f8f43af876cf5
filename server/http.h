// Include cpp-httplib through here. It pulls in <resolv.h>, whose `_res` macro
// rewrites a parameter name inside Eigen's headers and breaks any file that
// includes Eigen afterwards; nothing here uses the resolver state.
#pragma once

#include <httplib.h>

#undef _res
