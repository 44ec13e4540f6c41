// SolutionJournal on real files: what it reads back after a stop, a SIGKILL in the middle of
// appends, a cut slot, a resize; what it refuses (a file that is not a journal, a second owner).
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "mwd/solver/solution_journal.hpp"

namespace {

using mwd::messages::AttitudeMsg;
using mwd::solver::SolutionJournal;
using namespace std::chrono_literals;

constexpr std::int64_t kNow = 1'800'000'000'000'000'000;  // 2027
constexpr auto kMaxAge = std::chrono::minutes(10);

AttitudeMsg solution(const std::string& tool, std::uint64_t sequence) {
  AttitudeMsg a;
  a.tool_id = tool;
  a.sequence = sequence;
  a.t_sample_ns = 1'700'000'000'000'000'000 + static_cast<std::int64_t>(sequence) * 10'000'000;
  a.inclination_deg = 30.0 + 1e-9 * static_cast<double>(sequence);
  a.azimuth_magnetic_deg = 123.456789012345;
  a.azimuth_true_deg = 125.5;
  a.azimuth_grid_deg = -0.0;
  a.toolface_deg = std::numeric_limits<double>::quiet_NaN();
  a.toolface_kind = static_cast<std::uint8_t>(sequence % 2);
  a.gravity_toolface_deg = 359.999999;
  a.magnetic_toolface_deg = std::numeric_limits<double>::infinity();
  a.total_field_nT = 50000.25;
  a.total_gravity_g = 1.0000001;
  a.dip_deg = 60.0;
  a.qc = 0x80000001u;
  a.model = "paper-corrected";
  a.reference_source = "wmm2025";
  return a;
}

// Bit for bit: NaN equals NaN, -0 is not +0.
bool same_bits(double a, double b) {
  std::uint64_t bits_a = 0, bits_b = 0;
  std::memcpy(&bits_a, &a, sizeof a);
  std::memcpy(&bits_b, &b, sizeof b);
  return bits_a == bits_b;
}

void expect_same(const AttitudeMsg& a, const AttitudeMsg& b) {
  EXPECT_EQ(a.tool_id, b.tool_id);
  EXPECT_EQ(a.sequence, b.sequence);
  EXPECT_EQ(a.t_sample_ns, b.t_sample_ns);
  const double AttitudeMsg::*angles[] = {
      &AttitudeMsg::inclination_deg,       &AttitudeMsg::azimuth_magnetic_deg,
      &AttitudeMsg::azimuth_true_deg,      &AttitudeMsg::azimuth_grid_deg,
      &AttitudeMsg::toolface_deg,          &AttitudeMsg::gravity_toolface_deg,
      &AttitudeMsg::magnetic_toolface_deg, &AttitudeMsg::total_field_nT,
      &AttitudeMsg::total_gravity_g,       &AttitudeMsg::dip_deg};
  for (auto field : angles)
    EXPECT_TRUE(same_bits(a.*field, b.*field)) << a.*field << " " << b.*field;
  EXPECT_EQ(a.toolface_kind, b.toolface_kind);
  EXPECT_EQ(a.qc, b.qc);
  EXPECT_EQ(a.model, b.model);
  EXPECT_EQ(a.reference_source, b.reference_source);
}

std::string read_all(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

class SolutionJournalTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("mwd-journal-" + std::to_string(::getpid()) + "-" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
    path_ = (dir_ / "solver.journal").string();
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  std::unique_ptr<SolutionJournal> open(std::size_t capacity, SolutionJournal::Recovery& recovery,
                                        std::int64_t now = kNow) {
    auto journal = SolutionJournal::open(path_, capacity, kMaxAge, now, recovery);
    EXPECT_TRUE(journal.ok()) << journal.status().message();
    return journal.ok() ? std::move(journal).value() : nullptr;
  }

  std::filesystem::path dir_;
  std::string path_;
};

TEST_F(SolutionJournalTest, what_was_appended_is_read_back_bit_for_bit_in_order) {
  // GIVEN a new journal that two tools' solutions are appended to
  SolutionJournal::Recovery recovery;
  auto journal = open(64, recovery);
  ASSERT_NE(journal, nullptr);
  EXPECT_TRUE(recovery.solutions.empty());
  EXPECT_EQ(std::filesystem::file_size(path_),
            SolutionJournal::kHeaderSize + 64 * SolutionJournal::kSlotSize);  // reserved at once
  std::vector<AttitudeMsg> appended;
  for (std::uint64_t i = 0; i < 40; ++i) {
    appended.push_back(solution(i % 2 ? "tool-b" : std::string(64, 'x'), i));
    ASSERT_TRUE(journal->append(appended.back(), kNow - 1000 + static_cast<std::int64_t>(i)));
  }
  journal.reset();
  // WHEN it is opened again
  journal = open(64, recovery);
  ASSERT_NE(journal, nullptr);
  // THEN every solution comes back, oldest first, with every field as it was
  ASSERT_EQ(recovery.solutions.size(), appended.size());
  for (std::size_t i = 0; i < appended.size(); ++i) expect_same(recovery.solutions[i], appended[i]);
  EXPECT_EQ(recovery.cut, 0u);
  EXPECT_EQ(recovery.expired, 0u);
  EXPECT_FALSE(recovery.resized);
  // AND appends go on after the newest
  EXPECT_EQ(journal->next_ordinal(), 41u);
}

TEST_F(SolutionJournalTest, the_ring_keeps_the_newest_capacity_solutions_across_reopenings) {
  SolutionJournal::Recovery recovery;
  std::uint64_t sequence = 0;
  // GIVEN a journal of 16 slots appended 3.5 times round, reopened in between
  for (int round = 0; round < 7; ++round) {
    auto journal = open(16, recovery);
    ASSERT_NE(journal, nullptr);
    for (int i = 0; i < 8; ++i) ASSERT_TRUE(journal->append(solution("tool-1", sequence++), kNow));
  }
  // THEN the newest 16 come back, in order
  auto journal = open(16, recovery);
  ASSERT_NE(journal, nullptr);
  ASSERT_EQ(recovery.solutions.size(), 16u);
  for (std::size_t i = 0; i < 16; ++i) EXPECT_EQ(recovery.solutions[i].sequence, 56 - 16 + i);
}

TEST_F(SolutionJournalTest, a_slot_cut_short_is_counted_and_never_read_as_a_solution) {
  SolutionJournal::Recovery recovery;
  {
    auto journal = open(16, recovery);
    ASSERT_NE(journal, nullptr);
    for (std::uint64_t i = 0; i < 10; ++i) ASSERT_TRUE(journal->append(solution("t", i), kNow));
  }
  // GIVEN the slot of sequence 4 (ordinal 5) half overwritten, as a kill in its copy leaves it
  {
    std::fstream file(path_, std::ios::in | std::ios::out | std::ios::binary);
    file.seekp(static_cast<std::streamoff>(SolutionJournal::kHeaderSize +
                                           5 * SolutionJournal::kSlotSize + 100));
    const std::string garbage(20, '\x5a');
    file.write(garbage.data(), static_cast<std::streamsize>(garbage.size()));
  }
  // WHEN opened, THEN that one is counted as cut and the nine others come back
  auto journal = open(16, recovery);
  ASSERT_NE(journal, nullptr);
  EXPECT_EQ(recovery.cut, 1u);
  ASSERT_EQ(recovery.solutions.size(), 9u);
  for (const AttitudeMsg& a : recovery.solutions) EXPECT_NE(a.sequence, 4u);
}

TEST_F(SolutionJournalTest, entries_older_than_the_age_limit_are_counted_not_read_back) {
  SolutionJournal::Recovery recovery;
  {
    auto journal = open(16, recovery);
    ASSERT_NE(journal, nullptr);
    const std::int64_t eleven_minutes = 660'000'000'000;
    ASSERT_TRUE(journal->append(solution("t", 0), kNow - eleven_minutes));
    ASSERT_TRUE(journal->append(solution("t", 1), kNow - eleven_minutes));
    ASSERT_TRUE(journal->append(solution("t", 2), kNow - 1'000'000'000));
  }
  auto journal = open(16, recovery);
  ASSERT_NE(journal, nullptr);
  EXPECT_EQ(recovery.expired, 2u);
  ASSERT_EQ(recovery.solutions.size(), 1u);
  EXPECT_EQ(recovery.solutions[0].sequence, 2u);
  EXPECT_EQ(journal->next_ordinal(), 4u);  // the expired still count for the numbering
}

TEST_F(SolutionJournalTest, a_file_that_is_not_a_journal_is_refused_and_left_as_it_is) {
  // GIVEN a log store where the journal was meant to be (a path typed wrong)
  std::string content = "SQLite format 3";
  content.push_back('\0');
  content += std::string(8000, 'q');
  { std::ofstream(path_, std::ios::binary) << content; }
  // WHEN opened as a journal, THEN a parse error names the file, and it is unchanged
  SolutionJournal::Recovery recovery;
  auto journal = SolutionJournal::open(path_, 64, kMaxAge, kNow, recovery);
  ASSERT_FALSE(journal.ok());
  EXPECT_EQ(journal.status().code(), mwd::base::StatusCode::kParseError);
  EXPECT_NE(journal.status().message().find(path_), std::string::npos);
  EXPECT_NE(journal.status().message().find("not a solution journal"), std::string::npos);
  EXPECT_EQ(read_all(path_), content);
  // AND a journal truncated below its slots is refused too
  std::filesystem::remove(path_);
  {
    auto made = open(32, recovery);
    ASSERT_NE(made, nullptr);
  }
  std::filesystem::resize_file(path_,
                               SolutionJournal::kHeaderSize + 31 * SolutionJournal::kSlotSize);
  journal = SolutionJournal::open(path_, 32, kMaxAge, kNow, recovery);
  ASSERT_FALSE(journal.ok());
  EXPECT_NE(journal.status().message().find("shorter than its header says"), std::string::npos)
      << journal.status().message();
  // AND a directory
  journal = SolutionJournal::open(dir_.string(), 32, kMaxAge, kNow, recovery);
  ASSERT_FALSE(journal.ok());
}

TEST_F(SolutionJournalTest, a_second_solver_on_the_same_file_is_refused) {
  SolutionJournal::Recovery recovery;
  auto first = open(16, recovery);
  ASSERT_NE(first, nullptr);
  ASSERT_TRUE(first->append(solution("t", 7), kNow));
  // GIVEN another process holding the journal
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    SolutionJournal::Recovery r;
    auto second = SolutionJournal::open(path_, 16, kMaxAge, kNow, r);
    const bool refused =
        !second.ok() && second.status().code() == mwd::base::StatusCode::kIoError &&
        second.status().message().find("in use by another process") != std::string::npos;
    ::_exit(refused ? 0 : 1);
  }
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0) << "the second open was not refused as in use";
  // AND once the first is closed, the next one has it, with what the first wrote
  first.reset();
  auto next = open(16, recovery);
  ASSERT_NE(next, nullptr);
  ASSERT_EQ(recovery.solutions.size(), 1u);
  EXPECT_EQ(recovery.solutions[0].sequence, 7u);
}

TEST_F(SolutionJournalTest, a_creation_cut_short_and_a_new_size_make_the_file_anew) {
  SolutionJournal::Recovery recovery;
  // GIVEN a file reserved but without its header yet (a kill during the creation)
  { std::ofstream create(path_); }
  std::filesystem::resize_file(path_,
                               SolutionJournal::kHeaderSize + 8 * SolutionJournal::kSlotSize);
  {
    auto journal = open(16, recovery);
    ASSERT_NE(journal, nullptr);
    EXPECT_TRUE(recovery.solutions.empty());
    EXPECT_FALSE(recovery.resized);
    for (std::uint64_t i = 0; i < 20; ++i) ASSERT_TRUE(journal->append(solution("t", i), kNow));
  }
  // WHEN opened with more slots
  auto journal = open(32, recovery);
  ASSERT_NE(journal, nullptr);
  // THEN what it held comes back, and the file has the new size and goes on numbering
  EXPECT_TRUE(recovery.resized);
  ASSERT_EQ(recovery.solutions.size(), 16u);
  EXPECT_EQ(recovery.solutions.front().sequence, 4u);
  EXPECT_EQ(recovery.solutions.back().sequence, 19u);
  EXPECT_EQ(std::filesystem::file_size(path_),
            SolutionJournal::kHeaderSize + 32 * SolutionJournal::kSlotSize);
  EXPECT_EQ(journal->next_ordinal(), 21u);
}

TEST_F(SolutionJournalTest, a_solution_too_long_for_a_slot_is_refused_and_nothing_else_changes) {
  SolutionJournal::Recovery recovery;
  auto journal = open(16, recovery);
  ASSERT_NE(journal, nullptr);
  ASSERT_TRUE(journal->append(solution("t", 1), kNow));
  AttitudeMsg wide = solution(std::string(64, 't'), 2);
  wide.model = std::string(100, 'm');
  wide.reference_source = std::string(100, 'r');
  EXPECT_FALSE(journal->append(wide, kNow));
  EXPECT_EQ(journal->next_ordinal(), 2u);
  journal.reset();
  journal = open(16, recovery);
  ASSERT_EQ(recovery.solutions.size(), 1u);
  EXPECT_EQ(recovery.solutions[0].sequence, 1u);
}

TEST_F(SolutionJournalTest, a_bad_slot_count_is_refused) {
  SolutionJournal::Recovery recovery;
  for (std::size_t capacity :
       {std::size_t{0}, SolutionJournal::kMinCapacity - 1, SolutionJournal::kMaxCapacity + 1}) {
    auto journal = SolutionJournal::open(path_, capacity, kMaxAge, kNow, recovery);
    ASSERT_FALSE(journal.ok()) << capacity;
    EXPECT_EQ(journal.status().code(), mwd::base::StatusCode::kInvalidArgument);
  }
}

TEST_F(SolutionJournalTest, sigkill_while_appending_loses_nothing_appended_before_it) {
  // GIVEN a process appending solutions as fast as it can, numbered 0, 1, 2, ...; it reports
  // over a pipe each time it has appended another 1000
  std::mt19937 random(20261225);
  constexpr std::size_t kCapacity = 4096;
  for (int run = 0; run < 20; ++run) {
    std::filesystem::remove(path_);
    int pipe_fds[2];
    ASSERT_EQ(::pipe(pipe_fds), 0);
    const pid_t child = ::fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
      ::close(pipe_fds[0]);
      SolutionJournal::Recovery r;
      auto journal = SolutionJournal::open(path_, kCapacity, kMaxAge, kNow, r);
      if (!journal.ok()) ::_exit(2);
      for (std::uint64_t i = 0;; ++i) {
        if (!(*journal)->append(solution("tool-1", i), kNow)) ::_exit(3);
        if (i % 1000 == 999) {
          const std::uint64_t done = i + 1;
          if (::write(pipe_fds[1], &done, sizeof done) != sizeof done) ::_exit(4);
        }
      }
    }
    ::close(pipe_fds[1]);
    // WHEN it is killed with SIGKILL at a random moment after at least `reported` appends
    std::uint64_t reported = 0;
    const int reports = 5 + static_cast<int>(random() % 20);  // the ring gone round at least once
    for (int i = 0; i < reports; ++i) {
      ASSERT_EQ(::read(pipe_fds[0], &reported, sizeof reported),
                static_cast<ssize_t>(sizeof reported));
    }
    std::this_thread::sleep_for(std::chrono::microseconds(random() % 2000));
    ASSERT_EQ(::kill(child, SIGKILL), 0);
    int status = 0;
    ASSERT_EQ(::waitpid(child, &status, 0), child);
    ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL) << status;
    ::close(pipe_fds[0]);
    // THEN the journal gives a contiguous run of sequences up to the newest appended, every
    // slot full: the newest 4096, or 4095 when the kill cut the copy of the last one
    SolutionJournal::Recovery recovery;
    auto journal = open(kCapacity, recovery);
    ASSERT_NE(journal, nullptr);
    ASSERT_LE(recovery.cut, 1u) << "run " << run;
    ASSERT_EQ(recovery.solutions.size() + recovery.cut, kCapacity) << "run " << run;
    const std::uint64_t newest = recovery.solutions.back().sequence;
    EXPECT_GE(newest + 1, reported) << "run " << run << ": appends reported are missing";
    for (std::size_t i = 0; i < recovery.solutions.size(); ++i) {
      ASSERT_EQ(recovery.solutions[i].sequence, newest - (recovery.solutions.size() - 1) + i)
          << "run " << run;
      expect_same(recovery.solutions[i], solution("tool-1", recovery.solutions[i].sequence));
    }
    EXPECT_EQ(journal->next_ordinal(), newest + 2);
  }
}

}  // namespace
