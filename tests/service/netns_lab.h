// Hosts on one machine for the fault tests: network namespaces joined by a Linux bridge, made
// and removed by the test (the C++ twin of bench/service/load/netns_lab.py). Each host's veth is created
// inside the switch namespace with its peer moved straight into the host's namespace, so
// nothing is added to the root namespace and the only traffic is between these namespaces.
// A partition is a cut link (the kernel here has no netem: no delay or loss emulation).
// Namespaces share /dev/shm with the host. Needs root and iproute2; Unavailable() says why not.
#pragma once

#include <fcntl.h>
#include <sched.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace adcc::test {

class NetnsLab {
 public:
  /// "" when namespaces can be made here, else the reason they cannot (for GTEST_SKIP).
  static std::string Unavailable() {
    if (geteuid() != 0) return "not root: ip netns needs CAP_SYS_ADMIN";
    bool have_ip = false;
    for (const char* dir : {"/usr/sbin", "/sbin", "/usr/bin", "/bin"})
      have_ip |= access((std::string(dir) + "/ip").c_str(), X_OK) == 0;
    if (!have_ip) return "no `ip` (iproute2) in /usr/sbin, /sbin, /usr/bin or /bin";
    const std::string probe = "adccprobe" + std::to_string(getpid());
    auto [rc, out] = Run("ip netns add " + probe);
    if (rc != 0) return "ip netns add failed: " + out;
    Run("ip netns del " + probe);
    if (access("/proc/thread-self/ns/net", R_OK) != 0) return "no /proc/thread-self/ns/net";
    return "";
  }

  /// Namespaces <tag>-sw (the bridge) and <tag>-<host>, host i at 10.231.0.<i+1>/24.
  NetnsLab(std::string tag, std::vector<std::string> hosts) : tag_(std::move(tag)), hosts_(std::move(hosts)) {
    try {
      AddNamespace(Switch());
      Must("ip -n " + Switch() + " link add br0 type bridge");  // STP off: a port forwards at once
      Must("ip -n " + Switch() + " link set br0 up");
      for (const auto& h : hosts_) {
        AddNamespace(Ns(h));
        Must("ip -n " + Switch() + " link add " + Port(h) + " type veth peer name eth0 netns " + Ns(h));
        Must("ip -n " + Switch() + " link set " + Port(h) + " master br0 up");
        Must("ip -n " + Ns(h) + " addr add " + Address(h) + "/24 dev eth0");
        Must("ip -n " + Ns(h) + " link set eth0 up");
      }
    } catch (...) {
      Close();
      throw;
    }
  }
  ~NetnsLab() { Close(); }
  NetnsLab(const NetnsLab&) = delete;
  NetnsLab& operator=(const NetnsLab&) = delete;

  std::string Ns(const std::string& host) const { return tag_ + "-" + host; }
  std::string Address(const std::string& host) const {
    const auto it = std::find(hosts_.begin(), hosts_.end(), host);
    if (it == hosts_.end()) throw std::invalid_argument("NetnsLab: no host " + host);
    return "10.231.0." + std::to_string(it - hosts_.begin() + 1);
  }
  /// The command prefix that runs a program on `host` (it execs: the pid is the program's).
  std::vector<std::string> Launcher(const std::string& host) const { return {"ip", "netns", "exec", Ns(host)}; }
  /// Cuts (and restores) `host`'s link on the switch side: the host sees no carrier.
  void Cut(const std::string& host) const { Must("ip -n " + Switch() + " link set " + Port(host) + " down"); }
  void Heal(const std::string& host) const { Must("ip -n " + Switch() + " link set " + Port(host) + " up"); }

  /// Runs `fn` with the calling thread in `host`'s namespace, then moves it back: sockets made
  /// meanwhile (a Client's DDS domain, and the threads DDS starts then) stay on that host.
  template <typename F>
  auto OnHost(const std::string& host, F&& fn) const {
    const int back = open("/proc/thread-self/ns/net", O_RDONLY | O_CLOEXEC);
    const int there = open(("/run/netns/" + Ns(host)).c_str(), O_RDONLY | O_CLOEXEC);
    if (back < 0 || there < 0 || setns(there, CLONE_NEWNET) != 0) {
      if (back >= 0) close(back);
      if (there >= 0) close(there);
      throw std::runtime_error("NetnsLab: cannot enter namespace " + Ns(host));
    }
    close(there);
    struct Back {
      int fd;
      ~Back() {
        setns(fd, CLONE_NEWNET);
        close(fd);
      }
    } restore{back};
    return fn();
  }

 private:
  std::string Switch() const { return tag_ + "-sw"; }
  std::string Port(const std::string& host) const { return "p-" + host; }
  static std::pair<int, std::string> Run(const std::string& cmd) {
    FILE* p = popen((cmd + " 2>&1").c_str(), "r");
    if (p == nullptr) return {-1, "popen failed"};
    std::string out;
    char buf[256];
    while (std::fgets(buf, sizeof buf, p) != nullptr) out += buf;
    const int status = pclose(p);
    while (!out.empty() && out.back() == '\n') out.pop_back();
    return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
  }
  static void Must(const std::string& cmd) {
    auto [rc, out] = Run(cmd);
    if (rc != 0) throw std::runtime_error(cmd + ": " + out);
  }
  void AddNamespace(const std::string& name) {
    Must("ip netns add " + name);
    made_.push_back(name);
    Must("ip -n " + name + " link set lo up");
  }
  void Close() {
    for (auto it = made_.rbegin(); it != made_.rend(); ++it) Run("ip netns del " + *it);
    made_.clear();
  }

  std::string tag_;
  std::vector<std::string> hosts_, made_;
};

}  // namespace adcc::test
