#include "latency_report.hpp"

#include <algorithm>
#include <fstream>
#include <iostream>
#include <sstream>
#include <thread>

#include <spdlog/fmt/fmt.h>

#include "mwd/serial/serial_config.hpp"

namespace mwd::bench {

namespace {

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

nlohmann::json to_json(const LatencySummary& s) {
  return {{"count", s.count}, {"min", s.min_us},    {"mean", s.mean_us}, {"p50", s.p50_us},
          {"p99", s.p99_us},  {"p99_9", s.p999_us}, {"max", s.max_us}};
}

std::string profile_description(const Options& o) {
  return o.bus.qos_file.empty() ? "built-in (deploy/fastdds/mwd_single_host.xml: SHM + UDPv4)"
                                : o.bus.qos_file;
}

const char* bus_name(const RunResult& run) {
  return run.secured ? "secured" : "plain";
}

// The relay run of the same tool count and security as `run`, if any.
const RunResult* relay_twin(const std::vector<RunResult>& runs, const RunResult& run) {
  for (const RunResult& other : runs) {
    if (other.path == PathKind::kRelay && other.tools == run.tools &&
        other.secured == run.secured) {
      return &other;
    }
  }
  return nullptr;
}

// The plain run of the same tool count and path as a secured `run`, if any.
const RunResult* plain_twin(const std::vector<RunResult>& runs, const RunResult& run) {
  for (const RunResult& other : runs) {
    if (!other.secured && run.secured && other.path == run.path && other.tools == run.tools) {
      return &other;
    }
  }
  return nullptr;
}

std::string cpu_text(const RunResult& run) {
  std::string text;
  for (const auto& [name, percent] : run.cpu_percent) {
    text += fmt::format("{}{} {:.1f}", text.empty() ? "" : ", ", name, percent);
  }
  return text;
}

std::string udp_text(const RunResult& run) {
  std::string text;
  for (const auto& [label, c] : run.udp) {
    text += fmt::format("\n      {:<48} in {:>8} out {:>8} rcvbuf drops {:>6} sndbuf {:>4}", label,
                        c.in_datagrams, c.out_datagrams, c.rcvbuf_errors, c.sndbuf_errors);
  }
  return text;
}

}  // namespace

std::string load_average() {
  std::istringstream fields(read_text("/proc/loadavg"));
  std::string one, five, fifteen;
  fields >> one >> five >> fifteen;
  return one + " " + five + " " + fifteen;
}

void print_report(const Context& ctx, const std::vector<RunResult>& runs,
                  const std::optional<AcquisitionResult>& acquisition,
                  const std::string& load_before, const std::string& load_after) {
  const Options& o = ctx.options;
  mwd::serial::SerialPortConfig line;
  line.baud = o.baud;
  std::cout << fmt::format(
      "{} {}: {} Hz per tool, {} s per run, phase {}, profiles {}\n"
      "serial line: pty, {} baud {}, frame time {:.1f} us; host: {} cores, load average {} "
      "before, {} after\n\n",
      kTool, MWD_VERSION, o.rate_hz, o.seconds, o.phase, profile_description(o), o.baud,
      mwd::serial::framing_name(line), mwd::serial::legacy_frame_seconds(line) * 1e6,
      std::thread::hardware_concurrency(), load_before, load_after);
  if (!o.launchers.empty()) {
    std::cout << "started through launchers:\n";
    for (const auto& [service, command] : o.launchers) {
      std::cout << fmt::format("  {:<16} {}\n", service, command);
    }
    std::cout << "\n";
  }
  std::cout << fmt::format(
      "{:>5}  {:<11} {:<7} {:>9} {:>7} {:>9} {:>5} {:>4} {:>9} {:>9} {:>9} {:>9} {:>10} {:>6}\n",
      "tools", "path", "bus", "published", "refused", "received", "lost", "dup", "p50 us", "p99 us",
      "p99.9 us", "max us", "samples/s", "p50 x");
  for (const RunResult& run : runs) {
    std::string ratio = "";
    if (run.path == PathKind::kRig) {
      if (const RunResult* relay = relay_twin(runs, run); relay && relay->latency.p50_us > 0) {
        ratio = fmt::format("{:.2f}", run.latency.p50_us / relay->latency.p50_us);
      }
    }
    std::cout << fmt::format(
        "{:>5}  {:<11} {:<7} {:>9} {:>7} {:>9} {:>5} {:>4} {:>9.1f} {:>9.1f} {:>9.1f} {:>9.1f} "
        "{:>10.1f} {:>6}\n",
        run.tools, path_name(run.path), bus_name(run), run.totals.published, run.publish_errors,
        run.totals.received, run.totals.lost, run.totals.duplicates, run.latency.p50_us,
        run.latency.p99_us, run.latency.p999_us, run.latency.max_us, run.throughput_per_s, ratio);
    if (run.frames) {
      const auto& f = *run.frames;
      std::cout << fmt::format(
          "{:>5}  {:<11} {:<7} {:>9} {:>7} {:>9} {:>5} {:>4} {:>9.1f} {:>9.1f} {:>9.1f} {:>9.1f} "
          "{:>10} {:>6}\n",
          run.tools, "rig frame", bus_name(run), f.published, "", f.framed, f.missing, f.repeated,
          run.frame_latency.p50_us, run.frame_latency.p99_us, run.frame_latency.p999_us,
          run.frame_latency.max_us, "", "");
    }
  }
  std::cout << "\nrig: publish -> attitude at this tool through mwd-solver (every tool); relay: "
               "the same through mwd-bare-relay;\nrig frame: publish -> legacy frame read from "
               "the pty, gateway's tool only (lost = not framed);\np50 x = rig p50 / relay p50 "
               "(same bus); "
               "samples/s = received / (last receive - first publish);\nrefused = writes the raw "
               "sample writer refused (not counted as published).\n";

  // Where the time goes: CPU over the measured window, and the first answer after start.
  std::cout << "\nCPU over the measured window (% of one core) and first answer after start "
               "(discovery, handshakes included):\n";
  for (const RunResult& run : runs) {
    std::cout << fmt::format("  {:>3} tools {:<5} {:<7} first answer {:>7.0f} ms; CPU: {}\n",
                             run.tools, path_name(run.path), bus_name(run), run.first_answer_ms,
                             cpu_text(run));
  }
  std::cout << "\nUDP per network namespace (one per host; the processes in it), from the window's "
               "start to the end of the drain:\n";
  for (const RunResult& run : runs) {
    std::cout << fmt::format("  {:>3} tools {:<5} {:<7}{}\n", run.tools, path_name(run.path),
                             bus_name(run), udp_text(run));
  }
  bool compared = false;
  for (const RunResult& run : runs) {
    const RunResult* plain = plain_twin(runs, run);
    if (plain == nullptr) continue;
    if (!compared) std::cout << "\nsecurity cost (secured / plain, same tools and path):\n";
    compared = true;
    const auto ratio = [](double secured, double base) {
      return base > 0 ? fmt::format("{:.2f}", secured / base) : std::string("-");
    };
    double cpu_secured = 0, cpu_plain = 0;
    for (const auto& [name, percent] : run.cpu_percent) cpu_secured += percent;
    for (const auto& [name, percent] : plain->cpu_percent) cpu_plain += percent;
    std::cout << fmt::format(
        "  {:>3} tools {:<5} p50 x {}, p99 x {}, CPU (all processes) x {}, first answer x {}\n",
        run.tools, path_name(run.path), ratio(run.latency.p50_us, plain->latency.p50_us),
        ratio(run.latency.p99_us, plain->latency.p99_us), ratio(cpu_secured, cpu_plain),
        ratio(run.first_answer_ms, plain->first_answer_ms));
  }

  // Memory at the end of the largest run.
  const int largest = *std::max_element(o.tools.begin(), o.tools.end());
  std::cout << fmt::format("\nresident memory at the end of the {}-tool runs (KiB):\n", largest);
  std::cout << fmt::format("  {:<38} {:>9} {:>9}\n", "process", "VmRSS", "VmHWM");
  for (const RunResult& run : runs) {
    if (run.tools != largest) continue;
    for (const auto& [name, memory] : run.memory) {
      std::string label = name == kTool ? name + " (" + path_name(run.path) + ")" : name;
      label += std::string(" ") + bus_name(run);
      std::cout << fmt::format("  {:<38} {:>9} {:>9}\n", label, memory.rss_kib, memory.hwm_kib);
    }
  }
  if (acquisition) {
    std::cout << fmt::format(
        "  {:<38} {:>9} {:>9}   ({} simulated tools at {} Hz for {:.1f} s: {} samples "
        "received, {:.1f}/s)\n",
        "mwd-acquisition", acquisition->memory.rss_kib, acquisition->memory.hwm_kib,
        acquisition->tools, o.rate_hz, acquisition->seconds, acquisition->received,
        acquisition->received_per_s);
  }

  // The targets of the issue, as measured.
  std::cout << "\ntargets (rig path): p50 <= 2x relay p50, p99 < 1000 us, nothing lost\n";
  for (const RunResult& run : runs) {
    if (run.path != PathKind::kRig) continue;
    const RunResult* relay = relay_twin(runs, run);
    const double relay_p50 = relay != nullptr ? relay->latency.p50_us : 0.0;
    const bool ratio_ok = relay_p50 > 0 && run.latency.p50_us <= 2.0 * relay_p50;
    const std::string refused =
        run.publish_errors == 0 ? "" : fmt::format(", {} writes REFUSED", run.publish_errors);
    std::cout << fmt::format(
        "  {:>3} tools {:<7}: p50 ratio {}, p99 {}, lost {}{}\n", run.tools, bus_name(run),
        ratio_ok ? "met" : "MISSED", run.latency.p99_us < 1000.0 ? "met" : "MISSED",
        run.totals.lost == 0 ? "none" : std::to_string(run.totals.lost), refused);
  }
}

nlohmann::json report_json(const Context& ctx, const std::vector<RunResult>& runs,
                           const std::optional<AcquisitionResult>& acquisition,
                           const std::string& load_before, const std::string& load_after) {
  const Options& o = ctx.options;
  mwd::serial::SerialPortConfig line;
  line.baud = o.baud;
  nlohmann::json json;
  json["tool"] = kTool;
  json["version"] = MWD_VERSION;
  json["settings"] = {
      {"rate_hz", o.rate_hz},   {"seconds", o.seconds},
      {"phase", o.phase},       {"profiles", profile_description(o)},
      {"baud", o.baud},         {"frame_time_us", mwd::serial::legacy_frame_seconds(line) * 1e6},
      {"drain_ms", o.drain_ms}, {"launchers", o.launchers}};
  json["host"] = {{"cores", std::thread::hardware_concurrency()},
                  {"load_average_before", load_before},
                  {"load_average_after", load_after}};
  json["latency_unit"] = "us";
  json["runs"] = nlohmann::json::array();
  for (const RunResult& run : runs) {
    nlohmann::json entry = {{"tools", run.tools},
                            {"path", path_name(run.path)},
                            {"secured", run.secured},
                            {"first_answer_ms", run.first_answer_ms},
                            {"cpu_percent", run.cpu_percent},
                            {"domain_id", run.domain_id},
                            {"published", run.totals.published},
                            {"received", run.totals.received},
                            {"lost", run.totals.lost},
                            {"duplicates", run.totals.duplicates},
                            {"unexpected", run.totals.unexpected},
                            {"publish_errors", run.publish_errors},
                            {"latency", to_json(run.latency)},
                            {"throughput_per_s", run.throughput_per_s},
                            {"max_publish_late_us", run.max_publish_late_us}};
    if (const RunResult* relay = relay_twin(runs, run);
        run.path == PathKind::kRig && relay != nullptr && relay->latency.p50_us > 0) {
      entry["p50_ratio_to_relay"] = run.latency.p50_us / relay->latency.p50_us;
    }
    if (run.frames) {
      entry["frames"] = {
          {"published", run.frames->published}, {"framed", run.frames->framed},
          {"missing", run.frames->missing},     {"repeated", run.frames->repeated},
          {"unmatched", run.frames->unmatched}, {"latency", to_json(run.frame_latency)}};
    }
    nlohmann::json memory = nlohmann::json::object();
    for (const auto& [name, m] : run.memory) {
      memory[name] = {{"vm_rss_kib", m.rss_kib}, {"vm_hwm_kib", m.hwm_kib}};
    }
    entry["memory"] = memory;
    nlohmann::json udp = nlohmann::json::object();
    for (const auto& [label, c] : run.udp) {
      udp[label] = {{"in_datagrams", c.in_datagrams},
                    {"out_datagrams", c.out_datagrams},
                    {"rcvbuf_errors", c.rcvbuf_errors},
                    {"sndbuf_errors", c.sndbuf_errors}};
    }
    entry["udp"] = udp;
    entry["service_summaries"] = run.shutdown_lines;
    json["runs"].push_back(entry);
  }
  if (acquisition) {
    json["acquisition"] = {{"tools", acquisition->tools},
                           {"rate_hz", o.rate_hz},
                           {"seconds", acquisition->seconds},
                           {"received", acquisition->received},
                           {"received_per_s", acquisition->received_per_s},
                           {"vm_rss_kib", acquisition->memory.rss_kib},
                           {"vm_hwm_kib", acquisition->memory.hwm_kib}};
  }
  return json;
}

}  // namespace mwd::bench
