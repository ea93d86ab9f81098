// trellis launch with a `security:` section (docs/security.md): a secured robot commands a secured base through
// the DDS blocks; a bad or missing file stops the deployment before any process starts, naming the process, the
// field and the file. Keystore made at test time by scripts/make-security.sh in a mktemp folder. Loopback only,
// domains 206..209.
#include <gtest/gtest.h>
#include <stdlib.h>

#include "tests/deploy/deploy_test_support.h"

namespace {

using namespace trellis::deploy_test;

const bool kAlarm = install_alarm(90);

struct SecuredLaunch {
  fs::path dir;
  std::string keys;
  std::string tag = trellis::dds::unique_discovery_tag("trellis-security-launch");
  SecuredLaunch() {
    char templ[] = "/tmp/trellis-security-launch-XXXXXX";
    if (::mkdtemp(templ) == nullptr) throw std::runtime_error("mkdtemp failed");
    dir = templ;
    keys = (dir / "keys").string();
    if (std::system((std::string(TRELLIS_MAKE_SECURITY) + " " + keys + " >/dev/null").c_str()) != 0)
      throw std::runtime_error("scripts/make-security.sh failed");
  }
  ~SecuredLaunch() {
    std::error_code ec;
    fs::remove_all(dir, ec);
  }
  // A launch file of the tests' constant commander (robot) and listener (base), with `security` lines added.
  fs::path file(int domain, const std::string& shared, const std::string& robot, const std::string& base) const {
    const std::string graphs = std::string(TRELLIS_SOURCE_DIR) + "/tests/deploy/graphs/";
    const fs::path f = dir / "launch.yaml";
    std::ofstream(f) << "domain_id: " << domain << "\nduration: 4\nstop_timeout: 3\n"
                     << shared << "processes:\n"
                     << "  - {name: base, graph: " << graphs << "cmd_listener.yaml" << base << "}\n"
                     << "  - {name: robot, graph: " << graphs << "cmd_constant.yaml" << robot << "}\n";
    return f;
  }
  int run(const fs::path& launch_file) const {
    Child launcher(TRELLIS_CLI, {"launch", launch_file.string(), "-o", (dir / "out").string()},
                   {{"TRELLIS_DDS_TAG", tag}}, (dir / "launch.log").string());
    return launcher.wait(60000ms);
  }
  std::string log() const { return read_file(dir / "launch.log"); }
  std::string enclave(const char* name) const { return keys + "/enclaves/" + name; }
};

int exit_code(int status) { return WIFEXITED(status) ? WEXITSTATUS(status) : -1; }

TEST(DdsSecurityLaunch, ASecuredRobotCommandsASecuredBase) {
  SecuredLaunch l;
  const std::string shared = "security:\n  identity_ca: " + l.keys + "/public/ca.cert.pem\n  permissions_ca: " +
                             l.keys + "/public/ca.cert.pem\n  governance: " + l.keys + "/enclaves/governance.p7s\n";
  const auto f = l.file(206, shared, ", security: {enclave: " + l.enclave("robot") + "}",
                        ", security: {identity_certificate: " + l.enclave("base") + "/cert.pem, private_key: " +
                            l.enclave("base") + "/key.pem, permissions: " + l.enclave("base") + "/permissions.p7s}");
  const int status = l.run(f);
  ASSERT_NE(status, -1) << l.log();
  EXPECT_EQ(exit_code(status), 0) << l.log();
  EXPECT_NE(l.log().find("DDS Security on"), std::string::npos) << l.log();
  const std::string base = read_file(l.dir / "out" / "base" / "metrics.json");
  EXPECT_GT(metric(base, "dds.cmd_vel.accepted"), 50) << base;
  const std::string robot = read_file(l.dir / "out" / "robot" / "metrics.json");
  EXPECT_EQ(metric(robot, "dds.cmd_vel.final_zero_acked"), 1) << robot;
}

TEST(DdsSecurityLaunch, TheBaseWithTheOperatorsIdentityStopsAtInitialisation) {
  // The operator's identity may not read cmd_vel: its permissions forbid the base's reader, and the base's
  // graph fails at initialisation; the robot's commands reach no one.
  SecuredLaunch l;
  const auto f = l.file(207, "", ", security: {enclave: " + l.enclave("robot") + "}",
                        ", security: {enclave: " + l.enclave("operator") + "}");
  const int status = l.run(f);
  ASSERT_NE(status, -1) << l.log();
  EXPECT_NE(exit_code(status), 0) << l.log();
  const std::string console = read_file(l.dir / "out" / "base" / "console.log");
  EXPECT_NE(console.find("Not Allowed By Security"), std::string::npos) << console;
}

TEST(DdsSecurityLaunch, ABadFileStopsTheDeploymentBeforeAnyProcessStarts) {
  SecuredLaunch l;
  // The base's key in the robot's enclave: the key is not the certificate's.
  const auto f = l.file(208, "",
                        ", security: {enclave: " + l.enclave("robot") + ", private_key: " + l.enclave("base") +
                            "/key.pem}",
                        ", security: {enclave: " + l.enclave("base") + "}");
  const int status = l.run(f);
  ASSERT_NE(status, -1) << l.log();
  EXPECT_NE(exit_code(status), 0) << l.log();
  const std::string log = l.log();
  EXPECT_NE(log.find("process 'robot': security.private_key '" + l.enclave("base") + "/key.pem'"),
            std::string::npos)
      << log;
  EXPECT_NE(log.find("no process started"), std::string::npos) << log;
  EXPECT_EQ(log.find(" pid "), std::string::npos) << log;
}

TEST(DdsSecurityLaunch, AProcessWithoutAnIdentityIsRefused) {
  SecuredLaunch l;
  const auto f = l.file(209, "", ", security: {enclave: " + l.enclave("robot") + "}", "");
  const int status = l.run(f);
  ASSERT_NE(status, -1) << l.log();
  EXPECT_NE(exit_code(status), 0) << l.log();
  const std::string log = l.log();
  EXPECT_NE(log.find("process 'base': security.identity_certificate is not set"), std::string::npos) << log;
  EXPECT_EQ(log.find(" pid "), std::string::npos) << log;
}


TEST(DdsSecurityEnvironment, AllSixVariablesOrNone) {
  using trellis::dds::blocks::security_env_name;
  using trellis::dds::blocks::security_from_environment;
  for (const char* f : trellis::dds::kSecurityFields) ::unsetenv(security_env_name(f).c_str());
  EXPECT_FALSE(security_from_environment().has_value());
  ::setenv("TRELLIS_DDS_SECURITY_IDENTITY_CA", "/x/ca.pem", 1);
  ::setenv("TRELLIS_DDS_SECURITY_GOVERNANCE", "/x/governance.p7s", 1);
  try {
    (void)security_from_environment();
    ADD_FAILURE() << "two of six variables accepted";
  } catch (const trellis::ParamError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("$TRELLIS_DDS_SECURITY_PRIVATE_KEY"), std::string::npos) << what;
    EXPECT_EQ(what.find("$TRELLIS_DDS_SECURITY_GOVERNANCE"), std::string::npos) << what;
  }
  for (const char* f : trellis::dds::kSecurityFields) ::setenv(security_env_name(f).c_str(), f, 1);
  const auto files = security_from_environment();
  ASSERT_TRUE(files.has_value());
  EXPECT_EQ(files->permissions_ca, "permissions_ca");
  EXPECT_EQ(files->private_key, "private_key");
  for (const char* f : trellis::dds::kSecurityFields) ::unsetenv(security_env_name(f).c_str());
}

}  // namespace
