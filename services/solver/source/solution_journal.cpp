#include "mwd/solver/solution_journal.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstring>
#include <string_view>
#include <utility>

#include "mwd/base/crc32.hpp"

namespace mwd::solver {
namespace {

constexpr std::array<char, 8> kMagic{'M', 'W', 'D', 'J', 'R', 'N', 'L', '\n'};
constexpr std::uint32_t kByteOrderMark = 0x01020304;
constexpr std::uint32_t kVersion = 1;
// A slot: checksum, payload size, ordinal, wall time, payload.
constexpr std::size_t kSlotHeader = 24;
constexpr std::size_t kPayloadMax = SolutionJournal::kSlotSize - kSlotHeader;

struct Header {
  std::array<char, 8> magic;
  std::uint32_t byte_order;
  std::uint32_t version;
  std::uint32_t slot_size;
  std::uint32_t reserved;
  std::uint64_t capacity;
  std::uint32_t checksum;  // CRC-32 of the fields above
  std::uint32_t reserved_end;
};

std::uint32_t header_checksum(const Header& header) {
  return base::crc32_update(0, &header, offsetof(Header, checksum));
}

base::Status io_error(const std::string& path, const std::string& what, int error) {
  return {base::StatusCode::kIoError,
          "solution journal " + path + ": " + what + ": " + std::strerror(error)};
}

base::Status not_a_journal(const std::string& path, const std::string& why) {
  return {base::StatusCode::kParseError,
          "solution journal " + path + ": " + why +
              "; left as it is (remove it, or give the solver another journal path)"};
}

bool all_zero(const unsigned char* data, std::size_t size) {
  return std::all_of(data, data + size, [](unsigned char b) { return b == 0; });
}

std::size_t file_size(std::size_t capacity) {
  return SolutionJournal::kHeaderSize + capacity * SolutionJournal::kSlotSize;
}

// Empties the file and makes it a journal of `capacity` slots, reserved on disk (a full disk
// fails here, at start, not with a SIGBUS on an append).
base::Status initialise(int fd, const std::string& path, std::size_t capacity) {
  if (::ftruncate(fd, 0) != 0) return io_error(path, "cannot empty", errno);
  if (const int error = ::posix_fallocate(fd, 0, static_cast<off_t>(file_size(capacity)));
      error != 0) {
    return io_error(path, "cannot reserve " + std::to_string(file_size(capacity)) + " bytes",
                    error);
  }
  std::array<unsigned char, SolutionJournal::kHeaderSize> block{};
  Header header{
      kMagic, kByteOrderMark, kVersion, static_cast<std::uint32_t>(SolutionJournal::kSlotSize),
      0,      capacity,       0,        0};
  header.checksum = header_checksum(header);
  std::memcpy(block.data(), &header, sizeof header);
  // The header last: a creation cut short leaves a zero header, which is made anew next time.
  if (::pwrite(fd, block.data(), block.size(), 0) != static_cast<ssize_t>(block.size())) {
    return io_error(path, "cannot write its header", errno);
  }
  if (::fsync(fd) != 0) return io_error(path, "cannot sync", errno);
  return {};
}

class PayloadWriter {
 public:
  PayloadWriter(unsigned char* out, std::size_t size) : out_(out), size_(size) {}
  template <typename T>
  void put(T value) {
    if (!room(sizeof value)) return;
    std::memcpy(out_ + used_, &value, sizeof value);
    used_ += sizeof value;
  }
  void put(std::string_view text) {
    if (text.size() > 255) {
      ok_ = false;
      return;
    }
    put(static_cast<std::uint8_t>(text.size()));
    if (!room(text.size())) return;
    std::memcpy(out_ + used_, text.data(), text.size());
    used_ += text.size();
  }
  bool ok() const { return ok_; }
  std::size_t used() const { return used_; }

 private:
  bool room(std::size_t n) {
    if (!ok_ || size_ - used_ < n) ok_ = false;
    return ok_;
  }
  unsigned char* out_;
  std::size_t size_;
  std::size_t used_ = 0;
  bool ok_ = true;
};

class PayloadReader {
 public:
  PayloadReader(const unsigned char* in, std::size_t size) : in_(in), size_(size) {}
  template <typename T>
  void get(T& value) {
    if (!room(sizeof value)) return;
    std::memcpy(&value, in_ + used_, sizeof value);
    used_ += sizeof value;
  }
  void get(std::string& text) {
    std::uint8_t length = 0;
    get(length);
    if (!room(length)) return;
    text.assign(reinterpret_cast<const char*>(in_ + used_), length);
    used_ += length;
  }
  bool done() const { return ok_ && used_ == size_; }

 private:
  bool room(std::size_t n) {
    if (!ok_ || size_ - used_ < n) ok_ = false;
    return ok_;
  }
  const unsigned char* in_;
  std::size_t size_;
  std::size_t used_ = 0;
  bool ok_ = true;
};

struct SlotHeader {
  std::uint32_t checksum;  // CRC-32 of the rest of the header and the payload
  std::uint32_t payload_size;
  std::uint64_t ordinal;
  std::int64_t wall_ns;
};
static_assert(sizeof(SlotHeader) == kSlotHeader);

std::uint32_t slot_checksum(const unsigned char* slot, std::size_t payload_size) {
  return base::crc32_update(0, slot + sizeof(std::uint32_t),
                            kSlotHeader - sizeof(std::uint32_t) + payload_size);
}

}  // namespace

bool SolutionJournal::encode(const messages::AttitudeMsg& a, unsigned char* out, std::size_t size,
                             std::size_t& used) {
  PayloadWriter w(out, size);
  w.put(std::string_view(a.tool_id));
  w.put(a.sequence);
  w.put(a.t_sample_ns);
  for (double value : {a.inclination_deg, a.azimuth_magnetic_deg, a.azimuth_true_deg,
                       a.azimuth_grid_deg, a.toolface_deg, a.gravity_toolface_deg,
                       a.magnetic_toolface_deg, a.total_field_nT, a.total_gravity_g, a.dip_deg}) {
    w.put(value);
  }
  w.put(a.toolface_kind);
  w.put(a.qc);
  w.put(std::string_view(a.model));
  w.put(std::string_view(a.reference_source));
  used = w.used();
  return w.ok();
}

bool SolutionJournal::decode(const unsigned char* in, std::size_t size, messages::AttitudeMsg& a) {
  PayloadReader r(in, size);
  r.get(a.tool_id);
  r.get(a.sequence);
  r.get(a.t_sample_ns);
  for (double* value :
       {&a.inclination_deg, &a.azimuth_magnetic_deg, &a.azimuth_true_deg, &a.azimuth_grid_deg,
        &a.toolface_deg, &a.gravity_toolface_deg, &a.magnetic_toolface_deg, &a.total_field_nT,
        &a.total_gravity_g, &a.dip_deg}) {
    r.get(*value);
  }
  r.get(a.toolface_kind);
  r.get(a.qc);
  r.get(a.model);
  r.get(a.reference_source);
  return r.done();
}

base::Result<std::unique_ptr<SolutionJournal>> SolutionJournal::open(
    const std::string& path, std::size_t capacity, std::chrono::nanoseconds max_age,
    std::int64_t now_wall_ns, Recovery& recovery) {
  recovery = {};
  if (capacity < kMinCapacity || capacity > kMaxCapacity) {
    return base::Status{base::StatusCode::kInvalidArgument,
                        "solution journal " + path + ": " + std::to_string(capacity) +
                            " slots; from " + std::to_string(kMinCapacity) + " to " +
                            std::to_string(kMaxCapacity)};
  }
  const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0640);
  if (fd < 0) return io_error(path, "cannot open", errno);
  // From here on, every failure closes fd (which also drops the lock).
  const auto fail = [fd](base::Status status) -> base::Result<std::unique_ptr<SolutionJournal>> {
    ::close(fd);
    return status;
  };
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    if (errno == EWOULDBLOCK) {
      return fail({base::StatusCode::kIoError,
                   "solution journal " + path +
                       ": in use by another process (each solver needs a journal of its own)"});
    }
    return fail(io_error(path, "cannot lock", errno));
  }
  struct stat st {};
  if (::fstat(fd, &st) != 0) return fail(io_error(path, "cannot stat", errno));
  if (!S_ISREG(st.st_mode)) return fail(not_a_journal(path, "not a regular file"));

  // What the file says it is: nothing yet (new, or a creation cut short), or a journal.
  std::array<unsigned char, kHeaderSize> block{};
  const std::size_t size = static_cast<std::size_t>(st.st_size);
  const std::size_t head = std::min(size, kHeaderSize);
  if (head > 0 && ::pread(fd, block.data(), head, 0) != static_cast<ssize_t>(head)) {
    return fail(io_error(path, "cannot read its header", errno));
  }
  std::size_t file_capacity = 0;
  if (!all_zero(block.data(), head)) {
    Header header{};
    if (size < sizeof header) return fail(not_a_journal(path, "too short for a journal"));
    std::memcpy(&header, block.data(), sizeof header);
    if (header.magic != kMagic) return fail(not_a_journal(path, "not a solution journal"));
    if (header.byte_order != kByteOrderMark) {
      return fail(not_a_journal(path, "written on a host of the other byte order"));
    }
    if (header.checksum != header_checksum(header)) {
      return fail(not_a_journal(path, "its header is damaged (checksum)"));
    }
    if (header.version != kVersion || header.slot_size != kSlotSize) {
      return fail(not_a_journal(path, "version " + std::to_string(header.version) +
                                          " with slots of " + std::to_string(header.slot_size) +
                                          " bytes; this solver writes version " +
                                          std::to_string(kVersion)));
    }
    if (header.capacity < kMinCapacity || header.capacity > kMaxCapacity ||
        size < file_size(header.capacity)) {
      return fail(not_a_journal(path, "shorter than its header says (" + std::to_string(size) +
                                          " bytes for " + std::to_string(header.capacity) +
                                          " slots)"));
    }
    file_capacity = header.capacity;
  }

  std::uint64_t newest = 0;
  if (file_capacity > 0) {
    void* mapped = ::mmap(nullptr, file_size(file_capacity), PROT_READ, MAP_SHARED, fd, 0);
    if (mapped == MAP_FAILED) return fail(io_error(path, "cannot map", errno));
    const auto* slots = static_cast<const unsigned char*>(mapped) + kHeaderSize;
    std::vector<std::pair<std::uint64_t, messages::AttitudeMsg>> kept;
    const std::int64_t oldest_ns = now_wall_ns - max_age.count();
    for (std::size_t i = 0; i < file_capacity; ++i) {
      const unsigned char* slot = slots + i * kSlotSize;
      SlotHeader h{};
      std::memcpy(&h, slot, sizeof h);
      if (all_zero(slot, kSlotSize)) continue;  // never written
      messages::AttitudeMsg solution;
      const bool intact = h.payload_size <= kPayloadMax && h.ordinal != 0 &&
                          h.ordinal % file_capacity == i &&
                          h.checksum == slot_checksum(slot, h.payload_size) &&
                          decode(slot + kSlotHeader, h.payload_size, solution);
      if (!intact) {
        ++recovery.cut;
        continue;
      }
      newest = std::max(newest, h.ordinal);
      if (h.wall_ns < oldest_ns) {
        ++recovery.expired;
        continue;
      }
      kept.emplace_back(h.ordinal, std::move(solution));
    }
    ::munmap(mapped, file_size(file_capacity));
    std::sort(kept.begin(), kept.end(),
              [](const auto& a, const auto& b) { return a.first < b.first; });
    recovery.solutions.reserve(kept.size());
    for (auto& [ordinal, solution] : kept) recovery.solutions.push_back(std::move(solution));
  }
  if (file_capacity != capacity) {
    recovery.resized = file_capacity != 0;
    if (base::Status made = initialise(fd, path, capacity); !made.ok()) return fail(made);
  }

  void* mapped = ::mmap(nullptr, file_size(capacity), PROT_READ | PROT_WRITE, MAP_SHARED, fd, 0);
  if (mapped == MAP_FAILED) return fail(io_error(path, "cannot map", errno));
  return std::unique_ptr<SolutionJournal>(
      new SolutionJournal(path, fd, static_cast<unsigned char*>(mapped), capacity, newest + 1));
}

SolutionJournal::SolutionJournal(std::string path, int fd, unsigned char* map, std::size_t capacity,
                                 std::uint64_t next_ordinal)
    : path_(std::move(path)),
      fd_(fd),
      map_(map),
      capacity_(capacity),
      next_ordinal_(next_ordinal) {}

SolutionJournal::~SolutionJournal() {
  ::munmap(map_, file_size(capacity_));
  ::close(fd_);
}

bool SolutionJournal::append(const messages::AttitudeMsg& solution, std::int64_t wall_ns) {
  std::array<unsigned char, kSlotSize> slot{};
  std::size_t used = 0;
  if (!encode(solution, slot.data() + kSlotHeader, kPayloadMax, used)) return false;
  const std::uint64_t ordinal = next_ordinal_++;
  SlotHeader h{0, static_cast<std::uint32_t>(used), ordinal, wall_ns};
  std::memcpy(slot.data(), &h, sizeof h);
  h.checksum = slot_checksum(slot.data(), used);
  std::memcpy(slot.data(), &h.checksum, sizeof h.checksum);
  // One copy into the mapped page: once it is done, the kernel has the solution.
  std::memcpy(map_ + kHeaderSize + (ordinal % capacity_) * kSlotSize, slot.data(), kSlotSize);
  return true;
}

}  // namespace mwd::solver
