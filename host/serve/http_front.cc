#include "host/serve/http_front.h"

#include <fcntl.h>
#include <netdb.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <condition_variable>
#include <cstring>
#include <deque>
#include <list>
#include <mutex>
#include <thread>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

namespace vrc::host::http {

namespace {

using Clock = std::chrono::steady_clock;

int MsLeft(Clock::time_point deadline) {
  const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
      deadline - Clock::now()).count();
  return left < 0 ? 0 : static_cast<int>(std::min<long long>(left, 1 << 30));
}

void Address(int fd, bool peer, std::string& ip, int& port) {
  sockaddr_storage a{};
  socklen_t len = sizeof a;
  const int rc = peer ? getpeername(fd, reinterpret_cast<sockaddr*>(&a), &len)
                      : getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len);
  char host[NI_MAXHOST] = "", serv[NI_MAXSERV] = "0";
  if (rc == 0) {
    getnameinfo(reinterpret_cast<sockaddr*>(&a), len, host, sizeof host, serv,
                sizeof serv, NI_NUMERICHOST | NI_NUMERICSERV);
  }
  ip = host;
  port = std::atoi(serv);
}

// A complete request in memory in, the answer out to the socket within one
// deadline.
class BufferStream : public httplib::Stream {
 public:
  BufferStream(int fd, const std::string& in, Clock::time_point deadline)
      : fd_(fd), in_(in), deadline_(deadline) {}
  bool is_readable() const override { return pos_ < in_.size(); }
  bool is_writable() const override { return Clock::now() < deadline_; }
  ssize_t read(char* p, size_t n) override {
    const size_t take = std::min(n, in_.size() - pos_);
    std::memcpy(p, in_.data() + pos_, take);
    pos_ += take;
    return static_cast<ssize_t>(take);
  }
  ssize_t write(const char* p, size_t n) override {
    size_t done = 0;
    while (done < n) {
      pollfd pfd{fd_, POLLOUT, 0};
      const int left = MsLeft(deadline_);
      if (left == 0 || ::poll(&pfd, 1, left) <= 0) return -1;
      const ssize_t k = ::send(fd_, p + done, n - done, MSG_NOSIGNAL);
      if (k < 0 && (errno == EAGAIN || errno == EINTR)) continue;
      if (k <= 0) return -1;
      done += static_cast<size_t>(k);
    }
    return static_cast<ssize_t>(n);
  }
  void get_remote_ip_and_port(std::string& ip, int& port) const override {
    Address(fd_, true, ip, port);
  }
  void get_local_ip_and_port(std::string& ip, int& port) const override {
    Address(fd_, false, ip, port);
  }
  socket_t socket() const override { return fd_; }

 private:
  int fd_;
  const std::string& in_;
  size_t pos_ = 0;
  Clock::time_point deadline_;
};

const char* Reason(int status) {
  switch (status) {
    case 303: return "See Other";
    case 400: return "Bad Request";
    case 403: return "Forbidden";
    case 405: return "Method Not Allowed";
    case 408: return "Request Timeout";
    case 413: return "Payload Too Large";
    case 431: return "Request Header Fields Too Large";
    case 501: return "Not Implemented";
    case 503: return "Service Unavailable";
    case 505: return "HTTP Version Not Supported";
    default: return "Error";
  }
}

// A short answer of the front itself; best effort (the socket buffer holds it).
void SendShort(int fd, int status, const std::string& message,
               const std::string& extra_headers = "") {
  const std::string body =
      message.empty() ? "" : nlohmann::json({{"error", message}}).dump() + "\n";
  std::string r = "HTTP/1.1 " + std::to_string(status) + " " + Reason(status) +
                  "\r\nContent-Length: " + std::to_string(body.size()) +
                  "\r\nCache-Control: no-store\r\nConnection: close\r\n" + extra_headers;
  if (!body.empty()) r += "Content-Type: application/json\r\n";
  r += "\r\n" + body;
  (void)!::send(fd, r.data(), r.size(), MSG_NOSIGNAL | MSG_DONTWAIT);
}

}  // namespace

// The state of ServeFront(): the connections being read, the queue of
// complete requests, the workers.
struct FrontServer::Loop {
  struct Conn {
    int fd;
    RequestReader reader;
    Clock::time_point deadline;
    bool draining = false;  // answered; reading what is left before closing
  };

  FrontServer& self;
  FrontOptions opt;
  std::list<Conn> conns;
  std::mutex mu;
  std::condition_variable cv;
  std::deque<std::pair<int, std::string>> queue;
  int busy = 0;  // queued or being handled (under mu)
  bool quit = false;
  std::vector<std::thread> workers;

  Loop(FrontServer& s, FrontOptions o) : self(s), opt(std::move(o)) {}

  int Held() {
    std::lock_guard<std::mutex> l(mu);
    return static_cast<int>(conns.size()) + busy;
  }

  void Work() {
    for (;;) {
      std::pair<int, std::string> job;
      {
        std::unique_lock<std::mutex> l(mu);
        cv.wait(l, [&] { return quit || !queue.empty(); });
        if (queue.empty()) return;
        job = std::move(queue.front());
        queue.pop_front();
      }
      self.Handle(job.first, job.second, opt.response_deadline_ms);
      std::lock_guard<std::mutex> l(mu);
      --busy;
    }
  }

  void Accept() {
    for (int i = 0; i < 64; ++i) {
      const int fd = ::accept4(self.listen_fd_, nullptr, nullptr,
                               SOCK_NONBLOCK | SOCK_CLOEXEC);
      if (fd < 0) return;
      if (Held() >= opt.max_connections) {
        SendShort(fd, 503, "too many connections; try again");
        ::close(fd);
        continue;
      }
      std::lock_guard<std::mutex> l(mu);
      conns.push_back({fd, RequestReader(opt.limits),
                       Clock::now() + std::chrono::milliseconds(opt.request_deadline_ms)});
    }
  }

  // Answers a connection from the front and keeps reading (and dropping) what
  // the client still sends for a moment, so that the answer is not lost to a
  // reset.
  static void Refuse(Conn& c, int status, const std::string& message,
                     const std::string& extra = "") {
    SendShort(c.fd, status, message, extra);
    ::shutdown(c.fd, SHUT_WR);
    c.draining = true;
    c.deadline = Clock::now() + std::chrono::milliseconds(1000);
  }

  // Reads what is there; returns false when the connection is done with.
  bool Read(Conn& c) {
    char buf[16384];
    for (;;) {
      const ssize_t n = ::recv(c.fd, buf, sizeof buf, 0);
      if (n < 0 && errno == EINTR) continue;
      if (n < 0 && errno == EAGAIN) return true;
      if (n <= 0) return false;
      if (c.draining) continue;
      const RequestReader::State s = c.reader.Feed(buf, static_cast<size_t>(n));
      if (c.reader.TakeContinue()) {
        static const char kContinue[] = "HTTP/1.1 100 Continue\r\n\r\n";
        (void)!::send(c.fd, kContinue, sizeof kContinue - 1, MSG_NOSIGNAL | MSG_DONTWAIT);
      }
      if (s == RequestReader::State::kError) {
        Refuse(c, c.reader.error_status(), c.reader.error());
      } else if (s == RequestReader::State::kDone) {
        return Dispatch(c);
      }
    }
  }

  // A complete request: checked here, handled by a worker.
  bool Dispatch(Conn& c) {
    const Request& req = c.reader.request();
    const Verdict v = Check(req, opt.access);
    if (v.status == 303) {
      Refuse(c, 303, "", "Location: " + v.location + "\r\nSet-Cookie: " + v.set_cookie +
                             "\r\n");
      return true;
    }
    if (v.status != 0) {
      const std::string path = req.target.substr(0, req.target.find('?'));
      const std::string allow = RouteMethod(path);
      Refuse(c, v.status, v.message,
             v.status == 405 ? "Allow: " + (allow.empty() ? std::string("GET, HEAD, POST")
                                                          : allow) + "\r\n"
                             : "");
      return true;
    }
    std::lock_guard<std::mutex> l(mu);
    queue.emplace_back(c.fd, req.Normalized());
    ++busy;
    c.fd = -1;  // the worker closes it
    cv.notify_one();
    return false;
  }

  void Run() {
    for (int i = 0; i < std::max(1, opt.workers); ++i) {
      workers.emplace_back([this] { Work(); });
    }
    std::vector<pollfd> fds;
    while (!self.stop_) {
      fds.clear();
      fds.push_back({self.wake_[0], POLLIN, 0});
      fds.push_back({self.listen_fd_, POLLIN, 0});
      int timeout = 1000;
      for (const Conn& c : conns) {
        fds.push_back({c.fd, POLLIN, 0});
        timeout = std::min(timeout, MsLeft(c.deadline));
      }
      if (::poll(fds.data(), fds.size(), timeout) < 0 && errno != EINTR) break;
      size_t k = 2;
      const auto now = Clock::now();
      for (auto it = conns.begin(); it != conns.end(); ++k) {
        bool keep = true;
        if (fds[k].revents != 0) keep = Read(*it);
        if (keep && it->fd >= 0 && now >= it->deadline) {
          if (!it->draining) {
            SendShort(it->fd, 408, "the request was not complete within " +
                                       std::to_string(opt.request_deadline_ms) + " ms");
          }
          keep = false;
        }
        if (!keep) {
          if (it->fd >= 0) ::close(it->fd);
          std::lock_guard<std::mutex> l(mu);
          it = conns.erase(it);
        } else {
          ++it;
        }
      }
      if (fds[1].revents & POLLIN) Accept();
    }
    Shut();
  }

  void Shut() {
    for (Conn& c : conns) ::close(c.fd);
    conns.clear();
    {
      std::lock_guard<std::mutex> l(mu);
      quit = true;
      for (auto& q : queue) ::close(q.first);
      busy -= static_cast<int>(queue.size());
      queue.clear();
    }
    cv.notify_all();
    for (std::thread& t : workers) t.join();
  }
};

FrontServer::~FrontServer() {
  if (listen_fd_ >= 0) ::close(listen_fd_);
  for (int fd : wake_) {
    if (fd >= 0) ::close(fd);
  }
}

int FrontServer::BindFront(const std::string& host, int port, std::string* error) {
  addrinfo hints{};
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_STREAM;
  hints.ai_flags = AI_PASSIVE | AI_NUMERICSERV;
  addrinfo* res = nullptr;
  const std::string service = std::to_string(port);
  if (const int rc = getaddrinfo(host.c_str(), service.c_str(), &hints, &res); rc != 0) {
    *error = gai_strerror(rc);
    return -1;
  }
  int fd = -1;
  for (addrinfo* a = res; a != nullptr && fd < 0; a = a->ai_next) {
    fd = ::socket(a->ai_family, a->ai_socktype | SOCK_NONBLOCK | SOCK_CLOEXEC,
                  a->ai_protocol);
    if (fd < 0) continue;
    const int yes = 1;
    ::setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
    if (::bind(fd, a->ai_addr, a->ai_addrlen) != 0 || ::listen(fd, 128) != 0) {
      *error = std::strerror(errno);
      ::close(fd);
      fd = -1;
    }
  }
  freeaddrinfo(res);
  if (fd < 0) return -1;
  if (::pipe2(wake_, O_NONBLOCK | O_CLOEXEC) != 0) {
    *error = std::strerror(errno);
    ::close(fd);
    return -1;
  }
  std::string ip;
  Address(fd, false, ip, bound_port_);
  listen_fd_ = fd;
  return bound_port_;
}

void FrontServer::ServeFront(FrontOptions options) {
  if (listen_fd_ < 0) return;
  options.access.port = bound_port_;
  Loop loop(*this, std::move(options));
  loop.Run();
}

void FrontServer::StopFront() {
  stop_ = true;
  if (wake_[1] >= 0) (void)!::write(wake_[1], "x", 1);
}

void FrontServer::Handle(int fd, const std::string& normalized, int deadline_ms) {
  BufferStream strm(fd, normalized,
                    Clock::now() + std::chrono::milliseconds(deadline_ms));
  bool closed = true;
  process_request(strm, true, closed, nullptr);
  ::shutdown(fd, SHUT_WR);
  ::close(fd);
}

}  // namespace vrc::host::http
