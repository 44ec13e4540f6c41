#pragma once
// The solver's journal: the newest solutions it published, in a file that outlives the process.
//
// The kept history (kAttitudeHistoryTopic) lives in the solver's memory, so a SIGKILL takes it
// along: a solution the dead solver had delivered to one reader (a dashboard, the recorder) but
// not yet to the gateway could no longer reach the log store. Each solution goes into this
// journal before it is written to the bus; a restarted solver reads the journal back and writes
// it into its kept history, where the gateway's catch-up finds it (the log store keeps a solution
// delivered twice once).
//
// The file is a ring of fixed slots, mapped into memory: an append is a copy into the page
// cache, which the kernel keeps when the process dies. Each slot carries a checksum, so a slot
// that the kill cut in the middle of its copy (or that a power loss left half on disk) is
// recognised and counted, never read back as a solution. The file is locked while open: a
// second solver on the same file is refused. A file that is not a journal is refused and left
// as it is (a path typed wrong must not overwrite a log store).
//
// Layout (host byte order; the file belongs to this host): a 4096-byte header (magic, byte-order
// mark, version, slot size, slot count, checksum), then `capacity` slots of kSlotSize bytes:
// checksum (CRC-32 of the rest, base/crc32.hpp), the payload size, ordinal (1, 2, ...: the
// append's number; slot = ordinal % capacity), the wall-clock time of the append, the payload
// (the attitude's fields, strings with a one-byte length).
//
// Not thread-safe: the caller serialises append().

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "mwd/base/status.hpp"
#include "mwd/messages/messages.hpp"

namespace mwd::solver {

class SolutionJournal {
 public:
  static constexpr std::size_t kSlotSize = 256;
  static constexpr std::size_t kHeaderSize = 4096;
  static constexpr std::size_t kMinCapacity = 16;
  static constexpr std::size_t kMaxCapacity = std::size_t{1} << 22;  // 1 GiB of slots

  // What the file held when it was opened.
  struct Recovery {
    std::vector<messages::AttitudeMsg> solutions;  // oldest first
    std::uint64_t cut = 0;      // slots whose checksum failed: an append the stop cut short
    std::uint64_t expired = 0;  // appended more than max_age before now
    // The file had another slot count: read with its own, then made anew with `capacity`.
    bool resized = false;
  };

  // Opens (or creates, reserving its whole size on disk) the journal at `path` with `capacity`
  // slots and reads back what it holds: solutions appended no more than `max_age` before
  // `now_wall_ns`. Fails (kIoError) when the file cannot be created, reserved, locked (another
  // process has it) or mapped, and (kParseError) when it is not a journal; the message names the
  // path.
  static base::Result<std::unique_ptr<SolutionJournal>> open(const std::string& path,
                                                             std::size_t capacity,
                                                             std::chrono::nanoseconds max_age,
                                                             std::int64_t now_wall_ns,
                                                             Recovery& recovery);
  ~SolutionJournal();
  SolutionJournal(const SolutionJournal&) = delete;
  SolutionJournal& operator=(const SolutionJournal&) = delete;

  // Keeps `solution` (dated `wall_ns`) in the slot of the oldest; once this returns, the
  // solution survives the process. False when its strings do not fit a slot (not kept).
  bool append(const messages::AttitudeMsg& solution, std::int64_t wall_ns);

  std::size_t capacity() const { return capacity_; }
  const std::string& path() const { return path_; }
  // The ordinal the next append takes (one more than the newest in the file).
  std::uint64_t next_ordinal() const { return next_ordinal_; }

  // The payload encoding, public for tests: false when the solution does not fit `size` bytes.
  static bool encode(const messages::AttitudeMsg& solution, unsigned char* out, std::size_t size,
                     std::size_t& used);
  static bool decode(const unsigned char* in, std::size_t size, messages::AttitudeMsg& solution);

 private:
  SolutionJournal(std::string path, int fd, unsigned char* map, std::size_t capacity,
                  std::uint64_t next_ordinal);

  std::string path_;
  int fd_;
  unsigned char* map_;
  std::size_t capacity_;
  std::uint64_t next_ordinal_;
};

}  // namespace mwd::solver
