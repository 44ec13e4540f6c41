// deploy/security/mwd-pki: what it writes verifies against the right CA and only that one, the
// keys are private, an existing CA is never overwritten, and a renewal touches one identity.
#include "security_fixture.hpp"

namespace mwd::test {
namespace {

const std::vector<std::string> kServices{"mwd-acquisition", "mwd-can-bridge", "mwd-solver",
                                         "mwd-gateway",     "mwd-rig-depth",  "mwd-calibrate",
                                         "mwd-record",      "mwd-replay",     "mwd-dashboard"};

RunResult smime_verify(const std::string& document, const std::string& ca) {
  return run({on_path("openssl"), "smime", "-verify", "-in", document, "-CAfile", ca, "-out",
              "/dev/null"});
}
RunResult cert_verify(const std::string& cert, const std::string& ca) {
  return run({on_path("openssl"), "verify", "-CAfile", ca, cert});
}

class PkiTest : public ::testing::Test {
 protected:
  void SetUp() override { ASSERT_FALSE(SharedPki::dir().empty()) << SharedPki::error(); }
  static std::string at(const std::string& name) { return SharedPki::dir() + "/" + name; }
};

TEST_F(PkiTest, documents_verify_against_the_permissions_ca_only) {
  // GIVEN the PKI of mwd-pki init
  // THEN the governance and every service's permissions verify with the permissions CA
  std::vector<std::string> documents{at("governance.p7s")};
  for (const auto& s : kServices) documents.push_back(at(s + "/permissions.p7s"));
  for (const auto& doc : documents) {
    const RunResult ok = smime_verify(doc, at("permissions_ca.pem"));
    EXPECT_EQ(ok.status, 0) << doc << ": " << ok.err;
    EXPECT_NE(ok.err.find("Verification successful"), std::string::npos) << ok.err;
    // AND not with the identity CA (two CAs, two roles)
    EXPECT_NE(smime_verify(doc, at("identity_ca.pem")).status, 0) << doc;
  }
}

TEST_F(PkiTest, identities_verify_against_the_identity_ca_only_and_keys_are_private) {
  for (const auto& s : kServices) {
    const RunResult ok = cert_verify(at(s + "/cert.pem"), at("identity_ca.pem"));
    EXPECT_EQ(ok.status, 0) << s << ": " << ok.out << ok.err;
    EXPECT_EQ(ok.out, at(s + "/cert.pem") + ": OK\n");
    EXPECT_NE(cert_verify(at(s + "/cert.pem"), at("permissions_ca.pem")).status, 0) << s;
    EXPECT_EQ(file_mode(at(s + "/key.pem")), 0600u) << s;
    // The permissions name the certificate's subject.
    const std::string permissions = ChildProcess::read_file(at(s + "/permissions.xml"));
    EXPECT_NE(permissions.find("<subject_name>CN=" + s + "</subject_name>"), std::string::npos);
  }
  EXPECT_EQ(file_mode(at("private/identity_ca.key")), 0600u);
  EXPECT_EQ(file_mode(at("private/permissions_ca.key")), 0600u);
}

TEST_F(PkiTest, least_privilege_in_the_permissions_of_the_acquisition_and_the_gateway) {
  const std::string acquisition = ChildProcess::read_file(at("mwd-acquisition/permissions.xml"));
  EXPECT_NE(
      acquisition.find("<publish>\n          <topics>\n            <topic>mwd/raw_sample</topic>\n"
                       "            <topic>mwd/service_health</topic>\n          </topics>"),
      std::string::npos)
      << acquisition;
  EXPECT_EQ(acquisition.find("<subscribe>"), std::string::npos) << acquisition;
  EXPECT_EQ(acquisition.find("mwd/attitude"), std::string::npos) << acquisition;
  const std::string gateway = ChildProcess::read_file(at("mwd-gateway/permissions.xml"));
  EXPECT_NE(
      gateway.find("<subscribe>\n          <topics>\n            <topic>mwd/attitude</topic>\n"
                   "            <topic>mwd/attitude_history</topic>\n"
                   "            <topic>mwd/survey_station</topic>\n          </topics>"),
      std::string::npos)
      << gateway;
  EXPECT_EQ(gateway.find("mwd/raw_sample"), std::string::npos) << gateway;
  const std::string governance = ChildProcess::read_file(at("governance.xml"));
  for (const char* rule :
       {"<allow_unauthenticated_participants>false</allow_unauthenticated_participants>",
        "<rtps_protection_kind>ENCRYPT</rtps_protection_kind>",
        "<topic_expression>mwd/*</topic_expression>",
        "<data_protection_kind>ENCRYPT</data_protection_kind>"}) {
    EXPECT_NE(governance.find(rule), std::string::npos) << rule;
  }
}

TEST_F(PkiTest, init_refuses_an_existing_ca_and_leaves_it_as_it_was) {
  TempDir dir("mwd-pki-again");
  const std::string copy = dir.file("pki");
  ASSERT_TRUE(copy_pki(copy));
  const std::string before = ChildProcess::read_file(copy + "/identity_ca.pem");
  // WHEN init runs on a directory that holds a CA
  const RunResult again = run({on_path("bash"), pki_script(), "init", copy});
  // THEN it refuses, says why, and the CA is the one it was
  EXPECT_EQ(again.status, 2);
  EXPECT_NE(again.err.find("already holds a CA: refusing to overwrite it"), std::string::npos)
      << again.err;
  EXPECT_EQ(ChildProcess::read_file(copy + "/identity_ca.pem"), before);
  // AND issue refuses an identity that exists
  const RunResult issue = run({on_path("bash"), pki_script(), "issue", copy, "mwd-solver"});
  EXPECT_EQ(issue.status, 2);
  EXPECT_NE(issue.err.find("already has an identity"), std::string::npos) << issue.err;
}

TEST_F(PkiTest, renew_replaces_one_identity_and_nothing_else) {
  TempDir dir("mwd-pki-renew");
  const std::string copy = dir.file("pki");
  ASSERT_TRUE(copy_pki(copy));
  const auto read = [&](const std::string& name) {
    return ChildProcess::read_file(copy + "/" + name);
  };
  const std::string solver_cert = read("mwd-solver/cert.pem"),
                    solver_key = read("mwd-solver/key.pem");
  const std::string gateway_cert = read("mwd-gateway/cert.pem"),
                    gateway_permissions = read("mwd-gateway/permissions.p7s"),
                    ca = read("identity_ca.pem"), governance = read("governance.p7s");
  // WHEN the solver's identity is renewed
  const RunResult renewed = run({on_path("bash"), pki_script(), "renew", copy, "mwd-solver"});
  ASSERT_EQ(renewed.status, 0) << renewed.err;
  // THEN its key and certificate are new and verify; the others and the CA are untouched
  EXPECT_NE(read("mwd-solver/cert.pem"), solver_cert);
  EXPECT_NE(read("mwd-solver/key.pem"), solver_key);
  EXPECT_EQ(file_mode(copy + "/mwd-solver/key.pem"), 0600u);
  EXPECT_EQ(cert_verify(copy + "/mwd-solver/cert.pem", copy + "/identity_ca.pem").status, 0);
  EXPECT_EQ(smime_verify(copy + "/mwd-solver/permissions.p7s", copy + "/permissions_ca.pem").status,
            0);
  EXPECT_EQ(read("mwd-gateway/cert.pem"), gateway_cert);
  EXPECT_EQ(read("mwd-gateway/permissions.p7s"), gateway_permissions);
  EXPECT_EQ(read("identity_ca.pem"), ca);
  EXPECT_EQ(read("governance.p7s"), governance);
  // AND an unknown name is refused
  const RunResult unknown = run({on_path("bash"), pki_script(), "renew", copy, "mwd-nobody"});
  EXPECT_EQ(unknown.status, 2);
  EXPECT_NE(unknown.err.find("unknown service 'mwd-nobody'"), std::string::npos) << unknown.err;
}

TEST_F(PkiTest, issue_makes_a_per_host_identity_with_the_services_permissions) {
  TempDir dir("mwd-pki-host");
  const std::string copy = dir.file("pki");
  ASSERT_TRUE(copy_pki(copy));
  // WHEN the solver of the host doghouse is issued
  const RunResult issued =
      run({on_path("bash"), pki_script(), "issue", copy, "mwd-solver@doghouse"});
  ASSERT_EQ(issued.status, 0) << issued.err;
  // THEN it has its own key and certificate, of the identity CA, under its own name
  const std::string at_host = copy + "/mwd-solver@doghouse";
  EXPECT_EQ(cert_verify(at_host + "/cert.pem", copy + "/identity_ca.pem").status, 0);
  EXPECT_EQ(file_mode(at_host + "/key.pem"), 0600u);
  EXPECT_NE(ChildProcess::read_file(at_host + "/cert.pem"),
            ChildProcess::read_file(copy + "/mwd-solver/cert.pem"));
  // AND the solver's permissions, granted to that subject, signed by the permissions CA
  std::string permissions = ChildProcess::read_file(at_host + "/permissions.xml");
  EXPECT_NE(permissions.find("<subject_name>CN=mwd-solver@doghouse</subject_name>"),
            std::string::npos);
  const std::string solver = ChildProcess::read_file(copy + "/mwd-solver/permissions.xml");
  const auto rules = [](const std::string& text) {
    return text.substr(text.find("<allow_rule>"),
                       text.find("</allow_rule>") - text.find("<allow_rule>"));
  };
  EXPECT_EQ(rules(permissions), rules(solver));
  EXPECT_EQ(smime_verify(at_host + "/permissions.p7s", copy + "/permissions_ca.pem").status, 0);
  // AND an unknown service or a bad host is refused, naming it
  const RunResult unknown = run({on_path("bash"), pki_script(), "issue", copy, "mwd-nobody@x"});
  EXPECT_EQ(unknown.status, 2);
  EXPECT_NE(unknown.err.find("unknown service 'mwd-nobody'"), std::string::npos) << unknown.err;
  const RunResult bad_host =
      run({on_path("bash"), pki_script(), "issue", copy, "mwd-solver@../mwd-gateway"});
  EXPECT_EQ(bad_host.status, 2);
  EXPECT_NE(bad_host.err.find("bad host in 'mwd-solver@../mwd-gateway'"), std::string::npos)
      << bad_host.err;
}

TEST_F(PkiTest, issue_and_renew_refuse_an_expired_ca) {
  TempDir dir("mwd-pki-expired");
  const std::string copy = dir.file("pki");
  ASSERT_TRUE(copy_pki(copy));
  ASSERT_EQ(expired::ca(copy, "permissions", dir.file("past")), "");
  for (const char* command : {"issue", "renew"}) {
    const std::string name = std::string(command) == "issue" ? "mwd-solver@rig2" : "mwd-solver";
    const RunResult refused = run({on_path("bash"), pki_script(), command, copy, name});
    EXPECT_EQ(refused.status, 1) << command;
    EXPECT_NE(
        refused.err.find("the permissions CA '" + copy +
                         "/permissions_ca.pem' has expired (notAfter=Jan  2 00:00:00 2020 GMT)"),
        std::string::npos)
        << refused.err;
  }
  EXPECT_FALSE(std::filesystem::exists(copy + "/mwd-solver@rig2"));
}

TEST_F(PkiTest, identities_are_given_to_the_owner_named) {
  // The services under systemd run as mwd: MWD_PKI_OWNER gives each identity to that user
  // (here nobody; making files of another user needs root, which the suite runs as).
  ASSERT_EQ(::geteuid(), 0u) << "this test gives files to another user: run it as root";
  TempDir dir("mwd-pki-owner");
  const std::string copy = dir.file("pki");
  ASSERT_TRUE(copy_pki(copy));
  const RunResult issued = run({"/usr/bin/env", "MWD_PKI_OWNER=nobody", on_path("bash"),
                                pki_script(), "issue", copy, "mwd-gateway@office"});
  ASSERT_EQ(issued.status, 0) << issued.err;
  struct stat info {};
  ASSERT_EQ(::stat((copy + "/mwd-gateway@office/key.pem").c_str(), &info), 0);
  EXPECT_EQ(info.st_uid, 65534u);  // nobody
  EXPECT_EQ(info.st_mode & 07777u, 0600u);
  // The CAs' keys stay with who ran it.
  ASSERT_EQ(::stat((copy + "/private/identity_ca.key").c_str(), &info), 0);
  EXPECT_EQ(info.st_uid, 0u);
  const RunResult nobody = run({"/usr/bin/env", "MWD_PKI_OWNER=mwd-no-such-user", on_path("bash"),
                                pki_script(), "issue", copy, "mwd-gateway@yard"});
  EXPECT_EQ(nobody.status, 2);
  EXPECT_NE(nobody.err.find("MWD_PKI_OWNER: no user 'mwd-no-such-user'"), std::string::npos)
      << nobody.err;
}

}  // namespace
}  // namespace mwd::test
