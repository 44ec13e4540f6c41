#include "png_converter.hpp"

#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <vector>

namespace mwd::survey {

std::optional<std::string> find_png_converter() {
  const char* path = std::getenv("PATH");
  if (path == nullptr) return std::nullopt;
  const std::string dirs = path;
  std::size_t start = 0;
  while (start <= dirs.size()) {
    const std::size_t end = std::min(dirs.find(':', start), dirs.size());
    const std::string dir = dirs.substr(start, end - start);
    if (!dir.empty()) {
      const std::string candidate = dir + "/" + kPngConverter;
      if (access(candidate.c_str(), X_OK) == 0) return candidate;
    }
    start = end + 1;
  }
  return std::nullopt;
}

core::Status convert_svg_to_png(const std::string& converter, const std::string& svg_path,
                                const std::string& png_path) {
  std::vector<std::string> argv{converter, "-f", "png", "-o", png_path, svg_path};
  std::vector<char*> args;
  for (std::string& arg : argv) args.push_back(arg.data());
  args.push_back(nullptr);
  const pid_t pid = fork();
  if (pid < 0) return {core::StatusCode::kIoError, "cannot start " + converter};
  if (pid == 0) {
    execv(args[0], args.data());
    _exit(127);
  }
  int status = 0;
  while (waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) return {core::StatusCode::kIoError, "lost " + converter};
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    return {core::StatusCode::kIoError,
            converter + " failed on " + svg_path +
                (WIFEXITED(status) ? " (exit " + std::to_string(WEXITSTATUS(status)) + ")"
                                   : std::string(" (killed)"))};
  }
  return {};
}

}  // namespace mwd::survey
