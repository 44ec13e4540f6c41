#pragma once
// The rig over several hosts on one machine: each host a network namespace of tests/hosts/netns.sh
// (own link on a bridge, own 169.254.10.N address, own /dev/shm), each service started on its
// host as a real process. The serial line's pty and the log store stay with the test, as the
// gateway's host's serial port and disk would.

#include <unistd.h>

#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "../integration/rig_fixture.hpp"

namespace mwd::test {

inline std::string netns_script() {
  return std::string(MWD_SOURCE_DIR) + "/tests/hosts/netns.sh";
}

// The command of Fast DDS discovery server `id` listening on `address`:11811, with the rig's server
// profile (deploy/fastdds/mwd_server.xml), as rig.sh starts it.
inline std::vector<std::string> discovery_server(int id, const std::string& address) {
  return {"fast-discovery-server",
          "-x",
          std::string(MWD_SOURCE_DIR) + "/deploy/fastdds/mwd_server.xml",
          "-i",
          std::to_string(id),
          "-l",
          address,
          "-p",
          "11811"};
}

// The hosts of one test process, named mwdh-<pid>-<host>; removed (with anything still running
// on them) when this goes, and by the next run's `netns.sh reap` if this process is killed.
class Hosts {
 public:
  Hosts(const std::vector<std::string>& names, bool multicast) {
    std::vector<std::string> argv{netns_script(), "up"};
    if (!multicast) argv.push_back("--no-multicast");
    argv.push_back(std::to_string(getpid()));
    for (const auto& n : names) argv.push_back(n);
    const ProcessResult up = run_process(argv);
    if (up.exit_code != 0) {
      error_ = "cannot make the hosts (netns.sh up, exit " + std::to_string(up.exit_code) +
               "): " + up.err;
      return;
    }
    std::istringstream lines(up.out);
    std::string name, ns, address;
    while (lines >> name >> ns >> address) hosts_[name] = {ns, address};
    if (hosts_.size() != names.size()) error_ = "netns.sh up printed: " + up.out;
  }
  ~Hosts() { run_process({netns_script(), "down", std::to_string(getpid())}); }
  Hosts(const Hosts&) = delete;
  Hosts& operator=(const Hosts&) = delete;

  // Empty when the hosts are up, else why not (the test fails with it).
  const std::string& error() const { return error_; }
  std::string address(const std::string& host) const { return hosts_.at(host).second; }
  // Cuts the host's cable at the switch (false) or heals it (true); whether that worked.
  bool set_link(const std::string& host, bool up) const {
    return run_process({netns_script(), "link", std::to_string(getpid()), host, up ? "up" : "down"})
               .exit_code == 0;
  }
  // Limits the host's link to `rate` (tc's notation, e.g. "1mbit") both ways.
  bool shape(const std::string& host, const std::string& rate) const {
    return run_process({netns_script(), "shape", std::to_string(getpid()), host, rate}).exit_code ==
           0;
  }
  // Drops `percent` % of the frames each way on the host's link at random (0: none again).
  bool loss(const std::string& host, int percent) const {
    return run_process(
               {netns_script(), "loss", std::to_string(getpid()), host, std::to_string(percent)})
               .exit_code == 0;
  }
  // How many frames the loss rules of `host` dropped so far (-1: unknown).
  long long dropped(const std::string& host) const {
    return count_of({netns_script(), "dropped", std::to_string(getpid()), host});
  }
  // How many IP fragments `host` received so far (-1: unknown): a datagram larger than the link's
  // MTU arrives in pieces, and is lost when any one piece is.
  long long fragments(const std::string& host) const {
    return count_of({netns_script(), "fragments", std::to_string(getpid()), host});
  }
  // argv run on `host` (its network namespace, private /dev/shm).
  std::vector<std::string> on(const std::string& host, const std::vector<std::string>& argv) const {
    std::vector<std::string> out{netns_script(), "exec", hosts_.at(host).first};
    out.insert(out.end(), argv.begin(), argv.end());
    return out;
  }

 private:
  // The number a netns.sh command prints, or -1.
  static long long count_of(const std::vector<std::string>& argv) {
    const ProcessResult r = run_process(argv);
    try {
      return r.exit_code == 0 ? std::stoll(r.out) : -1;
    } catch (const std::exception&) {
      return -1;
    }
  }

  std::string error_;
  std::map<std::string, std::pair<std::string, std::string>> hosts_;  // name -> (ns, address)
};

class HostsRigTest : public RigTest {
 protected:
  void TearDown() override {
    processes_.clear();
    hosts_.reset();
    RigTest::TearDown();
  }

  // Makes the hosts; false (with the reason in a failure) when they cannot be made.
  bool make_hosts(const std::vector<std::string>& names, bool multicast = true) {
    hosts_.emplace(names, multicast);
    EXPECT_EQ(hosts_->error(), "")
        << "the hosts tests need root and iproute2 (deploy/install-deps.sh)";
    return hosts_->error().empty();
  }
  const Hosts& hosts() const { return *hosts_; }

  // Starts argv on `host`; output to <label>.out/.err in the test's directory.
  ChildProcess& start_on(const std::string& host, const std::string& label,
                         const std::vector<std::string>& argv) {
    processes_.push_back(std::make_unique<ChildProcess>(
        hosts_->on(host, argv), path(label + ".out"), path(label + ".err")));
    return *processes_.back();
  }
  // A rig service from build/bin on `host`, with the bus arguments of this test.
  ChildProcess& start_service(const std::string& host, const std::string& label,
                              const std::string& exe, const std::vector<std::string>& args) {
    std::vector<std::string> argv{bin(exe), "--domain-id", std::to_string(domain_id_)};
    if (!qos_file_.empty()) {
      argv.push_back("--qos-file");
      argv.push_back(qos_file_);
    }
    argv.insert(argv.end(), args.begin(), args.end());
    return start_on(host, label, argv);
  }

  std::string qos_file_;  // empty: the services' built-in profiles
  std::optional<Hosts> hosts_;
};

}  // namespace mwd::test
