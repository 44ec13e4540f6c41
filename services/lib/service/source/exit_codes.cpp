#include "mwd/service/exit_codes.hpp"

#include <algorithm>
#include <cstdio>

namespace mwd::service {
namespace {

struct Standard {
  int code;
  const char* meaning;
};

constexpr Standard kStandard[] = {
    {kExitOk, "done (a service stopped by SIGINT/SIGTERM too)"},
    {kExitFailure, "failed while running"},
    {kExitUsage, "bad usage: a flag, the config file or an input file"},
    {kExitUnavailable, "could not open the bus, a device or the log store"},
};

std::string line(int code, const std::string& meaning) {
  char number[16];
  std::snprintf(number, sizeof number, "%3d", code);
  return std::string("  ") + number + "  " + meaning + "\n";
}

}  // namespace

std::string exit_codes_help(const std::vector<ExitCodeNote>& notes) {
  std::string text = "Exit status (the same for every mwd executable):\n";
  const auto note_of = [&](int code) -> const ExitCodeNote* {
    const auto it = std::find_if(notes.begin(), notes.end(),
                                 [code](const ExitCodeNote& n) { return n.code == code; });
    return it == notes.end() ? nullptr : &*it;
  };
  for (const Standard& s : kStandard) {
    const ExitCodeNote* note = note_of(s.code);
    text += line(s.code, note != nullptr ? std::string(s.meaning) + "; " + note->meaning
                                         : std::string(s.meaning));
  }
  for (const ExitCodeNote& n : notes) {
    const bool standard = std::any_of(std::begin(kStandard), std::end(kStandard),
                                      [&](const Standard& s) { return s.code == n.code; });
    if (!standard) text += line(n.code, n.meaning);
  }
  return text;
}

int exit_code_for_open(const core::Status& status) {
  switch (status.code()) {
    case core::StatusCode::kInvalidArgument:
    case core::StatusCode::kParseError:
      return kExitUsage;
    default:
      return kExitUnavailable;
  }
}

}  // namespace mwd::service
