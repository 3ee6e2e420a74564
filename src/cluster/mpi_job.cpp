// One rank of an MPI job: the MPI plugin loaded with dlopen when a launcher started the process, and a TCP
// lifeline from every rank to rank 0.
//
// Why a lifeline beside MPI: MPI cannot tell a rank that another died. Open MPI 4.1 (Debian 12) has no
// fault-tolerant MPI (ULFM came with 5.0); mpirun kills the survivors about a second after a rank dies (SIGTERM,
// then SIGKILL within milliseconds), and srun without --kill-on-bad-exit leaves them waiting for ever. The
// kernel closes a dead process's sockets at once, whatever killed it, so rank 0 learns of a death in
// microseconds, names the rank and its runs, and ends the job itself. The lifeline also rings: a byte goes
// down it before every MPI message, so that a waiting rank sleeps in poll() instead of spinning in MPI (a
// blocking MPI receive busy-waits a core that the runs need) and still wakes at once.
#include <arpa/inet.h>
#include <dlfcn.h>
#include <fcntl.h>
#include <ifaddrs.h>
#include <net/if.h>
#include <netdb.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/eventfd.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <map>
#include <sstream>
#include <thread>

#include <fmt/format.h>

#include "cluster/mpi_plugin_abi.hpp"
#include "cluster/rank_link.hpp"
#include "stigmergy/error.hpp"

namespace stigmergy {

namespace {

using Clock = std::chrono::steady_clock;

constexpr int kTagLifeline = 100;  // 0 -> r: where rank 0 listens
constexpr int kTagJoined = 101;    // r -> 0: "ok", or why it could not connect
constexpr int kJoinTimeoutS = 120;
constexpr int kConnectTimeoutMs = 3000;
// While a rung bell's message has not yet shown in MPI, look again this soon.
constexpr double kPendingPollS = 0.0002;
// How long messages rung for before a rank's lifeline closed may take to arrive before it counts as lost.
constexpr int kClosedGraceS = 2;

std::string host_name() {
  char name[256] = {0};
  if (::gethostname(name, sizeof name - 1) != 0) return "?";
  return name;
}

std::string plugin_path() {
  if (const char* path = std::getenv("STIGMERGY_MPI_PLUGIN"); path && *path) return path;
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ((ec ? std::filesystem::path(".") : exe.parent_path()) / "stigmergy_mpi.so").string();
}

const StigmergyMpiPlugin* load_plugin(const MpiLaunch& launch) {
  const std::string path = plugin_path();
  // RTLD_GLOBAL: Open MPI loads components of its own that need libmpi's symbols (as mpi4py does it).
  void* handle = ::dlopen(path.c_str(), RTLD_NOW | RTLD_GLOBAL);
  const char* why = handle ? nullptr : ::dlerror();
  using Entry = const StigmergyMpiPlugin* (*)();
  const auto entry = handle ? reinterpret_cast<Entry>(::dlsym(handle, kStigmergyMpiEntry)) : nullptr;
  const StigmergyMpiPlugin* plugin = entry ? entry() : nullptr;
  if (!plugin || plugin->abi_version != kStigmergyMpiAbi)
    throw InputError(Problem{
        launch.variable, "", "",
        fmt::format("this process was started by an MPI launcher, but the MPI plugin {} {}: build stigmergy with "
                    "libopenmpi-dev installed (make deps), or start it without mpirun or srun",
                    path,
                    why ? fmt::format("cannot be loaded ({})", why)
                        : plugin ? "is of another version of stigmergy" : "has no entry point")});
  return plugin;
}

void set_nonblocking(int fd) { ::fcntl(fd, F_SETFL, ::fcntl(fd, F_GETFL) | O_NONBLOCK); }

void set_nodelay(int fd) {
  // Each bell is one byte: Nagle's algorithm would hold the second until the first is acknowledged.
  const int one = 1;
  ::setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
}

// Every address rank 0 may be reached at: each interface's, loopback last.
std::vector<std::string> local_addresses() {
  std::vector<std::string> outside, loopback;
  ifaddrs* list = nullptr;
  if (::getifaddrs(&list) != 0) return {"127.0.0.1"};
  for (const ifaddrs* a = list; a; a = a->ifa_next) {
    if (!a->ifa_addr || !(a->ifa_flags & IFF_UP)) continue;
    char text[INET6_ADDRSTRLEN] = {0};
    if (a->ifa_addr->sa_family == AF_INET) {
      ::inet_ntop(AF_INET, &reinterpret_cast<const sockaddr_in*>(a->ifa_addr)->sin_addr, text, sizeof text);
    } else if (a->ifa_addr->sa_family == AF_INET6) {
      const auto* in6 = reinterpret_cast<const sockaddr_in6*>(a->ifa_addr);
      if (IN6_IS_ADDR_LINKLOCAL(&in6->sin6_addr)) continue;  // needs a scope, and is rarely the cluster's network
      ::inet_ntop(AF_INET6, &in6->sin6_addr, text, sizeof text);
    } else {
      continue;
    }
    ((a->ifa_flags & IFF_LOOPBACK) ? loopback : outside).push_back(text);
  }
  ::freeifaddrs(list);
  outside.insert(outside.end(), loopback.begin(), loopback.end());
  if (outside.empty()) outside.push_back("127.0.0.1");
  return outside;
}

// A TCP connection to address:port within the timeout, or -1 with the reason.
int connect_to(const std::string& address, int port, std::string& why) {
  addrinfo hints{};
  hints.ai_socktype = SOCK_STREAM;
  hints.ai_flags = AI_NUMERICHOST | AI_NUMERICSERV;
  addrinfo* found = nullptr;
  if (const int code = ::getaddrinfo(address.c_str(), std::to_string(port).c_str(), &hints, &found); code != 0) {
    why = ::gai_strerror(code);
    return -1;
  }
  const int fd = ::socket(found->ai_family, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (fd < 0) {
    why = std::strerror(errno);
    ::freeaddrinfo(found);
    return -1;
  }
  set_nonblocking(fd);
  int code = ::connect(fd, found->ai_addr, found->ai_addrlen);
  ::freeaddrinfo(found);
  if (code != 0 && errno == EINPROGRESS) {
    pollfd p{fd, POLLOUT, 0};
    code = ::poll(&p, 1, kConnectTimeoutMs);
    if (code == 1) {
      int error = 0;
      socklen_t length = sizeof error;
      ::getsockopt(fd, SOL_SOCKET, SO_ERROR, &error, &length);
      errno = error;
      code = error == 0 ? 0 : -1;
    } else {
      errno = code == 0 ? ETIMEDOUT : errno;
      code = -1;
    }
  }
  if (code != 0) {
    why = std::strerror(errno);
    ::close(fd);
    return -1;
  }
  set_nodelay(fd);
  return fd;
}

// Writes all of `text` to a blocking-or-not socket (a few bytes, at the start).
bool write_all(int fd, const std::string& text) {
  std::size_t done = 0;
  const Clock::time_point deadline = Clock::now() + std::chrono::seconds(10);
  while (done < text.size()) {
    const ssize_t n = ::send(fd, text.data() + done, text.size() - done, MSG_NOSIGNAL);
    if (n > 0) {
      done += static_cast<std::size_t>(n);
    } else if (n < 0 && (errno == EAGAIN || errno == EINTR) && Clock::now() < deadline) {
      pollfd p{fd, POLLOUT, 0};
      ::poll(&p, 1, 100);
    } else {
      return false;
    }
  }
  return true;
}

struct Peer {
  int fd = -1;
  long pid = 0;
  std::string host;
  int pending = 0;        // bells rung whose message has not been received yet
  bool closed = false;    // its lifeline's other end closed, messages still pending (its last, say goodbye)
  Clock::time_point closed_at;
  bool lost = false;      // its lifeline broke
  bool reported = false;  // wait() has returned it
  std::string intro;      // rank 0, while joining: the peer's first line
};

class MpiLink final : public RankLink {
 public:
  MpiLink(const StigmergyMpiPlugin* plugin, int rank, int size)
      : mpi_(plugin), rank_(rank), size_(size), peers_(static_cast<std::size_t>(size)) {
    wake_fd_ = ::eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC);
    peers_[rank].pid = ::getpid();
    peers_[rank].host = host_name();
  }
  ~MpiLink() override {
    // MPI_Finalize before the lifelines close, so that rank 0 has its goodbye messages before it sees a
    // lifeline close. After a failed start the others may never reach MPI_Finalize, which waits for all: end
    // without it (the launcher then ends the job). The plugin stays loaded: unloading an MPI library is not safe.
    if (joined_) mpi_->finalize();
    for (Peer& p : peers_)
      if (p.fd >= 0) ::close(p.fd);
    if (wake_fd_ >= 0) ::close(wake_fd_);
  }

  void join() {
    if (size_ > 1 && rank_ == 0) join_as_rank0();
    if (size_ > 1 && rank_ != 0) join_as_worker();
    joined_ = true;
  }

  int rank() const override { return rank_; }
  int size() const override { return size_; }
  std::string describe(int r) const override {
    const Peer& p = peers_.at(r);
    return p.pid ? fmt::format("rank {} (pid {} on {})", r, p.pid, p.host) : fmt::format("rank {}", r);
  }
  [[noreturn]] void abort(int status) override {
    mpi_->abort(status);
    std::_Exit(status);  // should MPI_Abort ever return
  }

  void send(int to, int tag, const std::string& body) override {
    Peer& p = peers_.at(to);
    if (p.lost) return;  // wait() reports it
    // The bell first: the receiver wakes and looks into MPI while the message travels (a large one is sent only
    // once the receiver is in MPI to take it).
    if (p.fd >= 0 && ::send(p.fd, "m", 1, MSG_NOSIGNAL) != 1 && errno != EAGAIN) p.lost = true;
    const int code = mpi_->send(to, tag, body.data(), body.size());
    if (code != 0) p.lost = true;
  }

  std::optional<RankMessage> receive() override {
    int from = 0, tag = 0;
    std::size_t size = 0;
    const int found = mpi_->probe(&from, &tag, &size);
    if (found < 0) throw std::runtime_error(fmt::format("MPI_Iprobe failed: {}", error_text(-found)));
    if (found == 0) return std::nullopt;
    RankMessage m;
    m.from = from;
    m.tag = tag;
    m.body.resize(size);
    if (const int code = mpi_->receive(from, tag, m.body.data(), size); code != 0)
      throw std::runtime_error(fmt::format("MPI_Recv from rank {} failed: {}", from, error_text(code)));
    Peer& p = peers_.at(from);
    if (p.pending > 0) --p.pending;
    return m;
  }

  std::vector<int> wait(double timeout_s) override {
    std::vector<pollfd> fds;
    std::vector<int> ranks;
    bool pending = false;
    for (int r = 0; r < size_; ++r) {
      Peer& p = peers_[r];
      pending = pending || (p.pending > 0 && !p.lost);
      if (p.fd < 0 || p.lost || p.closed) continue;
      fds.push_back({p.fd, POLLIN, 0});
      ranks.push_back(r);
    }
    fds.push_back({wake_fd_, POLLIN, 0});
    if (pending) timeout_s = std::min(timeout_s, kPendingPollS);
    const int ms = static_cast<int>(std::ceil(std::max(0.0, timeout_s) * 1000.0));
    if (timeout_s > 0 && ms <= 1 && pending) {
      // Under a millisecond: poll's granularity; a short sleep and a look without waiting.
      std::this_thread::sleep_for(std::chrono::duration<double>(timeout_s));
      ::poll(fds.data(), fds.size(), 0);
    } else {
      ::poll(fds.data(), fds.size(), ms);  // EINTR (a signal): the caller looks at its stop flag
    }
    for (std::size_t k = 0; k + 1 < fds.size(); ++k) {
      if (!fds[k].revents) continue;
      Peer& p = peers_[ranks[k]];
      char bells[4096];
      const ssize_t n = ::recv(p.fd, bells, sizeof bells, MSG_DONTWAIT);
      if (n > 0) {
        p.pending += static_cast<int>(n);
      } else if (n == 0 || (errno != EAGAIN && errno != EINTR)) {
        // The other end closed: its process ended, however it ended. Messages it sent before (its goodbye)
        // may still be on their way through MPI: lost once they are in, or after a grace.
        p.closed = true;
        p.closed_at = Clock::now();
      }
    }
    for (Peer& p : peers_)
      if (p.closed && !p.lost && (p.pending <= 0 || Clock::now() - p.closed_at > std::chrono::seconds(kClosedGraceS)))
        p.lost = true;
    if (fds.back().revents) {
      std::uint64_t count = 0;
      [[maybe_unused]] const ssize_t n = ::read(wake_fd_, &count, sizeof count);
    }
    std::vector<int> lost;
    for (int r = 0; r < size_; ++r)
      if (peers_[r].lost && !peers_[r].reported) {
        peers_[r].reported = true;
        lost.push_back(r);
      }
    return lost;
  }

  void wake() override {
    const std::uint64_t one = 1;
    [[maybe_unused]] const ssize_t n = ::write(wake_fd_, &one, sizeof one);
  }

 private:
  std::string error_text(int code) const {
    char text[512] = {0};
    mpi_->error_text(code, text, sizeof text);
    return text;
  }

  [[noreturn]] void join_failed(const std::string& why) {
    throw RankLost(fmt::format("the MPI job could not start: {}", why));
  }

  void join_as_rank0() {
    // Dual-stack where the system has IPv6, else IPv4.
    int fd = ::socket(AF_INET6, SOCK_STREAM | SOCK_CLOEXEC, 0);
    if (fd >= 0) {
      const int zero = 0;
      ::setsockopt(fd, IPPROTO_IPV6, IPV6_V6ONLY, &zero, sizeof zero);
      sockaddr_in6 a{};
      a.sin6_family = AF_INET6;
      a.sin6_addr = in6addr_any;
      if (::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
        ::close(fd);
        fd = -1;
      }
    }
    if (fd < 0) {
      fd = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
      sockaddr_in a{};
      a.sin_family = AF_INET;
      a.sin_addr.s_addr = htonl(INADDR_ANY);
      if (fd < 0 || ::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0)
        join_failed(fmt::format("rank 0 cannot open a TCP port for the ranks' lifelines: {}", std::strerror(errno)));
    }
    if (::listen(fd, 128) != 0) join_failed(fmt::format("rank 0 cannot listen on its TCP port: {}", std::strerror(errno)));
    set_nonblocking(fd);
    sockaddr_storage bound{};
    socklen_t length = sizeof bound;
    ::getsockname(fd, reinterpret_cast<sockaddr*>(&bound), &length);
    const int port = ntohs(bound.ss_family == AF_INET6 ? reinterpret_cast<sockaddr_in6*>(&bound)->sin6_port
                                                       : reinterpret_cast<sockaddr_in*>(&bound)->sin_port);
    const std::vector<std::string> addresses = local_addresses();
    const std::string where = fmt::format("{}\n{}\n{}\n", peers_[0].host, port, fmt::join(addresses, " "));
    for (int r = 1; r < size_; ++r)
      if (const int code = mpi_->send(r, kTagLifeline, where.data(), where.size()); code != 0)
        join_failed(fmt::format("rank 0 cannot send to rank {}: {}", r, error_text(code)));

    // Until every rank has said whether it connected and every connection has said which rank it is.
    std::vector<std::string> answers(size_);
    std::vector<int> unnamed;  // accepted, first line not read yet
    const Clock::time_point deadline = Clock::now() + std::chrono::seconds(kJoinTimeoutS);
    auto complete = [&] {
      for (int r = 1; r < size_; ++r)
        if (answers[r].empty() || (answers[r] == "ok" && peers_[r].fd < 0)) return false;
      return true;
    };
    while (!complete()) {
      if (Clock::now() > deadline) {
        std::vector<std::string> missing;
        for (int r = 1; r < size_; ++r)
          if (answers[r].empty() || (answers[r] == "ok" && peers_[r].fd < 0)) missing.push_back(std::to_string(r));
        ::close(fd);
        join_failed(fmt::format("ranks {} did not connect to rank 0 (on {}, TCP port {}) within {} s",
                                fmt::join(missing, ", "), peers_[0].host, port, kJoinTimeoutS));
      }
      int from = 0, tag = 0;
      std::size_t size = 0;
      while (mpi_->probe(&from, &tag, &size) == 1) {
        std::string body(size, '\0');
        mpi_->receive(from, tag, body.data(), size);
        if (tag == kTagJoined && from > 0 && from < size_) answers[from] = body.empty() ? "?" : body;
      }
      std::vector<pollfd> fds{{fd, POLLIN, 0}};
      for (int u : unnamed) fds.push_back({u, POLLIN, 0});
      ::poll(fds.data(), fds.size(), 5);
      for (;;) {
        const int c = ::accept4(fd, nullptr, nullptr, SOCK_CLOEXEC | SOCK_NONBLOCK);
        if (c < 0) break;
        set_nodelay(c);
        unnamed.push_back(c);
      }
      for (auto it = unnamed.begin(); it != unnamed.end();) {
        char text[256];
        const ssize_t n = ::recv(*it, text, sizeof text, MSG_DONTWAIT);
        if (n == 0 || (n < 0 && errno != EAGAIN && errno != EINTR)) {
          ::close(*it);
          it = unnamed.erase(it);
          continue;
        }
        std::string& intro = intro_of_[*it];
        if (n > 0) intro.append(text, static_cast<std::size_t>(n));
        const std::size_t eol = intro.find('\n');
        if (eol == std::string::npos) {
          ++it;
          continue;
        }
        std::istringstream line(intro.substr(0, eol));
        int r = -1;
        long pid = 0;
        std::string host;
        line >> r >> pid >> host;
        if (r >= 1 && r < size_ && peers_[r].fd < 0 && intro.size() == eol + 1) {
          peers_[r].fd = *it;
          peers_[r].pid = pid;
          peers_[r].host = host;
        } else {
          ::close(*it);  // not one of ours, or one too many
        }
        intro_of_.erase(*it);
        it = unnamed.erase(it);
      }
    }
    ::close(fd);
    for (int u : unnamed) ::close(u);
    std::vector<std::string> failures;
    for (int r = 1; r < size_; ++r)
      if (answers[r] != "ok") failures.push_back(fmt::format("rank {}: {}", r, answers[r]));
    if (!failures.empty())
      join_failed(fmt::format("ranks cannot reach rank 0 (on {}, TCP port {}): {}", peers_[0].host, port,
                              fmt::join(failures, "; ")));
  }

  void join_as_worker() {
    std::string where;
    const Clock::time_point deadline = Clock::now() + std::chrono::seconds(kJoinTimeoutS);
    for (;;) {
      int from = 0, tag = 0;
      std::size_t size = 0;
      if (mpi_->probe(&from, &tag, &size) == 1) {
        std::string body(size, '\0');
        mpi_->receive(from, tag, body.data(), size);
        if (tag == kTagLifeline && from == 0) {
          where = std::move(body);
          break;
        }
      }
      if (Clock::now() > deadline) join_failed(fmt::format("rank {} heard nothing from rank 0 within {} s", rank_, kJoinTimeoutS));
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    std::istringstream in(where);
    std::string host, list;
    int port = 0;
    std::getline(in, host);
    in >> port;
    in.ignore();
    std::getline(in, list);
    std::vector<std::string> addresses;
    if (host == peers_[rank_].host) addresses = {"127.0.0.1", "::1"};  // the same machine: loopback first
    std::istringstream words(list);
    for (std::string a; words >> a;) addresses.push_back(a);
    std::vector<std::string> tried;
    int fd = -1;
    for (const std::string& a : addresses) {
      std::string why;
      fd = connect_to(a, port, why);
      if (fd >= 0) break;
      tried.push_back(fmt::format("{} ({})", a, why));
    }
    std::string answer = "ok";
    if (fd >= 0 && !write_all(fd, fmt::format("{} {} {}\n", rank_, ::getpid(), peers_[rank_].host))) {
      ::close(fd);
      fd = -1;
      tried.push_back("the connection closed at once");
    }
    if (fd < 0)
      answer = fmt::format("on {}, could not connect to rank 0's TCP port {} at {}", peers_[rank_].host, port,
                           fmt::join(tried, ", "));
    if (fd >= 0) set_nonblocking(fd);
    peers_[0].fd = fd;
    peers_[0].host = host;
    mpi_->send(0, kTagJoined, answer.data(), answer.size());
    if (fd < 0) join_failed(answer);
  }

  const StigmergyMpiPlugin* mpi_;
  int rank_;
  int size_;
  std::vector<Peer> peers_;
  std::map<int, std::string> intro_of_;
  int wake_fd_ = -1;
  bool joined_ = false;
};

int env_int(const char* name, int fallback) {
  const char* v = std::getenv(name);
  if (!v || !*v) return fallback;
  char* end = nullptr;
  const long n = std::strtol(v, &end, 10);
  return end && *end == 0 ? static_cast<int>(n) : fallback;
}

}  // namespace

MpiLaunch detect_mpi_launch() {
  MpiLaunch l;
  // Open MPI's mpirun; then PMIx (srun --mpi=pmix, prterun); then PMI-1/2 (srun --mpi=pmi2, MPICH's hydra).
  // SLURM_PROCID alone is not a launcher: a batch script and every task of a job array have it.
  struct Source {
    const char* rank;
    const char* size;
  };
  for (const Source s : {Source{"OMPI_COMM_WORLD_RANK", "OMPI_COMM_WORLD_SIZE"}, Source{"PMIX_RANK", nullptr},
                         Source{"PMI_RANK", "PMI_SIZE"}}) {
    if (!std::getenv(s.rank)) continue;
    l.launched = true;
    l.variable = s.rank;
    l.rank = env_int(s.rank, -1);
    l.size = s.size ? env_int(s.size, 0) : env_int("SLURM_NTASKS", 0);
    break;
  }
  return l;
}

std::unique_ptr<MpiJob> join_mpi_job(const MpiLaunch& launch) {
  const StigmergyMpiPlugin* plugin = load_plugin(launch);
  int rank = 0, size = 0;
  char error[512] = {0};
  if (plugin->init(&rank, &size, error, sizeof error) != 0)
    throw InputError(Problem{launch.variable, "", "", fmt::format("MPI_Init_thread failed: {}", error)});
  auto link = std::make_unique<MpiLink>(plugin, rank, size);
  link->join();
  return link;
}

}  // namespace stigmergy
