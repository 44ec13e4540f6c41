#pragma once
// The exit status of every mwd executable, the same meaning everywhere (docs/RIG.md):
//   0    done; a service stopped by SIGINT or SIGTERM also exits 0
//   1    failed while running (a write failed, a device was lost, a sample was dropped)
//   2    bad usage: a flag, the config file, or an input file that is not what it must be
//   3    could not open what it needs to run: the bus, a serial or CAN device, the sensors,
//        the log store
//   4    finished, but incomplete: some of the work could not be done (each tool says what)
//   130  interrupted by SIGINT/SIGTERM before a tool's job was done

#include <string>
#include <vector>

#include "mwd/core/status.hpp"

namespace mwd::service {

inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;
inline constexpr int kExitUsage = 2;
inline constexpr int kExitUnavailable = 3;
inline constexpr int kExitIncomplete = 4;
inline constexpr int kExitInterrupted = 130;

// What one exit status means for one executable, beside the standard list in --help.
struct ExitCodeNote {
  int code = 0;
  std::string meaning;
};

// The "Exit status:" block of --help: the standard codes, each with the executable's own note
// when it has one (notes for other codes are appended).
std::string exit_codes_help(const std::vector<ExitCodeNote>& notes);

// The exit status for a resource that could not be opened: kExitUsage when the Status says the
// request was wrong (kInvalidArgument, kParseError), kExitUnavailable otherwise.
int exit_code_for_open(const core::Status& status);

}  // namespace mwd::service
