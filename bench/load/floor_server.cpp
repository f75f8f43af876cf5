// The floor for the HTTP load figures: a bare cpp-httplib server that answers
// every GET, POST and PUT with one constant JSON body, no parsing, no routing, no
// log. What the library and the kernel cost on this machine, measured in the
// same run as graft-server so each figure can be given as a ratio to it.
//
//   load-floor-server WORKERS    prints "listening on PORT" (a free port)
#include <httplib.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>

int main(int argc, char** argv) {
  const int workers = argc > 1 ? std::max(1, std::atoi(argv[1])) : 16;
  httplib::Server server;
  server.set_tcp_nodelay(true);  // as graft-server: no Nagle delay between head and body
  server.set_keep_alive_timeout(60);
  server.new_task_queue = [workers] { return new httplib::ThreadPool(static_cast<size_t>(workers)); };
  const auto reply = [](const httplib::Request&, httplib::Response& res) {
    res.set_content("{\"distance\":1.0}", "application/json");
  };
  server.Get(".*", reply);
  server.Post(".*", reply);
  server.Put(".*", reply);  // the floor of a scene upload (bench/load/live_memory.py)
  const int port = server.bind_to_any_port("127.0.0.1");
  if (port <= 0) return 1;
  std::printf("listening on %d\n", port);
  std::fflush(stdout);
  return server.listen_after_bind() ? 0 : 1;
}
