// The rig secured (docs/SECURITY.md) as real processes: acquisition, solver and gateway each
// with its own identity from mwd-pki, on a private domain, the line on a pty, the log store on
// disk. A participant without security and the secured ones do not see each other; a service
// whose files are not right does not start, and says why.
#include <fstream>
#include <iostream>
#include <set>

#include <cstring>

#include "packet_capture.hpp"
#include "secure_rig_fixture.hpp"

namespace mwd::test {
namespace {

using namespace std::chrono_literals;

TEST_F(SecureRigTest, secured_rig_frames_and_logs_every_solution) {
  // GIVEN acquisition, solver and gateway secured, each as itself
  LegacyLine line;
  ASSERT_TRUE(line.ok());
  write_file("scenario.yaml", noise_free_scenario(one_tool("tool-1", 30.0)));
  // The gateway takes its security from its config file's bus section.
  write_file("gateway.yaml", gateway_config("\n  security: {dir: " + SharedPki::dir() + "}"));
  auto& gateway = start("gateway", "mwd-gateway",
                        {"--config", path("gateway.yaml"), "--device", line.device(), "--tool-id",
                         "tool-1", "--log-store", path("log.sqlite")});
  auto& solver =
      start_secure("solver", "mwd-solver", {"--ref-field-nt", "50000", "--ref-dip-deg", "60"});
  // WHEN the acquisition publishes until the line has framed 5 of its live attitudes
  const std::set<std::uint64_t> published =
      publish_until_framed(line, 5, "tool-1", {"--scenario", path("scenario.yaml")});
  ASSERT_FALSE(published.empty());
  // THEN the log store holds every solution, with the true inclination, and the line framed
  ASSERT_TRUE(eventually([&] { return log_count("log.sqlite") >= published.size(); }, 30s, 200ms))
      << "log holds " << log_count("log.sqlite") << " of " << published.size() << "\n"
      << gateway.err() << solver.err();
  EXPECT_EQ(gateway.stop(), 0) << gateway.err();
  EXPECT_EQ(solver.stop(), 0) << solver.err();
  EXPECT_EQ(solver_counts(solver),
            "stopped: " + std::to_string(published.size()) + " samples received");
  auto store = open_log("log.sqlite");
  ASSERT_TRUE(store);
  auto rows = store->query({});
  ASSERT_TRUE(rows.ok()) << rows.status().message();
  ASSERT_EQ(rows->size(), published.size());
  std::set<std::uint64_t> sequences;
  for (const auto& row : *rows) {
    sequences.insert(row.attitude.sequence);
    EXPECT_NEAR(row.attitude.inclination_deg, 30.0, 2e-6);
    EXPECT_NEAR(row.attitude.azimuth_magnetic_deg, 120.0, 2e-6);
  }
  EXPECT_EQ(sequences, published);
  EXPECT_EQ(line.stats().bad_bytes, 0u);
  for (const auto& frame : line.frames()) EXPECT_NEAR(frame.inclination_deg, 30.0, 0.0501);
}

TEST_F(SecureRigTest, secured_and_unsecured_participants_do_not_see_each_other) {
  // GIVEN a secured acquisition and solver (tool-1), and on the same domain an unsecured
  // acquisition, solver and gateway logging (tool-2)
  LegacyLine line;
  ASSERT_TRUE(line.ok());
  write_file("secured.yaml", noise_free_scenario(one_tool("tool-1", 30.0)));
  write_file("plain.yaml", noise_free_scenario(one_tool("tool-2", 60.0)));
  write_file("gateway.yaml", gateway_config(""));
  auto& gateway = start("gateway", "mwd-gateway",
                        {"--config", path("gateway.yaml"), "--device", line.device(), "--tool-id",
                         "tool-2", "--log-store", path("log.sqlite")});
  auto& plain_solver =
      start("plain-solver", "mwd-solver", {"--ref-field-nt", "50000", "--ref-dip-deg", "60"});
  auto& secured_solver = start_secure("secured-solver", "mwd-solver",
                                      {"--ref-field-nt", "50000", "--ref-dip-deg", "60"});
  std::this_thread::sleep_for(1500ms);
  // WHEN each acquisition publishes 100 samples (each waits for a reader it can match)
  auto& secured = start_secure(
      "secured-acquisition", "mwd-acquisition",
      {"--scenario", path("secured.yaml"), "--count", "100", "--wait-for-readers-s", "20"});
  auto& plain =
      start("plain-acquisition", "mwd-acquisition",
            {"--scenario", path("plain.yaml"), "--count", "100", "--wait-for-readers-s", "20"});
  ASSERT_EQ(secured.wait_for_exit(60s), 0) << secured.err();
  ASSERT_EQ(plain.wait_for_exit(60s), 0) << plain.err();
  ASSERT_TRUE(eventually([&] { return log_count("log.sqlite", "tool-2") >= 100; }, 30s, 200ms))
      << gateway.err() << plain_solver.err();
  EXPECT_EQ(plain_solver.stop(), 0);
  EXPECT_EQ(secured_solver.stop(), 0);
  EXPECT_EQ(gateway.stop(), 0);
  // THEN each solver got its own world's 100 samples, none of the other's
  EXPECT_EQ(solver_counts(secured_solver), "stopped: 100 samples received") << secured_solver.err();
  EXPECT_EQ(solver_counts(plain_solver), "stopped: 100 samples received") << plain_solver.err();
  // AND the unsecured log store holds no solution of the secured tool
  EXPECT_EQ(log_count("log.sqlite", "tool-1"), 0u);
  EXPECT_EQ(log_count("log.sqlite", "tool-2"), 100u);
}

TEST_F(SecureRigTest, a_secured_rig_records_and_replays) {
  // GIVEN a secured recorder and a secured acquisition publishing 50 samples
  write_file("scenario.yaml", noise_free_scenario(one_tool("tool-1", 30.0)));
  auto& recorder = start_secure("record", "mwd-record",
                                {"--output", path("rig.mcap"), "--topic", "mwd/raw_sample"});
  auto& acquisition = start_secure(
      "acquisition", "mwd-acquisition",
      {"--scenario", path("scenario.yaml"), "--count", "50", "--wait-for-readers-s", "20"});
  ASSERT_EQ(acquisition.wait_for_exit(60s), 0) << acquisition.err();
  ASSERT_EQ(recorder.stop(), 0) << recorder.err();
  // WHEN the recording is replayed, secured, to a secured solver
  auto& solver =
      start_secure("solver", "mwd-solver", {"--ref-field-nt", "50000", "--ref-dip-deg", "60"});
  auto& replay = start_secure("replay", "mwd-replay",
                              {path("rig.mcap"), "--as-fast-as-possible", "--wait-for-readers-s",
                               "20", "--ack-timeout-s", "10"});
  ASSERT_EQ(replay.wait_for_exit(60s), 0) << replay.err();
  // THEN the solver gets the 50 recorded samples
  EXPECT_EQ(solver.stop(), 0);
  EXPECT_EQ(solver_counts(solver), "stopped: 50 samples received") << solver.err() << replay.err();
}

TEST_F(SecureRigTest, a_service_without_the_permission_cannot_publish_the_topic) {
  // GIVEN the acquisition holding the gateway's identity (which may not publish raw samples)
  const std::string pki = path("pki");
  ASSERT_TRUE(copy_pki(pki));
  std::filesystem::remove_all(pki + "/mwd-acquisition");
  std::filesystem::copy(pki + "/mwd-gateway", pki + "/mwd-acquisition");
  write_file("scenario.yaml", noise_free_scenario(one_tool("tool-1", 30.0)));
  // WHEN it starts
  auto& acquisition = start_secure("acquisition", "mwd-acquisition",
                                   {"--scenario", path("scenario.yaml"), "--count", "10"}, pki);
  const auto status = acquisition.wait_for_exit(30s);
  // THEN Fast DDS refuses its raw sample writer and it does not run
  ASSERT_TRUE(status.has_value());
  EXPECT_NE(*status, 0);
  EXPECT_NE(acquisition.err().find("refused a writer of mwd/raw_sample"), std::string::npos)
      << acquisition.err();
}

TEST_F(SecureRigTest, a_key_others_can_read_is_refused_with_the_reason) {
  const std::string pki = path("pki");
  ASSERT_TRUE(copy_pki(pki));
  std::filesystem::permissions(pki + "/mwd-solver/key.pem", std::filesystem::perms::others_read,
                               std::filesystem::perm_options::add);
  const auto [status, log] = refused_solver(pki);
  EXPECT_EQ(status, std::optional<int>(3)) << log;
  EXPECT_NE(log.find("private key '" + pki +
                     "/mwd-solver/key.pem' is accessible by its group or others (mode 0604)"),
            std::string::npos)
      << log;
}

TEST_F(SecureRigTest, a_missing_identity_file_is_refused_with_the_reason) {
  const std::string pki = path("pki");
  ASSERT_TRUE(copy_pki(pki));
  std::filesystem::remove(pki + "/mwd-solver/cert.pem");
  const auto [status, log] = refused_solver(pki);
  EXPECT_EQ(status, std::optional<int>(3)) << log;
  EXPECT_NE(
      log.find("security: no identity certificate of mwd-solver '" + pki + "/mwd-solver/cert.pem'"),
      std::string::npos)
      << log;
}

TEST_F(SecureRigTest, permissions_signed_by_the_identity_ca_are_refused_with_the_reason) {
  // GIVEN the solver's permissions signed by the identity CA (CVE-2023-24010's confusion)
  const std::string pki = path("pki");
  ASSERT_TRUE(copy_pki(pki));
  const RunResult signed_doc =
      run({on_path("openssl"), "smime", "-sign", "-in", pki + "/mwd-solver/permissions.xml",
           "-text", "-out", pki + "/mwd-solver/permissions.p7s", "-signer",
           pki + "/identity_ca.pem", "-inkey", pki + "/private/identity_ca.key"});
  ASSERT_EQ(signed_doc.status, 0) << signed_doc.err;
  const auto [status, log] = refused_solver(pki);
  EXPECT_EQ(status, std::optional<int>(3)) << log;
  EXPECT_NE(log.find("permissions document '" + pki +
                     "/mwd-solver/permissions.p7s' is not signed by the permissions CA"),
            std::string::npos)
      << log;
}

TEST_F(SecureRigTest, permissions_a_participant_signed_itself_are_refused_even_with_one_ca) {
  // GIVEN the unsafe one-CA setup (the identity CA as permissions CA too, the governance signed
  // by it) and the solver's permissions signed by the solver's own identity: the certificate
  // chains to the CA (CVE-2023-24010, which Debian's Fast DDS 2.9.1 may still accept)
  const std::string pki = path("pki");
  ASSERT_TRUE(copy_pki(pki));
  std::filesystem::copy_file(pki + "/identity_ca.pem", pki + "/permissions_ca.pem",
                             std::filesystem::copy_options::overwrite_existing);
  const std::string openssl = on_path("openssl");
  const RunResult governance =
      run({openssl, "smime", "-sign", "-in", pki + "/governance.xml", "-text", "-out",
           pki + "/governance.p7s", "-signer", pki + "/identity_ca.pem", "-inkey",
           pki + "/private/identity_ca.key"});
  ASSERT_EQ(governance.status, 0) << governance.err;
  const RunResult own = run({openssl, "smime", "-sign", "-in", pki + "/mwd-solver/permissions.xml",
                             "-text", "-out", pki + "/mwd-solver/permissions.p7s", "-signer",
                             pki + "/mwd-solver/cert.pem", "-inkey", pki + "/mwd-solver/key.pem"});
  ASSERT_EQ(own.status, 0) << own.err;
  // (openssl's own default check accepts it: the signer chains to the CA)
  EXPECT_EQ(run({openssl, "smime", "-verify", "-in", pki + "/mwd-solver/permissions.p7s", "-CAfile",
                 pki + "/permissions_ca.pem", "-out", "/dev/null", "-purpose", "any"})
                .status,
            0);
  // THEN the solver refuses its permissions: only the CA's own signature counts
  const auto [status, log] = refused_solver(pki);
  EXPECT_EQ(status, std::optional<int>(3)) << log;
  EXPECT_NE(log.find("permissions document '" + pki +
                     "/mwd-solver/permissions.p7s' is not signed by the permissions CA"),
            std::string::npos)
      << log;
}

TEST_F(SecureRigTest, a_tampered_governance_is_refused_with_the_reason) {
  // GIVEN the signed governance with RTPS protection turned off after signing
  const std::string pki = path("pki");
  ASSERT_TRUE(copy_pki(pki));
  std::string text = ChildProcess::read_file(pki + "/governance.p7s");
  const std::string on = "<rtps_protection_kind>ENCRYPT<", off = "<rtps_protection_kind>NONE<";
  const auto at = text.find(on);
  ASSERT_NE(at, std::string::npos);
  text.replace(at, on.size(), off);
  std::ofstream(pki + "/governance.p7s", std::ios::trunc) << text;
  const auto [status, log] = refused_solver(pki);
  EXPECT_EQ(status, std::optional<int>(3)) << log;
  EXPECT_NE(log.find("governance document '" + pki +
                     "/governance.p7s' is not signed by the permissions CA"),
            std::string::npos)
      << log;
}

TEST_F(SecureRigTest, an_identity_of_another_ca_is_refused_with_the_reason) {
  // GIVEN the solver's certificate replaced by one of a foreign PKI (same name, other CA)
  const std::string pki = path("pki");
  ASSERT_TRUE(copy_pki(pki));
  const std::string openssl = on_path("openssl");
  const std::string key = path("foreign.key"), cert = path("foreign.pem");
  ASSERT_EQ(run({openssl, "genpkey", "-algorithm", "EC", "-pkeyopt", "ec_paramgen_curve:P-256",
                 "-out", key})
                .status,
            0);
  ASSERT_EQ(run({openssl, "req", "-new", "-x509", "-key", key, "-out", cert, "-days", "30", "-subj",
                 "/CN=mwd-solver"})
                .status,
            0);
  std::filesystem::copy_file(cert, pki + "/mwd-solver/cert.pem",
                             std::filesystem::copy_options::overwrite_existing);
  std::filesystem::copy_file(key, pki + "/mwd-solver/key.pem",
                             std::filesystem::copy_options::overwrite_existing);
  std::filesystem::permissions(
      pki + "/mwd-solver/key.pem",
      std::filesystem::perms::owner_read | std::filesystem::perms::owner_write);
  const auto [status, log] = refused_solver(pki);
  EXPECT_EQ(status, std::optional<int>(3)) << log;
  EXPECT_NE(log.find("identity certificate '" + pki +
                     "/mwd-solver/cert.pem' does not verify against '" + pki + "/identity_ca.pem'"),
            std::string::npos)
      << log;
}

class CaptureTest : public SecureRigTest {
 protected:
  struct Seen {
    std::size_t datagrams = 0, with_tool_id = 0, with_attitude_value = 0;
    std::size_t logged = 0;
    std::string error;
  };
  // Runs gateway, solver and acquisition (50 samples of tool kTool) on this test's domain,
  // secured or not, capturing the domain's traffic on lo; then looks for the tool id and the
  // logged attitude values in what was captured.
  Seen run_captured(bool secured, const std::string& label) {
    Seen seen;
    PacketCapture capture(domain_id_);
    if (!capture.error().empty()) {
      seen.error = capture.error();
      return seen;
    }
    LegacyLine line;
    write_file(label + ".yaml", noise_free_scenario(one_tool(kTool, 30.0)));
    write_file(label + "-gateway.yaml",
               gateway_config(secured ? "\n  security: {dir: " + SharedPki::dir() + "}" : ""));
    const std::string log = label + ".sqlite";
    const auto with = [&](std::vector<std::string> args) {
      if (secured) args.insert(args.begin(), {"--security-dir", SharedPki::dir()});
      return args;
    };
    auto& gateway = start(label + "-gateway", "mwd-gateway",
                          {"--config", path(label + "-gateway.yaml"), "--device", line.device(),
                           "--tool-id", kTool, "--log-store", path(log)});
    auto& solver = start(label + "-solver", "mwd-solver",
                         with({"--ref-field-nt", "50000", "--ref-dip-deg", "60"}));
    auto& acquisition = start(
        label + "-acquisition", "mwd-acquisition",
        with({"--scenario", path(label + ".yaml"), "--count", "50", "--wait-for-readers-s", "20"}));
    if (acquisition.wait_for_exit(60s) != std::optional<int>(0)) {
      seen.error = "acquisition failed: " + acquisition.err();
      return seen;
    }
    (void)eventually([&] { return log_count(log) >= 50; }, 30s, 200ms);
    (void)gateway.stop();
    (void)solver.stop();
    capture.stop();
    seen.logged = log_count(log);
    seen.datagrams = capture.datagrams();
    seen.with_tool_id = capture.count(kTool);
    auto store = open_log(log);
    if (!store) {
      seen.error = "cannot open " + log;
      return seen;
    }
    auto rows = store->query({});
    if (!rows.ok()) {
      seen.error = "cannot read " + log + ": " + rows.status().message();
      return seen;
    }
    for (const auto& row : *rows) {
      for (double value : {row.attitude.inclination_deg, row.attitude.azimuth_magnetic_deg,
                           row.attitude.toolface_deg}) {
        if (distinctive(value)) seen.with_attitude_value += capture.count(bytes_of(value));
      }
    }
    return seen;
  }
  static constexpr const char* kTool = "tool-cleartext-7";
};

TEST_F(CaptureTest, the_secured_rig_shows_no_tool_id_or_attitude_value_in_clear) {
  // GIVEN the rig run plain, its traffic captured on lo: the tool id and the logged attitude
  // values are in the datagrams (the capture and the search work)
  const Seen plain = run_captured(false, "plain");
  ASSERT_TRUE(plain.error.empty()) << plain.error;
  ASSERT_EQ(plain.logged, 50u);
  EXPECT_GT(plain.with_tool_id, 0u);
  EXPECT_GT(plain.with_attitude_value, 0u);
  // WHEN the same rig runs secured
  const Seen secured = run_captured(true, "secured");
  ASSERT_TRUE(secured.error.empty()) << secured.error;
  for (const auto& [name, run] : {std::pair{"plain", plain}, std::pair{"secured", secured}}) {
    std::cout << name << ": " << run.datagrams << " datagrams, " << run.with_tool_id
              << " with the tool id, " << run.with_attitude_value
              << " hits of a logged attitude value\n";
  }
  // THEN it logs the same, over datagrams that hold neither the tool id nor any attitude value
  ASSERT_EQ(secured.logged, 50u);
  EXPECT_GT(secured.datagrams, 50u);
  EXPECT_EQ(secured.with_tool_id, 0u);
  EXPECT_EQ(secured.with_attitude_value, 0u);
}

}  // namespace
}  // namespace mwd::test
