#pragma once
// A fresh directory under the system's temporary directory (<prefix>-XXXXXX), removed with
// everything in it when the TempDir goes, unless keep() was called (a failing test keeps what it
// wrote for a look). Throws std::runtime_error, with errno's text, when none can be made.

#include <string>

namespace mwd::test {

class TempDir {
 public:
  explicit TempDir(const std::string& prefix = "mwd-test");
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  const std::string& path() const { return path_; }
  // path()/name
  std::string file(const std::string& name) const;
  void keep() { keep_ = true; }

 private:
  std::string path_;
  bool keep_ = false;
};

}  // namespace mwd::test
