// DDS Security on loopback (docs/security.md): the keystore is made at test time by scripts/make-security.sh in a
// mktemp folder, together with a second, foreign one (same identity names, another CA). The robot's and the
// base's readers live in this process (participants secured by QoS properties); operators, robots and attackers
// are trellis_dds_security_peer processes (secured by the <Security> element of their configuration). Domain
// ids 200..205 (of 200..209) belong to this file. Every wait has a timeout; every child is stopped by its owner.
#include <gtest/gtest.h>
#include <stdlib.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>

#include "tests/dds/test_support.h"

namespace trellis::dds::test {
namespace {

namespace fs = std::filesystem;

constexpr float kLegit = 0.25f;        // what the project's own participants write
constexpr float kUnauthenticated = 9;  // a participant without security
constexpr float kForeignCa = 8;        // identities and documents of another CA
constexpr float kNotGranted = 7;       // a project identity on a topic its permissions do not grant
constexpr float kForged = 6;           // a project identity with permissions signed by another CA

int run(const std::string& command) { return std::system(command.c_str()); }

// The keystores, made once for the whole binary.
struct Keystores {
  std::string root;     // mktemp folder
  std::string project;  // scripts/make-security.sh output
  std::string foreign;  // the same, another CA
  std::string forged;   // an enclave: the project's operator identity, permissions for cmd_vel by the foreign CA
  std::string enclave(const std::string& name) const { return project + "/enclaves/" + name; }
  std::string foreign_enclave(const std::string& name) const { return foreign + "/enclaves/" + name; }
};

const Keystores& keystores() {
  static const Keystores k = [] {
    Keystores s;
    char templ[] = "/tmp/trellis-security-test-XXXXXX";
    if (::mkdtemp(templ) == nullptr) throw std::runtime_error("mkdtemp failed");
    s.root = templ;
    s.project = s.root + "/project";
    s.foreign = s.root + "/foreign";
    s.forged = s.root + "/forged";
    const std::string script = TRELLIS_MAKE_SECURITY;
    if (run(script + " " + s.project + " >/dev/null") != 0 || run(script + " " + s.foreign + " >/dev/null") != 0)
      throw std::runtime_error("scripts/make-security.sh failed");
    // The forgery: what an operator station's owner could make without the project CA's key.
    fs::create_directories(s.forged);
    const std::string op = s.enclave("operator"), bad = s.foreign_enclave("robot");
    for (const char* f : {"cert.pem", "key.pem", "identity_ca.cert.pem"})
      fs::copy_file(op + "/" + f, s.forged + "/" + f);
    fs::copy_file(bad + "/permissions_ca.cert.pem", s.forged + "/permissions_ca.cert.pem");
    fs::copy_file(bad + "/governance.p7s", s.forged + "/governance.p7s");
    const std::string sign = "sed 's/CN=robot,O=trellis/CN=operator,O=trellis/' " + bad + "/permissions.xml > " +
                             s.forged + "/permissions.xml && openssl smime -sign -text -in " + s.forged +
                             "/permissions.xml -signer " + s.foreign + "/public/ca.cert.pem -inkey " + s.foreign +
                             "/private/ca.key.pem -out " + s.forged + "/permissions.p7s";
    if (run(sign) != 0) throw std::runtime_error("forging permissions failed");
    return s;
  }();
  return k;
}

// Makes the keystores before the first test (outside the per-test alarm: openssl on a loaded machine takes a
// while) and removes them after the last.
class KeystoreEnvironment : public ::testing::Environment {
  void SetUp() override { (void)keystores(); }
  void TearDown() override {
    std::error_code ec;
    if (!keystores().root.empty()) fs::remove_all(keystores().root, ec);
  }
};
const auto* const kKeystores = ::testing::AddGlobalTestEnvironment(new KeystoreEnvironment);

// A peer process on the test's domain and tag.
std::unique_ptr<ChildProcess> peer(const TestDomain& d, const std::string& enclave,
                                   std::vector<std::string> args) {
  std::vector<std::string> all = {"--domain", std::to_string(d.domain.id()), "--tag", d.tag, "--seconds", "55"};
  if (!enclave.empty()) {
    all.push_back("--enclave");
    all.push_back(enclave);
  }
  all.insert(all.end(), args.begin(), args.end());
  auto child = std::make_unique<ChildProcess>(TRELLIS_DDS_SECURITY_PEER, all);
  EXPECT_TRUE(child->started());
  return child;
}

// Every sample a reader holds, by the value that marks its writer (Joy axes[0], Twist linear.x).
class Observed {
 public:
  template <class T>
  void take_all(const Reader<T>& reader) {
    for (;;) {
      void* samples[16] = {};
      dds_sample_info_t infos[16];
      const dds_return_t n = dds_take(reader.handle(), samples, infos, 16, 16);
      if (n <= 0) return;
      for (dds_return_t i = 0; i < n; ++i)
        if (infos[i].valid_data) ++count_[marker(*static_cast<const T*>(samples[i]))];
      dds_return_loan(reader.handle(), samples, n);
      if (n < 16) return;
    }
  }
  int count(float marker) const {
    auto it = count_.find(marker);
    return it == count_.end() ? 0 : it->second;
  }
  // "0.25 x 120, 9 x 3": for failure messages.
  std::string describe() const {
    std::ostringstream s;
    for (const auto& [m, n] : count_) s << m << " x " << n << "  ";
    return s.str();
  }
  int others(float legit) const {
    int n = 0;
    for (const auto& [m, c] : count_)
      if (m != legit) n += c;
    return n;
  }

 private:
  static float marker(const msg::Joy& j) { return j.axes._length > 0 ? j.axes._buffer[0] : -1.0f; }
  static float marker(const msg::Twist& t) { return static_cast<float>(t.linear.x); }
  std::map<float, int> count_;
};

// One secured reader in this process: the robot's stick reader (rt/joy) or the base's velocity-command reader
// (rt/cmd_vel), each with its own identity. (One identity per process and domain, as deployed: Cyclone 0.10 mixes
// up the permissions of two differently secured participants of one process on one domain.)
enum class View { Robot, Base };

class SecuredReader {
 public:
  SecuredReader(const TestDomain& d, View view)
      : participant_(d.domain, enclave_files(keystores().enclave(view == View::Robot ? "robot" : "base"))) {
    if (view == View::Robot)
      joy_.emplace(participant_, "joy");
    else
      cmd_vel_.emplace(participant_, "cmd_vel");
  }
  void poll() {
    if (joy_) seen_.take_all(*joy_);
    if (cmd_vel_) seen_.take_all(*cmd_vel_);
  }
  uint32_t matched_writers() const { return joy_ ? joy_->matched_writers() : cmd_vel_->matched_writers(); }
  const Observed& seen() const { return seen_; }
  // Polls until the project's own samples arrive (so that the attackers had time to match too), then for `more`.
  bool watch(std::chrono::milliseconds more) {
    const bool legit = eventually(
        [&] {
          poll();
          return seen_.count(kLegit) > 0;
        },
        40000ms);
    const auto until = std::chrono::steady_clock::now() + more;
    while (std::chrono::steady_clock::now() < until) {
      poll();
      std::this_thread::sleep_for(1ms);
    }
    return legit;
  }

 private:
  Participant participant_;
  std::optional<Reader<msg::Joy>> joy_;
  std::optional<Reader<msg::Twist>> cmd_vel_;
  Observed seen_;
};

int exit_code(int status) { return WIFEXITED(status) ? WEXITSTATUS(status) : -1; }

// The project's own writer of what `view` reads.
std::unique_ptr<ChildProcess> legit_writer(const TestDomain& d, View view) {
  return view == View::Robot ? peer(d, keystores().enclave("operator"), {"--joy", "0.25"})
                             : peer(d, keystores().enclave("robot"), {"--twist", "0.25"});
}

void unauthenticated_and_foreign_are_never_seen(uint32_t domain, View view) {
  TestDomain d(domain);
  SecuredReader reader(d, view);
  auto legit = legit_writer(d, view);
  auto open = peer(d, "", {"--joy", "9", "--twist", "9"});
  auto foreign = view == View::Robot ? peer(d, keystores().foreign_enclave("operator"), {"--joy", "8"})
                                     : peer(d, keystores().foreign_enclave("robot"), {"--twist", "8"});
  ASSERT_TRUE(reader.watch(2000ms)) << "the project's own samples never arrived: " << reader.seen().describe();
  EXPECT_EQ(reader.seen().count(kUnauthenticated), 0) << reader.seen().describe();
  EXPECT_EQ(reader.seen().count(kForeignCa), 0) << reader.seen().describe();
  EXPECT_EQ(reader.seen().others(kLegit), 0) << reader.seen().describe();
  // Not even matched: the only writer the reader knows is the project's.
  EXPECT_EQ(reader.matched_writers(), 1u);
  // The attackers ran (wrote) the whole time: they end normally at SIGTERM.
  EXPECT_EQ(exit_code(open->stop()), 0);
  EXPECT_EQ(exit_code(foreign->stop()), 0);
}

TEST(DdsSecurity, TheRobotNeverSeesAJoyOfAnUnauthenticatedOrForeignParticipant) {
  unauthenticated_and_foreign_are_never_seen(200, View::Robot);
}

TEST(DdsSecurity, TheBaseNeverSeesATwistOfAnUnauthenticatedOrForeignParticipant) {
  unauthenticated_and_foreign_are_never_seen(201, View::Base);
}

TEST(DdsSecurity, TheBaseCannotWriteTheStick) {
  TestDomain d(202);
  SecuredReader robot(d, View::Robot);
  auto legit = legit_writer(d, View::Robot);
  auto base_joy = peer(d, keystores().enclave("base"), {"--joy", "7"});
  ASSERT_TRUE(robot.watch(2000ms)) << robot.seen().describe();
  EXPECT_EQ(robot.seen().count(kNotGranted), 0) << robot.seen().describe();
  EXPECT_EQ(robot.seen().others(kLegit), 0) << robot.seen().describe();
  EXPECT_EQ(robot.matched_writers(), 1u);
  EXPECT_EQ(exit_code(base_joy->stop()), 3);  // refused at the source: no writer
}

TEST(DdsSecurity, OnlyTheRobotMayCommandTheBase) {
  TestDomain d(203);
  SecuredReader base(d, View::Base);
  auto legit = legit_writer(d, View::Base);
  // The operator station may not command the base.
  auto op_cmd = peer(d, keystores().enclave("operator"), {"--twist", "7"});
  // The operator's own identity with permissions for cmd_vel signed by another CA: accepted by its own stack,
  // refused by every project participant.
  auto forged = peer(d, keystores().forged, {"--twist", "6"});
  ASSERT_TRUE(base.watch(2000ms)) << base.seen().describe();
  EXPECT_EQ(base.seen().count(kNotGranted), 0) << base.seen().describe();
  EXPECT_EQ(base.seen().count(kForged), 0) << base.seen().describe();
  EXPECT_EQ(base.seen().others(kLegit), 0) << base.seen().describe();
  EXPECT_EQ(base.matched_writers(), 1u);
  // Refused at the source (exit status 3: the writer could not be created), while the forger's stack, trusting
  // its own CA, let it write (exit 0) and only the receivers refused it.
  EXPECT_EQ(exit_code(op_cmd->stop()), 3);
  EXPECT_EQ(exit_code(forged->stop()), 0);
}

TEST(DdsSecurity, TheSecuredOperatorRobotBaseLoopWorks) {
  TestDomain d(204);
  Participant base(d.domain, enclave_files(keystores().enclave("base")));
  Reader<msg::Twist> cmd_vel(base, "cmd_vel");
  auto op = peer(d, keystores().enclave("operator"), {"--joy", "0.5"});
  auto robot = peer(d, keystores().enclave("robot"), {"--relay"});
  Observed seen;
  ASSERT_TRUE(eventually(
      [&] {
        seen.take_all(cmd_vel);
        return seen.count(0.5f) > 0;
      },
      40000ms))
      << "no command went operator -> robot -> base: " << seen.describe();
  const auto until = std::chrono::steady_clock::now() + 500ms;
  while (std::chrono::steady_clock::now() < until) seen.take_all(cmd_vel);
  EXPECT_EQ(seen.others(0.5f), 0) << seen.describe();
  EXPECT_GT(seen.count(0.5f), 10);
  EXPECT_EQ(cmd_vel.matched_writers(), 1u);
  EXPECT_EQ(exit_code(op->stop()), 0);
  EXPECT_EQ(exit_code(robot->stop()), 0);
}

// ---- the files, checked before any DDS entity exists --------------------------------------------------------

// The field and file of the SecurityError that check_security_files throws, or "" when it passes.
std::string failing_field(const SecurityFiles& files, std::string* file = nullptr) {
  try {
    check_security_files(files);
    return "";
  } catch (const SecurityError& e) {
    if (file != nullptr) *file = e.file();
    EXPECT_NE(std::string(e.what()).find(e.file()), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("security." + e.field()), std::string::npos) << e.what();
    return e.field();
  }
}

TEST(DdsSecurityFiles, TheScriptsKeystoreIsValidForEveryIdentity) {
  for (const char* name : {"robot", "operator", "base"})
    EXPECT_EQ(failing_field(enclave_files(keystores().enclave(name))), "") << name;
}

TEST(DdsSecurityFiles, EachBadFileIsReportedByItsFieldAndPath) {
  const SecurityFiles good = enclave_files(keystores().enclave("robot"));
  const SecurityFiles other = enclave_files(keystores().enclave("operator"));
  const SecurityFiles foreign = enclave_files(keystores().foreign_enclave("robot"));
  const std::string garbage = keystores().root + "/garbage.pem";
  std::ofstream(garbage) << "not a certificate\n";

  auto with = [&](const char* field, const std::string& path) {
    SecurityFiles s = good;
    security_field(s, field) = path;
    return s;
  };
  std::string file;
  EXPECT_EQ(failing_field(with("identity_ca", keystores().root + "/missing.pem"), &file), "identity_ca");
  EXPECT_EQ(file, keystores().root + "/missing.pem");
  EXPECT_EQ(failing_field(with("identity_ca", garbage)), "identity_ca");
  EXPECT_EQ(failing_field(with("identity_ca", keystores().root)), "identity_ca");  // a folder
  EXPECT_EQ(failing_field(with("identity_certificate", foreign.identity_certificate)), "identity_certificate");
  EXPECT_EQ(failing_field(with("identity_certificate", "")), "identity_certificate");
  EXPECT_EQ(failing_field(with("private_key", other.private_key)), "private_key");
  EXPECT_EQ(failing_field(with("private_key", good.identity_certificate)), "private_key");
  EXPECT_EQ(failing_field(with("permissions_ca", garbage)), "permissions_ca");
  EXPECT_EQ(failing_field(with("governance", foreign.governance)), "governance");
  EXPECT_EQ(failing_field(with("governance", good.identity_ca)), "governance");
  EXPECT_EQ(failing_field(with("permissions", foreign.permissions)), "permissions");
  // A CA that did not sign the identity: the identity certificate is the one reported.
  EXPECT_EQ(failing_field(with("identity_ca", foreign.identity_ca)), "identity_certificate");
}

TEST(DdsSecurityFiles, ASecuredParticipantWithABadFileIsNeverCreated) {
  TestDomain d(205);
  SecurityFiles s = enclave_files(keystores().enclave("robot"));
  s.private_key = enclave_files(keystores().enclave("base")).private_key;
  EXPECT_THROW(Participant(d.domain, s), SecurityError);
  // Nothing was created on the domain: no participant at all.
  dds_entity_t children[4];
  EXPECT_EQ(dds_get_children(d.domain.handle(), children, 4), 0);
}

TEST(DdsSecurityFiles, TheConfigurationNamesEveryFileAndInstalledPlugins) {
  const SecurityFiles s = enclave_files(keystores().enclave("robot"));
  const std::string xml = loopback_config({.discovery_tag = "t", .security = s});
  SecurityFiles named = s;
  for (const char* field : kSecurityFields)
    EXPECT_NE(xml.find("file:" + security_field(named, field)), std::string::npos) << field;
  for (const char* lib : {"dds_security_auth", "dds_security_ac", "dds_security_crypto"}) {
    const auto at = xml.find(lib);
    ASSERT_NE(at, std::string::npos) << lib;
    const auto begin = xml.rfind('"', at) + 1, end = xml.find('"', at);
    const std::string path = xml.substr(begin, end - begin);
    if (path.find('/') != std::string::npos) {
      EXPECT_TRUE(fs::exists(path)) << path;
    }
  }
  // Without security, no <Security> element.
  EXPECT_EQ(loopback_config({.discovery_tag = "t"}).find("<Security>"), std::string::npos);
}


// ---- the script --------------------------------------------------------------------------------------------

std::string file_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(DdsSecurityScript, RunningItAgainChangesNothing) {
  const Keystores& k = keystores();
  const std::vector<std::string> files = {k.project + "/private/ca.key.pem", k.project + "/public/ca.cert.pem",
                                          k.project + "/enclaves/governance.p7s", k.enclave("robot") + "/key.pem",
                                          k.enclave("robot") + "/cert.pem", k.enclave("robot") + "/permissions.p7s",
                                          k.enclave("base") + "/permissions.p7s"};
  std::vector<std::string> before;
  for (const auto& f : files) before.push_back(file_text(f));
  ASSERT_EQ(run(std::string(TRELLIS_MAKE_SECURITY) + " " + k.project + " >/dev/null"), 0);
  for (size_t i = 0; i < files.size(); ++i) {
    EXPECT_FALSE(before[i].empty()) << files[i];
    EXPECT_EQ(file_text(files[i]), before[i]) << files[i] << " changed";
  }
}

TEST(DdsSecurityScript, BadInputsAreRefusedAndWriteNothing) {
  const std::string script = std::string(TRELLIS_MAKE_SECURITY) + " ";
  const std::string inside = std::string(TRELLIS_SOURCE_DIR) + "/trellis-security-test-keys-" +
                             std::to_string(::getpid());
  EXPECT_NE(run(script + inside + " 2>/dev/null"), 0) << "a folder inside the repository";
  EXPECT_FALSE(fs::exists(inside));
  const std::string elsewhere = keystores().root + "/refused";
  for (const char* args : {"--domains 5-3 ", "--domains 0-231 ", "--domains x ", "--days 0 ", "--days -4 ",
                           "--frobnicate "}) {
    EXPECT_NE(run(script + args + elsewhere + " 2>/dev/null"), 0) << args;
    EXPECT_FALSE(fs::exists(elsewhere)) << args;
  }
  EXPECT_NE(run(script + " 2>/dev/null"), 0) << "no folder";
}

}  // namespace
}  // namespace trellis::dds::test
