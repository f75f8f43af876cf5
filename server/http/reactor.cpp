#include "http/reactor.h"

#include <arpa/inet.h>
#include <netdb.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <sys/epoll.h>
#include <sys/eventfd.h>
#include <sys/resource.h>
#include <sys/socket.h>
#include <sys/uio.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <iterator>
#include <list>
#include <map>
#include <mutex>
#include <optional>
#include <thread>
#include <unordered_map>
#include <vector>

#include "common/error.h"

namespace graft::server {

namespace {

// After a refusal: how long, and how much, is read and dropped before the
// close, so the client can read the error instead of a reset.
constexpr auto kLingerTotal = std::chrono::seconds(1);
constexpr auto kLingerQuiet = std::chrono::milliseconds(100);
constexpr std::size_t kLingerBytes = 1 << 20;
// Descriptors run out (EMFILE): accepting pauses this long instead of spinning.
constexpr auto kAcceptPause = std::chrono::milliseconds(100);
// How often the timekeeper looks at the deadlines: they are kept to within it.
constexpr auto kTimerTick = std::chrono::milliseconds(100);
constexpr int kListenBacklog = 4096;  // the kernel caps it at net.core.somaxconn
constexpr int kEventBatch = 256;
constexpr std::uint64_t kListenerId = 0, kWakeId = 1, kFirstConnectionId = 2;
constexpr std::uint32_t kReadEvents = EPOLLIN | EPOLLRDHUP | EPOLLONESHOT;
constexpr std::uint32_t kWriteEvents = EPOLLOUT | EPOLLONESHOT;

const char* reason_phrase(int status) {
  switch (status) {
    case 100: return "Continue";
    case 200: return "OK";
    case 201: return "Created";
    case 204: return "No Content";
    case 400: return "Bad Request";
    case 401: return "Unauthorized";
    case 403: return "Forbidden";
    case 404: return "Not Found";
    case 405: return "Method Not Allowed";
    case 408: return "Request Timeout";
    case 409: return "Conflict";
    case 412: return "Precondition Failed";
    case 413: return "Content Too Large";
    case 415: return "Unsupported Media Type";
    case 422: return "Unparseable Content";
    case 429: return "Too Many Requests";
    case 431: return "Request Header Fields Too Large";
    case 500: return "Internal Server Error";
    case 502: return "Bad Gateway";
    case 503: return "Service Unavailable";
    case 504: return "Gateway Timeout";
    default: return "";
  }
}

bool is_framing_header(const std::string& name) {
  const httplib::detail::ci less;
  const auto same = [&](const char* other) { return !less(name, other) && !less(other, name); };
  return same("Content-Length") || same("Connection") || same("Transfer-Encoding");
}

std::string response_head(const RequestHead& head, httplib::Response& res, bool keep_open) {
  if (res.status == -1) res.status = 200;
  std::string out = "HTTP/1.1 " + std::to_string(res.status) + " " + reason_phrase(res.status) + "\r\n";
  for (const auto& [name, value] : res.headers) {
    // The loop owns framing; a value with a line break would split the header.
    if (is_framing_header(name) || value.find_first_of("\r\n") != std::string::npos) continue;
    out.append(name).append(": ").append(value).append("\r\n");
  }
  out += "Content-Length: " + std::to_string(res.body.size()) + "\r\n";
  if (!keep_open) {
    out += "Connection: close\r\n";
  } else if (head.request.version == "HTTP/1.0") {
    out += "Connection: keep-alive\r\n";
  }
  out += "\r\n";
  return out;
}

std::string peer_address(const sockaddr_storage& addr) {
  char text[INET6_ADDRSTRLEN] = "";
  if (addr.ss_family == AF_INET) {
    inet_ntop(AF_INET, &reinterpret_cast<const sockaddr_in&>(addr).sin_addr, text, sizeof text);
  } else if (addr.ss_family == AF_INET6) {
    inet_ntop(AF_INET6, &reinterpret_cast<const sockaddr_in6&>(addr).sin6_addr, text, sizeof text);
  }
  return text;
}

}  // namespace

void raise_open_file_limit() {
  rlimit limit{};
  if (getrlimit(RLIMIT_NOFILE, &limit) != 0 || limit.rlim_cur == limit.rlim_max) return;
  limit.rlim_cur = limit.rlim_max;
  setrlimit(RLIMIT_NOFILE, &limit);
}

class Reactor::Loop {
 public:
  Loop(const ConnectionSettings& settings, std::size_t workers, BodyRulesFor body_rules, Handler handler,
       Logger logger, ConnectionStats& stats);
  ~Loop();

  int bind();
  bool run();
  void request_drain() { drain_requested_ = true; }

 private:
  // Who has the connection: the event loop (idle, reading a request,
  // writing a response, lingering after a refusal), a thread serving its
  // request (AtWorker), or nobody (closing).
  enum class State { Idle, Reading, AtWorker, Writing, Lingering, Closing };
  // What follows a response once it is written.
  enum class After { KeepAlive, Close, Linger };
  // What a finished response leaves the connection with.
  enum class Next { Dispatch, Read, Idle };
  using Timers = std::multimap<Clock::time_point, std::uint64_t>;

  struct Connection {
    Connection(int socket, std::uint64_t number, std::string peer, bool within_limits)
        : fd(socket), id(number), address(std::move(peer)), counted(within_limits), in(socket) {}
    const int fd;
    const std::uint64_t id;
    const std::string address;
    bool counted;  // towards server.max_connections and the per-address cap (not once lingering)
    State state = State::Idle;
    ConnectionInput in;
    PendingRequest request;
    std::size_t served = 0;
    // The response being written: head, body, bytes sent, what follows.
    std::string out_head, out_body;
    std::size_t out_sent = 0;
    After after = After::KeepAlive;
    std::size_t dropped = 0;  // while lingering
    Clock::time_point linger_end{};
    // The one deadline, and the place in the idle list (under the lock).
    Timers::iterator timer;
    bool has_timer = false;
    ConnectionStats::Closed timer_closes = ConnectionStats::Closed::KeepAliveTimeout;
    std::list<std::uint64_t>::iterator idle_at;
    bool in_idle_list = false;
    Clock::time_point idle_since{};
  };

  // Under the lock.
  void accept_all();
  void admit(int fd, const sockaddr_storage& addr);
  void refuse_connection(Connection& c, const Error& error);
  void on_event(Connection& c);
  void read_available(Connection& c);
  void write_available(Connection& c);
  void linger_available(Connection& c);
  void dispatch(Connection& c);
  void settle(Connection& c, State state, Clock::time_point at);
  void start_linger(Connection& c);
  void close_connection(Connection& c);
  void release(Connection& c);
  void set_timer(Connection& c, Clock::time_point when, ConnectionStats::Closed closes);
  void set_request_timer(Connection& c);
  void clear_timer(Connection& c);
  void enter_idle(Connection& c, Clock::time_point since);
  void leave_idle(Connection& c);
  void expire_timers(Clock::time_point now);
  bool drain_step(Clock::time_point now);
  void close_idle(bool fresh_too);
  void follow();

  // Outside the lock, by the thread that took the connection's request.
  void serve(Connection& c);
  // `at`: before the response was sent (an idle connection's idle-since).
  void handback(Connection& c, State state, Clock::time_point at);

  // Whoever has the connection.
  State after_response(Connection& c);
  Next begin_next_request(Connection& c);
  void compose(Connection& c, const RequestHead& head, httplib::Response& res, After after, bool keep_open);
  // Sends what the socket takes now; false when the peer is gone.
  bool send_available(Connection& c);
  bool send_continue(Connection& c);
  void arm(Connection& c, std::uint32_t events);
  void wake();

  const ConnectionSettings settings_;
  const std::size_t workers_;
  const BodyRulesFor body_rules_;
  const Handler handler_;
  const Logger logger_;
  ConnectionStats& stats_;
  int listener_ = -1;
  int epoll_ = -1;
  int wake_fd_ = -1;
  std::uint64_t next_id_ = kFirstConnectionId;
  std::unordered_map<std::uint64_t, std::unique_ptr<Connection>> connections_;
  std::unordered_map<std::string, std::size_t> per_address_;
  std::size_t counted_ = 0;
  std::list<std::uint64_t> idle_;  // longest idle first
  Timers timers_;
  bool accept_paused_ = false;
  Clock::time_point accept_resumes_{};

  // Every thread waits on the epoll set and serves the requests it finds
  // complete itself (no hand-off to another thread); the connection table,
  // the timers and the idle list are shared under mutex_, which is never held
  // across a handler.
  std::mutex mutex_;
  std::vector<Connection*> ready_;  // dispatched while the lock is held, served after
  std::vector<std::thread> threads_;
  bool stopped_ = false;
  bool drained_ = false;

  std::atomic<bool> drain_requested_{false};
  std::atomic<bool> draining_{false};  // workers read it: responses close their connection
  Clock::time_point drain_started_{};
  bool listener_closed_ = false;
};

Reactor::Loop::Loop(const ConnectionSettings& settings, std::size_t workers, BodyRulesFor body_rules,
                    Handler handler, Logger logger, ConnectionStats& stats)
    : settings_(settings),
      workers_(workers),
      body_rules_(std::move(body_rules)),
      handler_(std::move(handler)),
      logger_(std::move(logger)),
      stats_(stats) {
  epoll_ = epoll_create1(EPOLL_CLOEXEC);
  wake_fd_ = eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC);
  if (epoll_ < 0 || wake_fd_ < 0) throw Error(ErrorKind::Internal, "cannot create the event loop");
  epoll_event ev{};
  ev.events = EPOLLIN;
  ev.data.u64 = kWakeId;
  epoll_ctl(epoll_, EPOLL_CTL_ADD, wake_fd_, &ev);
}

Reactor::Loop::~Loop() {
  for (auto& [id, c] : connections_) close(c->fd);
  if (listener_ >= 0 && !listener_closed_) close(listener_);
  close(wake_fd_);
  close(epoll_);
}

int Reactor::Loop::bind() {
  const auto cannot = [&] {
    return Error(ErrorKind::Internal, "cannot listen on " + settings_.host + ":" + std::to_string(settings_.port) +
                                          " (address in use or not available)");
  };
  addrinfo hints{};
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_STREAM;
  hints.ai_flags = AI_PASSIVE | AI_NUMERICSERV;
  addrinfo* found = nullptr;
  const std::string port = std::to_string(settings_.port);
  if (getaddrinfo(settings_.host.c_str(), port.c_str(), &hints, &found) != 0) throw cannot();
  for (addrinfo* a = found; a != nullptr && listener_ < 0; a = a->ai_next) {
    const int fd = socket(a->ai_family, a->ai_socktype | SOCK_NONBLOCK | SOCK_CLOEXEC, a->ai_protocol);
    if (fd < 0) continue;
    // SO_REUSEADDR allows a restart while old connections sit in TIME_WAIT;
    // no SO_REUSEPORT, which would let a second server take half the connections.
    int yes = 1;
    setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
    if (::bind(fd, a->ai_addr, a->ai_addrlen) == 0 && listen(fd, kListenBacklog) == 0) {
      listener_ = fd;
    } else {
      close(fd);
    }
  }
  freeaddrinfo(found);
  if (listener_ < 0) throw cannot();
  sockaddr_storage bound{};
  socklen_t length = sizeof bound;
  getsockname(listener_, reinterpret_cast<sockaddr*>(&bound), &length);
  epoll_event ev{};
  ev.events = EPOLLIN;
  ev.data.u64 = kListenerId;
  epoll_ctl(epoll_, EPOLL_CTL_ADD, listener_, &ev);
  return ntohs(bound.ss_family == AF_INET6 ? reinterpret_cast<sockaddr_in6&>(bound).sin6_port
                                           : reinterpret_cast<sockaddr_in&>(bound).sin_port);
}

void Reactor::Loop::wake() {
  const std::uint64_t one = 1;
  [[maybe_unused]] const ssize_t n = write(wake_fd_, &one, sizeof one);
}

// The calling thread keeps time (deadlines, the paused listener, the
// drain) while the workers wait on the epoll set without a timeout.
bool Reactor::Loop::run() {
  for (std::size_t i = 0; i < std::max<std::size_t>(1, workers_); ++i) threads_.emplace_back([this] { follow(); });
  std::vector<Connection*> serving;
  while (true) {
    std::this_thread::sleep_for(kTimerTick);
    {
      std::lock_guard<std::mutex> lock(mutex_);
      const auto now = Clock::now();
      expire_timers(now);
      if (accept_paused_ && now >= accept_resumes_ && !listener_closed_) {
        accept_paused_ = false;
        epoll_event ev{};
        ev.events = EPOLLIN;
        ev.data.u64 = kListenerId;
        epoll_ctl(epoll_, EPOLL_CTL_ADD, listener_, &ev);
      }
      if (drain_requested_ && drain_step(now)) {
        drained_ = true;
        for (const auto& [id, c] : connections_) {
          if (c->state == State::AtWorker) drained_ = false;
        }
        stopped_ = true;
        wake();  // left unread: every waiting thread sees it and returns
        break;
      }
      serving.swap(ready_);
    }
    // Requests whose deadline passed: their refusals are quick.
    for (Connection* c : serving) serve(*c);
    serving.clear();
  }
  for (std::thread& t : threads_) {
    // Still serving past server.drain_timeout_s: the caller ends the process.
    if (drained_) {
      t.join();
    } else {
      t.detach();
    }
  }
  return drained_;
}

// A worker's life: wait for one event, handle it under the lock, serve the
// request it completed (if any) outside the lock.
void Reactor::Loop::follow() {
  std::vector<Connection*> serving;
  while (true) {
    epoll_event event{};
    const int n = epoll_wait(epoll_, &event, 1, -1);
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (stopped_) return;
      if (n == 1) {
        const std::uint64_t id = event.data.u64;
        if (id == kListenerId) {
          accept_all();
        } else if (id == kWakeId) {
          std::uint64_t count = 0;
          [[maybe_unused]] const ssize_t r = read(wake_fd_, &count, sizeof count);
        } else if (const auto found = connections_.find(id); found != connections_.end()) {
          on_event(*found->second);
        }
      }
      serving.swap(ready_);
    }
    for (Connection* c : serving) serve(*c);
    serving.clear();
  }
}

// Accepting

void Reactor::Loop::accept_all() {
  while (true) {
    sockaddr_storage addr{};
    socklen_t length = sizeof addr;
    const int fd = accept4(listener_, reinterpret_cast<sockaddr*>(&addr), &length, SOCK_NONBLOCK | SOCK_CLOEXEC);
    if (fd >= 0) {
      admit(fd, addr);
      continue;
    }
    if (errno == EINTR || errno == ECONNABORTED) continue;
    if (errno == EMFILE || errno == ENFILE || errno == ENOBUFS || errno == ENOMEM) {
      // Out of descriptors: the pending connections wait in the backlog.
      epoll_ctl(epoll_, EPOLL_CTL_DEL, listener_, nullptr);
      accept_paused_ = true;
      accept_resumes_ = Clock::now() + kAcceptPause;
    }
    return;
  }
}

void Reactor::Loop::admit(int fd, const sockaddr_storage& addr) {
  // A 100 Continue and the reply that follows are two writes; without
  // TCP_NODELAY Nagle could stall the second.
  int yes = 1;
  setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &yes, sizeof yes);
  const std::string address = peer_address(addr);
  const auto known = per_address_.find(address);
  const std::size_t from_address = known == per_address_.end() ? 0 : known->second;
  std::optional<Error> refusal;
  if (from_address >= settings_.max_connections_per_address) {
    stats_.refused(ConnectionStats::Refused::MaxConnectionsPerAddress);
    refusal = Error(ErrorKind::RateLimited,
                    "too many connections from " + address + " (server.max_connections_per_address: " +
                        std::to_string(settings_.max_connections_per_address) + ")",
                    {{"retry_after_s", 1}});
  } else if (counted_ >= settings_.max_connections) {
    if (!idle_.empty()) {
      stats_.closed(ConnectionStats::Closed::MaxConnections);
      close_connection(*connections_.at(idle_.front()));
    } else {
      stats_.refused(ConnectionStats::Refused::MaxConnections);
      refusal = Error(ErrorKind::Unavailable,
                      "the server holds its maximum of " + std::to_string(settings_.max_connections) +
                          " connections, none idle (server.max_connections)",
                      {{"retry_after_s", 1}});
    }
  }
  const std::uint64_t id = next_id_++;
  auto owned = std::make_unique<Connection>(fd, id, address, !refusal);
  Connection& c = *owned;
  connections_.emplace(id, std::move(owned));
  if (!refusal) {
    ++per_address_[address];
    ++counted_;
    stats_.open.fetch_add(1, std::memory_order_relaxed);
  }
  epoll_event ev{};
  ev.events = refusal ? kWriteEvents : kReadEvents;
  ev.data.u64 = id;
  epoll_ctl(epoll_, EPOLL_CTL_ADD, fd, &ev);
  if (refusal) return refuse_connection(c, *refusal);
  enter_idle(c, Clock::now());
}

// Answered on the loop: the handler only formats a refusal.
void Reactor::Loop::refuse_connection(Connection& c, const Error& error) {
  RequestHead none;
  httplib::Response res;
  handler_(none.request, res, std::make_exception_ptr(error));
  compose(c, none, res, After::Linger, false);
  if (logger_) logger_(none.request, res, std::chrono::duration<double>(0));
  c.state = State::Writing;
  set_timer(c, Clock::now() + std::chrono::seconds(settings_.write_timeout_s), ConnectionStats::Closed::WriteTimeout);
  // Armed for writing in admit(): the first event sends it.
}

// Events

void Reactor::Loop::on_event(Connection& c) {
  switch (c.state) {
    case State::Idle:
    case State::Reading: return read_available(c);
    case State::Writing: return write_available(c);
    case State::Lingering: return linger_available(c);
    case State::AtWorker:  // never armed while a thread serves it
    case State::Closing: return;
  }
}

// One read per event: re-arming reports what is left, and a request that is
// complete after the first read (the usual case) costs no read that finds nothing.
void Reactor::Loop::read_available(Connection& c) {
  const bool had_bytes = !c.in.pending().empty();
  const auto received = c.in.receive_now();
  if (received == ConnectionInput::Receive::Closed) return close_connection(c);
  if (received == ConnectionInput::Receive::Data) {
    if (c.state == State::Idle) {
      leave_idle(c);
      c.state = State::Reading;
    }
    if (!had_bytes && !c.request.head_read()) c.request.start(Clock::now());
    const bool complete = c.request.advance(c.in, settings_.intake, body_rules_) == PendingRequest::Progress::Complete;
    if (c.request.continue_due() && !send_continue(c)) return close_connection(c);
    if (complete) return dispatch(c);
  }
  if (c.state == State::Reading) set_request_timer(c);
  arm(c, kReadEvents);
}

void Reactor::Loop::write_available(Connection& c) {
  const State next = after_response(c);
  if (next == State::Writing) return arm(c, kWriteEvents);  // the deadline set when writing began stands
  if (next == State::AtWorker) return dispatch(c);
  settle(c, next, Clock::now());
}

void Reactor::Loop::linger_available(Connection& c) {
  while (c.dropped < kLingerBytes) {
    const auto received = c.in.receive_now();
    if (received == ConnectionInput::Receive::Closed) return close_connection(c);
    if (received == ConnectionInput::Receive::Empty) break;
    c.dropped += c.in.pending().size();
    c.in.consume(c.in.pending().size());
  }
  if (c.dropped >= kLingerBytes) return close_connection(c);
  set_timer(c, std::min(c.linger_end, Clock::now() + kLingerQuiet), ConnectionStats::Closed::WriteTimeout);
  arm(c, kReadEvents);
}

// The loop has the connection from now on, in `state`: its timer, its idle
// place, the socket armed for it.
void Reactor::Loop::settle(Connection& c, State state, Clock::time_point at) {
  c.state = state;
  switch (state) {
    case State::Idle:
      if (draining_) return start_linger(c);
      enter_idle(c, at);
      break;
    case State::Reading: set_request_timer(c); break;
    case State::Writing:
      set_timer(c, at + std::chrono::seconds(settings_.write_timeout_s), ConnectionStats::Closed::WriteTimeout);
      break;
    case State::Lingering: return start_linger(c);
    case State::Closing: return close_connection(c);
    case State::AtWorker: return;
  }
  arm(c, state == State::Writing ? kWriteEvents : kReadEvents);
}

void Reactor::Loop::dispatch(Connection& c) {
  clear_timer(c);
  c.state = State::AtWorker;
  ready_.push_back(&c);
}

void Reactor::Loop::start_linger(Connection& c) {
  leave_idle(c);
  release(c);  // on its way out: room for a new connection
  c.state = State::Lingering;
  shutdown(c.fd, SHUT_WR);
  c.dropped = 0;
  c.linger_end = Clock::now() + kLingerTotal;
  set_timer(c, Clock::now() + kLingerQuiet, ConnectionStats::Closed::WriteTimeout);
  arm(c, kReadEvents);
}

void Reactor::Loop::close_connection(Connection& c) {
  clear_timer(c);
  leave_idle(c);
  release(c);
  close(c.fd);  // also takes it out of the epoll set
  connections_.erase(c.id);
}

void Reactor::Loop::release(Connection& c) {
  if (!c.counted) return;
  c.counted = false;
  --counted_;
  stats_.open.fetch_sub(1, std::memory_order_relaxed);
  const auto found = per_address_.find(c.address);
  if (found != per_address_.end() && --found->second == 0) per_address_.erase(found);
}

// Timers and the idle list

void Reactor::Loop::set_timer(Connection& c, Clock::time_point when, ConnectionStats::Closed closes) {
  clear_timer(c);
  c.timer = timers_.emplace(when, c.id);
  c.has_timer = true;
  c.timer_closes = closes;
}

void Reactor::Loop::set_request_timer(Connection& c) {
  set_timer(c, c.request.deadline(settings_.intake),
            c.request.head_read() ? ConnectionStats::Closed::ReadTimeout : ConnectionStats::Closed::HeaderTimeout);
}

void Reactor::Loop::clear_timer(Connection& c) {
  if (!c.has_timer) return;
  timers_.erase(c.timer);
  c.has_timer = false;
}

// Kept in idle-since order: a worker hands its connection back after the
// client may have seen the response and connected again.
void Reactor::Loop::enter_idle(Connection& c, Clock::time_point since) {
  c.state = State::Idle;
  c.idle_since = since;
  auto at = idle_.end();
  while (at != idle_.begin() && connections_.at(*std::prev(at))->idle_since > since) --at;
  c.idle_at = idle_.insert(at, c.id);
  c.in_idle_list = true;
  set_timer(c, since + std::chrono::seconds(settings_.keep_alive_timeout_s), ConnectionStats::Closed::KeepAliveTimeout);
}

void Reactor::Loop::leave_idle(Connection& c) {
  if (!c.in_idle_list) return;
  idle_.erase(c.idle_at);
  c.in_idle_list = false;
}

void Reactor::Loop::expire_timers(Clock::time_point now) {
  while (!timers_.empty() && timers_.begin()->first <= now) {
    Connection& c = *connections_.at(timers_.begin()->second);
    clear_timer(c);
    switch (c.state) {
      case State::Reading:
        // Too slow: answered with the refusal naming the deadline.
        stats_.closed(c.timer_closes);
        c.request.refuse_late(settings_.intake);
        dispatch(c);
        break;
      case State::Lingering:
        if (now < c.linger_end) {
          set_timer(c, c.linger_end, ConnectionStats::Closed::WriteTimeout);
        } else {
          close_connection(c);
        }
        break;
      default:  // idle for keep_alive_timeout_s, or a response not read within write_timeout_s
        if (c.counted) stats_.closed(c.timer_closes);  // not a refused connection's
        close_connection(c);
        break;
    }
  }
}

// Workers

void Reactor::Loop::handback(Connection& c, State state, Clock::time_point at) {
  std::lock_guard<std::mutex> lock(mutex_);
  settle(c, state, at);
}

void Reactor::Loop::serve(Connection& c) {
  while (true) {
    try {
      c.request.read_rest(c.in, settings_.intake);
    } catch (const ConnectionLost&) {
      return handback(c, State::Closing, Clock::now());
    }
    // The request is this worker's from here: the connection may go back to
    // the loop before the access log line is written.
    RequestHead head = std::move(c.request.head());
    const std::exception_ptr refusal = c.request.refusal();
    const Clock::time_point started = c.request.started();
    httplib::Response res;
    handler_(head.request, res, refusal);
    ++c.served;
    const bool keep_open =
        !refusal && head.keep_alive && c.served < static_cast<std::size_t>(settings_.keep_alive_max_count) && !draining_;
    compose(c, head, res, refusal ? After::Linger : keep_open ? After::KeepAlive : After::Close, keep_open);
    if (c.after != After::KeepAlive) {
      // Its last response: a client that reads it and connects again must
      // find the connection out of the caps already.
      std::lock_guard<std::mutex> lock(mutex_);
      release(c);
    }
    const Clock::time_point sending = Clock::now();
    const State next = after_response(c);
    if (next != State::AtWorker) handback(c, next, sending);
    if (logger_) logger_(head.request, res, Clock::now() - started);
    if (next != State::AtWorker) return;
  }
}

// Either side

// Sends what the socket takes of the response and says who has the
// connection next: AtWorker when a pipelined request is complete already.
Reactor::Loop::State Reactor::Loop::after_response(Connection& c) {
  if (!send_available(c)) return State::Closing;
  if (c.out_sent < c.out_head.size() + c.out_body.size()) return State::Writing;
  switch (c.after) {
    case After::Close:
      // Bytes still coming would turn the close into a reset that can
      // destroy the response before the client reads it.
      return c.in.receive_now() == ConnectionInput::Receive::Data ? State::Lingering : State::Closing;
    case After::Linger: return State::Lingering;
    case After::KeepAlive: break;
  }
  switch (begin_next_request(c)) {
    case Next::Dispatch: return State::AtWorker;
    case Next::Read: return State::Reading;
    case Next::Idle: break;
  }
  return State::Idle;
}

Reactor::Loop::Next Reactor::Loop::begin_next_request(Connection& c) {
  c.request = PendingRequest();
  c.out_head.clear();
  c.out_body.clear();
  if (c.in.pending().empty()) return Next::Idle;
  c.request.start(Clock::now());
  const bool complete = c.request.advance(c.in, settings_.intake, body_rules_) == PendingRequest::Progress::Complete;
  // A 100 Continue the socket does not take means the peer is gone, which
  // the next read tells.
  if (c.request.continue_due() && !send_continue(c)) return Next::Read;
  return complete ? Next::Dispatch : Next::Read;
}

void Reactor::Loop::compose(Connection& c, const RequestHead& head, httplib::Response& res, After after,
                            bool keep_open) {
  c.out_head = response_head(head, res, keep_open);
  c.out_body = head.request.method == "HEAD" ? std::string() : std::move(res.body);
  c.out_sent = 0;
  c.after = after;
}

bool Reactor::Loop::send_available(Connection& c) {
  const std::size_t total = c.out_head.size() + c.out_body.size();
  while (c.out_sent < total) {
    iovec parts[2];
    int count = 0;
    if (c.out_sent < c.out_head.size()) {
      parts[count++] = {c.out_head.data() + c.out_sent, c.out_head.size() - c.out_sent};
      if (!c.out_body.empty()) parts[count++] = {c.out_body.data(), c.out_body.size()};
    } else {
      const std::size_t at = c.out_sent - c.out_head.size();
      parts[count++] = {c.out_body.data() + at, c.out_body.size() - at};
    }
    msghdr message{};
    message.msg_iov = parts;
    message.msg_iovlen = static_cast<std::size_t>(count);
    const ssize_t n = sendmsg(c.fd, &message, MSG_NOSIGNAL | MSG_DONTWAIT);
    if (n < 0) {
      if (errno == EINTR) continue;
      return errno == EAGAIN || errno == EWOULDBLOCK;
    }
    c.out_sent += static_cast<std::size_t>(n);
  }
  return true;
}

bool Reactor::Loop::send_continue(Connection& c) {
  static const char kContinue[] = "HTTP/1.1 100 Continue\r\n\r\n";
  return send(c.fd, kContinue, sizeof kContinue - 1, MSG_NOSIGNAL | MSG_DONTWAIT) ==
         static_cast<ssize_t>(sizeof kContinue - 1);
}

void Reactor::Loop::arm(Connection& c, std::uint32_t events) {
  epoll_event ev{};
  ev.events = events;
  ev.data.u64 = c.id;
  epoll_ctl(epoll_, EPOLL_CTL_MOD, c.fd, &ev);
}

// Draining

void Reactor::Loop::close_idle(bool fresh_too) {
  std::vector<std::uint64_t> closing;
  for (const std::uint64_t id : idle_) {
    if (fresh_too || connections_.at(id)->served > 0) closing.push_back(id);
  }
  for (const std::uint64_t id : closing) start_linger(*connections_.at(id));
}

// One step of the drain; true when it is over.
bool Reactor::Loop::drain_step(Clock::time_point now) {
  if (!draining_) {
    draining_ = true;
    drain_started_ = now;
    close_idle(false);  // a new connection's first request may be on its way
  }
  if (now < drain_started_ + std::chrono::seconds(settings_.drain_grace_s)) return false;
  if (!listener_closed_) {
    if (!accept_paused_) epoll_ctl(epoll_, EPOLL_CTL_DEL, listener_, nullptr);
    close(listener_);
    listener_closed_ = true;
  }
  close_idle(true);
  return connections_.empty() || now >= drain_started_ + std::chrono::seconds(settings_.drain_timeout_s);
}

Reactor::Reactor(const ConnectionSettings& settings, std::size_t workers, BodyRulesFor body_rules, Handler handler,
                 Logger logger, ConnectionStats& stats)
    : loop_(std::make_unique<Loop>(settings, workers, std::move(body_rules), std::move(handler), std::move(logger),
                                   stats)) {}

Reactor::~Reactor() = default;

int Reactor::bind() { return loop_->bind(); }

bool Reactor::run() { return loop_->run(); }

void Reactor::drain() { loop_->request_drain(); }

}  // namespace graft::server
