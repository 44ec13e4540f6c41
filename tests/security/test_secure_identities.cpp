// Identities as an operator meets them: a certificate that has expired is refused with the
// reason; a service takes only its own identity, or its own on one host (NAME@HOST of mwd-pki
// issue), and a rig whose services hold per-host identities frames and logs as the plain one.
#include <set>

#include "secure_rig_fixture.hpp"

namespace mwd::test {
namespace {

using namespace std::chrono_literals;

TEST_F(SecureRigTest, an_expired_identity_certificate_is_refused_with_the_reason) {
  // GIVEN the solver's certificate re-issued by the identity CA for 2020-01-01..02
  const std::string pki = path("pki");
  ASSERT_TRUE(copy_pki(pki));
  ASSERT_EQ(expired::identity(pki, "mwd-solver", path("past")), "");
  // WHEN the solver starts with it
  const auto [status, log] = refused_solver(pki);
  // THEN it does not start, and says the certificate has expired
  EXPECT_EQ(status, std::optional<int>(3)) << log;
  EXPECT_NE(log.find("identity certificate '" + pki + "/mwd-solver/cert.pem' does not verify " +
                     "against '" + pki + "/identity_ca.pem': certificate has expired"),
            std::string::npos)
      << log;
}

TEST_F(SecureRigTest, an_expired_identity_ca_is_refused_with_the_reason) {
  // GIVEN the identity CA re-issued (same key) for 2020-01-01..02, and the solver's certificate,
  // valid now, issued by it
  const std::string pki = path("pki");
  ASSERT_TRUE(copy_pki(pki));
  ASSERT_EQ(expired::ca(pki, "identity", path("past")), "");
  ASSERT_EQ(expired::reissue(pki, "mwd-solver", path("past")), "");
  const auto [status, log] = refused_solver(pki);
  EXPECT_EQ(status, std::optional<int>(3)) << log;
  EXPECT_NE(
      log.find("does not verify against '" + pki + "/identity_ca.pem': certificate has expired"),
      std::string::npos)
      << log;
}

TEST_F(SecureRigTest, a_service_takes_no_identity_but_its_own) {
  // GIVEN the solver told to be the gateway, by flag and by its config file
  auto& by_flag = start("by-flag", "mwd-solver",
                        {"--security-dir", SharedPki::dir(), "--security-identity", "mwd-gateway"});
  write_file("solver.yaml", "bus:\n  security: {dir: " + SharedPki::dir() +
                                ", identity: \"mwd-solver@../mwd-gateway\"}\n");
  auto& by_file = start("by-file", "mwd-solver", {"--config", path("solver.yaml")});
  // THEN neither starts (a usage error, exit 2), each naming the rule
  EXPECT_EQ(by_flag.wait_for_exit(30s), std::optional<int>(2)) << by_flag.err();
  EXPECT_NE(by_flag.err().find("security identity 'mwd-gateway' is not mwd-solver's"),
            std::string::npos)
      << by_flag.err();
  EXPECT_EQ(by_file.wait_for_exit(30s), std::optional<int>(2)) << by_file.err();
  EXPECT_NE(by_file.err().find("security identity 'mwd-solver@../mwd-gateway' is not mwd-solver's"),
            std::string::npos)
      << by_file.err();
}

TEST_F(SecureRigTest, a_rig_of_per_host_identities_frames_and_logs_every_solution) {
  // GIVEN each service's identity on its own host, issued by mwd-pki
  const std::string pki = path("pki");
  ASSERT_TRUE(copy_pki(pki));
  for (const char* name :
       {"mwd-acquisition@downhole", "mwd-solver@doghouse", "mwd-gateway@office"}) {
    const RunResult issued = run({on_path("bash"), pki_script(), "issue", pki, name});
    ASSERT_EQ(issued.status, 0) << issued.err;
  }
  LegacyLine line;
  ASSERT_TRUE(line.ok());
  write_file("scenario.yaml", noise_free_scenario(one_tool("tool-1", 30.0)));
  // The gateway names its identity in its config file, the others by flag.
  write_file("gateway.yaml",
             gateway_config("\n  security: {dir: " + pki + ", identity: mwd-gateway@office}"));
  auto& gateway = start("gateway", "mwd-gateway",
                        {"--config", path("gateway.yaml"), "--device", line.device(), "--tool-id",
                         "tool-1", "--log-store", path("log.sqlite")});
  auto& solver = start_secure("solver", "mwd-solver",
                              {"--security-identity", "mwd-solver@doghouse", "--ref-field-nt",
                               "50000", "--ref-dip-deg", "60"},
                              pki);
  // WHEN the acquisition publishes until the line frames its live attitudes
  const std::set<std::uint64_t> published = publish_until_framed(
      line, 1, "tool-1",
      {"--security-identity", "mwd-acquisition@downhole", "--scenario", path("scenario.yaml")},
      pki);
  ASSERT_FALSE(published.empty());
  // THEN every solution is logged once, with the true inclination
  ASSERT_TRUE(eventually([&] { return log_count("log.sqlite") >= published.size(); }, 30s, 200ms))
      << "log holds " << log_count("log.sqlite") << " of " << published.size() << "\n"
      << gateway.err() << solver.err();
  EXPECT_EQ(gateway.stop(), 0) << gateway.err();
  EXPECT_EQ(solver.stop(), 0) << solver.err();
  EXPECT_NE(
      solver.err().find("DDS Security on: secured as 'mwd-solver@doghouse' from '" + pki + "'"),
      std::string::npos)
      << solver.err();
  EXPECT_NE(gateway.err().find("secured as 'mwd-gateway@office'"), std::string::npos)
      << gateway.err();
  auto store = open_log("log.sqlite");
  ASSERT_TRUE(store);
  auto rows = store->query({});
  ASSERT_TRUE(rows.ok()) << rows.status().message();
  ASSERT_EQ(rows->size(), published.size());
  std::set<std::uint64_t> sequences;
  for (const auto& row : *rows) {
    sequences.insert(row.attitude.sequence);
    EXPECT_NEAR(row.attitude.inclination_deg, 30.0, 2e-6);
  }
  EXPECT_EQ(sequences, published);
  // and the line framed them
  EXPECT_EQ(line.stats().bad_bytes, 0u);
  for (const auto& frame : line.frames()) EXPECT_NEAR(frame.inclination_deg, 30.0, 0.0501);
}

}  // namespace
}  // namespace mwd::test
