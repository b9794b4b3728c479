// DDS Security with real Fast DDS participants over SHM and UDP loopback: what `lcerl security init` makes passes
// the start checks and authenticates; edited, foreign, expired or missing files are refused, naming the file;
// each role writes only its own topics; and nothing passes between a secured participant and one without a
// certificate, in either direction. Domains 151-153.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <thread>

#include "common/dds/demo_samples.h"
#include "common/dds/pki.h"
#include "common/dds/security_identity.h"
#include "common/dds/security_setup.h"
#include "common/dds/topic_monitor.h"
#include "common/dds/typed_topic.h"
#include "common/util/text.h"

namespace lcerl::dds {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

std::string TempDir(const std::string& name) {
  const std::string dir = fs::temp_directory_path().string() + "/lcerl_security_test_" + std::to_string(getpid()) +
                          "_" + name;
  fs::remove_all(dir);
  return dir;
}

// One CA and its five identities for the whole test program (key generation is quick, but one is enough).
const std::string& SecurityRoot() {
  static const std::string dir = [] {
    const std::string d = TempDir("root");
    const Status s = InitSecurityDir(d, AllSecurityRoles());
    EXPECT_TRUE(s.ok()) << s.ToString();
    return d;
  }();
  return dir;
}

// A copy of one identity's directory, to be tampered with.
std::string CopyOfIdentity(const std::string& identity, const std::string& name) {
  const std::string copy = TempDir(name);
  fs::copy(SecurityRoot() + "/" + identity, copy, fs::copy_options::recursive);
  return copy;
}

std::string Read(const std::string& path) {
  auto text = ReadTextFile(path);
  EXPECT_TRUE(text.ok()) << path;
  return text.ok() ? *text : "";
}

void Replace(const std::string& path, const std::string& from, const std::string& to) {
  std::string text = Read(path);
  const size_t at = text.find(from);
  ASSERT_NE(at, std::string::npos) << from << " not in " << path;
  text.replace(at, from.size(), to);
  std::ofstream(path, std::ios::binary | std::ios::trunc) << text;
}

std::unique_ptr<Participant> Join(int domain, const std::string& identity) {
  ParticipantOptions options;
  options.domain = domain;
  options.role = "test";
  if (!identity.empty()) {
    options.security_dir = SecurityRoot();
    options.security_identity = identity;
  }
  auto p = Participant::Create(options);
  EXPECT_TRUE(p.ok()) << p.status().ToString();
  return p.ok() ? std::move(*p) : nullptr;
}

TEST(SecuritySetup, InitMakesOneSelfContainedIdentityPerRoleThatPassesTheStartChecks) {
  for (SecurityRole role : AllSecurityRoles()) {
    const std::string name(SecurityRoleName(role));
    auto from_root = LoadSecurityIdentity(SecurityRoot(), name);
    ASSERT_TRUE(from_root.ok()) << from_root.status().ToString();
    EXPECT_EQ(from_root->subject, "CN=" + name + ",O=lcerl");
    EXPECT_EQ(from_root->dir, SecurityRoot() + "/" + name);
    // The identity's directory alone is enough: what a host receives.
    const std::string copy = CopyOfIdentity(name, "alone_" + name);
    auto alone = LoadSecurityIdentity(copy, "ignored");
    ASSERT_TRUE(alone.ok()) << alone.status().ToString();
    EXPECT_EQ(alone->subject, from_root->subject);
    // Its permissions are its role's: each published topic is granted, and only those.
    const std::string permissions = Read(copy + "/permissions.xml");
    const std::vector<std::string> published = PublishedTopics(role);
    const size_t publish_end = permissions.find("</publish>");
    for (const TopicInfo& t : AllTopics()) {
      const bool granted = publish_end != std::string::npos &&
                           permissions.substr(0, publish_end).find("<topic>" + std::string(t.name) + "</topic>") !=
                               std::string::npos;
      EXPECT_EQ(granted, std::find(published.begin(), published.end(), t.name) != published.end()) << name << " " << t.name;
    }
  }
  // Keys are for their owner only.
  const auto private_bits = fs::perms::group_all | fs::perms::others_all;
  for (const std::string key : {"ca.key", "permissions_ca.key", "worker/key.pem", "learner/key.pem"})
    EXPECT_EQ(fs::status(SecurityRoot() + "/" + key).permissions() & private_bits, fs::perms::none) << key;
  // Two CAs: the one that signs permissions issued no identity.
  EXPECT_NE(Read(SecurityRoot() + "/ca.pem"), Read(SecurityRoot() + "/permissions_ca.pem"));
  const Status again = InitSecurityDir(SecurityRoot(), AllSecurityRoles());
  EXPECT_FALSE(again.ok());
  EXPECT_NE(again.message().find("already holds a CA"), std::string::npos) << again.message();
}

TEST(SecuritySetup, AddWorkerSignsAnotherIdentityWithTheSameCa) {
  ASSERT_TRUE(AddSecurityIdentity(SecurityRoot(), "host-b", SecurityRole::kWorker).ok());
  auto loaded = LoadSecurityIdentity(SecurityRoot(), "host-b");
  ASSERT_TRUE(loaded.ok()) << loaded.status().ToString();
  EXPECT_EQ(loaded->subject, "CN=host-b,O=lcerl");
  EXPECT_EQ(Read(SecurityRoot() + "/host-b/ca.pem"), Read(SecurityRoot() + "/ca.pem"));
  EXPECT_FALSE(AddSecurityIdentity(SecurityRoot(), "host-b", SecurityRole::kWorker).ok());  // exists
  EXPECT_FALSE(AddSecurityIdentity(SecurityRoot(), "../escape", SecurityRole::kWorker).ok());
  EXPECT_FALSE(AddSecurityIdentity(SecurityRoot(), "cert.pem", SecurityRole::kWorker).ok());  // would shadow the root
  EXPECT_TRUE(LoadSecurityIdentity(SecurityRoot(), "worker").ok());
  EXPECT_FALSE(AddSecurityIdentity(TempDir("no_ca"), "w", SecurityRole::kWorker).ok());
}

// The start checks' refusal: not ok, naming the file and saying what is wrong.
void ExpectRefused(const std::string& dir, const std::string& file, const std::string& why) {
  auto loaded = LoadSecurityIdentity(dir, "worker");
  ASSERT_FALSE(loaded.ok()) << dir;
  EXPECT_NE(loaded.status().message().find(dir + "/" + file), std::string::npos) << loaded.status().message();
  EXPECT_NE(loaded.status().message().find(why), std::string::npos) << loaded.status().message();
  // A process is refused the same way, before Fast DDS sees the files.
  ParticipantOptions options;
  options.domain = 153;
  options.role = "worker";
  options.security_dir = dir;
  auto participant = Participant::Create(options);
  ASSERT_FALSE(participant.ok());
  EXPECT_EQ(participant.status().message(), loaded.status().message());
}

TEST(SecurityChecks, PermissionsEditedAfterSigningAreRefused) {
  const std::string dir = CopyOfIdentity("worker", "edited");
  // A worker granting itself the weights topic.
  Replace(dir + "/permissions.p7s", "<topic>lcerl/status/worker</topic>", "<topic>lcerl/weights</topic>");
  ExpectRefused(dir, "permissions.p7s", "edited after signing");
}

TEST(SecurityChecks, FilesOfAnotherCaAreRefused) {
  const std::string other = TempDir("other_ca");
  ASSERT_TRUE(InitSecurityDir(other, {SecurityRole::kWorker}).ok());
  const std::string permissions = CopyOfIdentity("worker", "foreign_permissions");
  fs::copy_file(other + "/worker/permissions.p7s", permissions + "/permissions.p7s", fs::copy_options::overwrite_existing);
  ExpectRefused(permissions, "permissions.p7s", "signed with another key");
  const std::string certificate = CopyOfIdentity("worker", "foreign_certificate");
  fs::copy_file(other + "/worker/cert.pem", certificate + "/cert.pem", fs::copy_options::overwrite_existing);
  fs::copy_file(other + "/worker/key.pem", certificate + "/key.pem", fs::copy_options::overwrite_existing);
  ExpectRefused(certificate, "cert.pem", "not issued by the CA");
}

// A worker signing permissions of its own with its key (its certificate chains to the identity CA, not to the
// permissions CA): the check that Fast DDS 2.9 itself lacks (CVE-2023-24010).
TEST(SecurityChecks, PermissionsAnIdentitySignedItselfAreRefused) {
  const std::string dir = CopyOfIdentity("worker", "self_signed");
  std::string permissions = Read(dir + "/permissions.xml");
  const std::string own = "<topic>lcerl/status/worker</topic>";
  permissions.replace(permissions.find(own), own.size(), own + "<topic>lcerl/weights</topic><topic>lcerl/control</topic>");
  auto forged = pki::SignDocument(permissions, Read(dir + "/cert.pem"), Read(dir + "/key.pem"));
  ASSERT_TRUE(forged.ok()) << forged.status().ToString();
  std::ofstream(dir + "/permissions.p7s", std::ios::trunc) << *forged;
  ExpectRefused(dir, "permissions.p7s", "signed with another key");
}

TEST(SecurityChecks, ExpiredMismatchedAndMissingFilesAreRefused) {
  SecurityValidity past;
  past.not_before_unix = static_cast<int64_t>(std::time(nullptr)) - 10 * 86400;
  past.valid_seconds = 86400;
  ASSERT_TRUE(AddSecurityIdentity(SecurityRoot(), "expired", SecurityRole::kWorker, past).ok());
  ExpectRefused(SecurityRoot() + "/expired", "cert.pem", "expired on");

  const std::string other_subject = CopyOfIdentity("worker", "other_subject");
  fs::copy_file(SecurityRoot() + "/learner/permissions.p7s", other_subject + "/permissions.p7s",
                fs::copy_options::overwrite_existing);
  ExpectRefused(other_subject, "permissions.p7s", "grants 'CN=learner,O=lcerl'");

  const std::string wrong_key = CopyOfIdentity("worker", "wrong_key");
  fs::copy_file(SecurityRoot() + "/learner/key.pem", wrong_key + "/key.pem", fs::copy_options::overwrite_existing);
  ExpectRefused(wrong_key, "key.pem", "not the certificate's");

  const std::string missing = CopyOfIdentity("worker", "missing");
  fs::remove(missing + "/governance.p7s");
  ExpectRefused(missing, "governance.p7s", "missing");
}

TEST(SecurityChecks, ADiscoveryServerIsRefusedWithSecurityOnFastDds29) {
  ParticipantOptions options;
  options.domain = 153;
  options.role = "worker";
  options.security_dir = SecurityRoot();
  options.discovery_server = "127.0.0.1:11811";
  auto participant = Participant::Create(options);
  ASSERT_FALSE(participant.ok());
  EXPECT_NE(participant.status().message().find("Fast DDS 2.10"), std::string::npos) << participant.status().message();
}

TEST(SecurityAccess, EachRoleWritesOnlyItsTopics) {
  const int domain = 151;
  auto worker = Join(domain, "worker");
  auto monitor = Join(domain, "monitor");
  auto operator_ = Join(domain, "operator");
  auto learner = Join(domain, "learner");
  ASSERT_TRUE(worker && monitor && operator_ && learner);
  auto denied = TopicWriter<msg::ActorWeights>::Create(*worker, TopicId::kWeights);
  ASSERT_FALSE(denied.ok());
  EXPECT_NE(denied.status().message().find("writer for lcerl/weights not created"), std::string::npos)
      << denied.status().message();
  EXPECT_TRUE(TopicWriter<msg::TransitionBatch>::Create(*worker, TopicId::kTransitions).ok());
  EXPECT_FALSE(TopicWriter<msg::TransitionBatch>::Create(*monitor, TopicId::kTransitions).ok());
  EXPECT_FALSE(TopicWriter<msg::RunControl>::Create(*monitor, TopicId::kControl).ok());
  EXPECT_TRUE(TopicReader<msg::TransitionBatch>::Create(*monitor, TopicId::kTransitions, "", [](const auto&) {}).ok());
  EXPECT_TRUE(TopicWriter<msg::RunControl>::Create(*operator_, TopicId::kControl).ok());
  EXPECT_FALSE(TopicWriter<msg::ActorWeights>::Create(*operator_, TopicId::kWeights).ok());
  EXPECT_TRUE(TopicWriter<msg::ActorWeights>::Create(*learner, TopicId::kWeights).ok());
  EXPECT_FALSE(TopicWriter<msg::Task>::Create(*learner, TopicId::kTasks).ok());
}

TEST(SecurityAccess, NothingPassesBetweenSecuredParticipantsAndOneWithoutACertificate) {
  const int domain = 152;
  const std::string run = "security-test-" + std::to_string(getpid());
  auto learner = Join(domain, "learner");
  auto monitor = Join(domain, "monitor");
  auto worker = Join(domain, "worker");
  auto stranger = Join(domain, "");
  ASSERT_TRUE(learner && monitor && worker && stranger);
  // Two monitors as `lcerl-topics list` runs them: one with the monitor identity, one without a certificate.
  ParticipantOptions watch;
  watch.domain = domain;
  auto blind_monitor = TopicMonitor::Create(watch);
  watch.security_dir = SecurityRoot();
  auto secured_monitor = TopicMonitor::Create(watch);
  ASSERT_TRUE(blind_monitor.ok() && secured_monitor.ok());

  std::atomic<int> monitor_weights{0}, stranger_weights{0}, learner_transitions{0};
  auto weights = TopicWriter<msg::ActorWeights>::Create(*learner, TopicId::kWeights);
  auto monitor_reader = TopicReader<msg::ActorWeights>::Create(*monitor, TopicId::kWeights, run,
                                                               [&](const msg::ActorWeights&) { ++monitor_weights; });
  auto stranger_reader = TopicReader<msg::ActorWeights>::Create(*stranger, TopicId::kWeights, run,
                                                                [&](const msg::ActorWeights&) { ++stranger_weights; });
  auto transitions_reader = TopicReader<msg::TransitionBatch>::Create(
      *learner, TopicId::kTransitions, run, [&](const msg::TransitionBatch&) { ++learner_transitions; });
  auto stranger_transitions = TopicWriter<msg::TransitionBatch>::Create(*stranger, TopicId::kTransitions);
  auto worker_transitions = TopicWriter<msg::TransitionBatch>::Create(*worker, TopicId::kTransitions);
  ASSERT_TRUE(weights.ok() && monitor_reader.ok() && stranger_reader.ok() && transitions_reader.ok() &&
              stranger_transitions.ok() && worker_transitions.ok());

  // The secured pair authenticates and matches: the test's positive control.
  ASSERT_TRUE((*weights)->WaitForReaders(1, 30s)) << "the secured monitor never matched the learner's writer";
  ASSERT_TRUE((*worker_transitions)->WaitForReaders(1, 30s)) << "the secured learner never matched the worker";
  for (uint64_t i = 0; i < 40; ++i) {
    ASSERT_TRUE((*weights)->Write(DemoActorWeights(run, i + 1)).ok());
    (void)(*stranger_transitions)->Write(DemoTransitionBatch(run, i));
    std::this_thread::sleep_for(50ms);
  }
  ASSERT_TRUE((*worker_transitions)->Write(DemoTransitionBatch(run, 1000)).ok());
  EXPECT_TRUE(WaitUntil([&] { return monitor_weights.load() > 0 && learner_transitions.load() > 0; }, 10s));
  std::this_thread::sleep_for(1s);
  EXPECT_EQ(stranger_weights.load(), 0);
  EXPECT_EQ((*stranger_reader)->matched_writers(), 0);
  EXPECT_EQ((*stranger_transitions)->matched_readers(), 0);
  EXPECT_EQ(learner_transitions.load(), 1) << "the learner took a batch from the participant without a certificate";
  EXPECT_EQ((*weights)->matched_readers(), 1);  // the monitor (the TopicMonitors only watch), not the stranger
  // The secured monitor discovered the writers; the one without a certificate discovered no lcerl topic at all.
  const auto writers = [](const std::vector<TopicEntry>& topics, const std::string& name) -> size_t {
    for (const TopicEntry& t : topics)
      if (t.name == name) return t.writers.size();
    return 0;
  };
  // Discovery goes on in the background: wait for what each monitor must see, then look at what it must not.
  EXPECT_TRUE(WaitUntil([&] { return writers((*secured_monitor)->Topics(), "lcerl/weights") == 1 &&
                                     writers((*secured_monitor)->Topics(), "lcerl/transitions") >= 1; }, 20s));
  EXPECT_TRUE(WaitUntil([&] { return writers((*blind_monitor)->Topics(), "lcerl/transitions") >= 1; }, 20s))
      << "the monitor without a certificate did not even see the stranger's writer";
  EXPECT_EQ(writers((*secured_monitor)->Topics(), "lcerl/transitions"), 1u);  // the worker's, not the stranger's
  EXPECT_EQ(writers((*blind_monitor)->Topics(), "lcerl/weights"), 0u);
  EXPECT_EQ(writers((*blind_monitor)->Topics(), "lcerl/transitions"), 1u);  // the stranger's own, not the worker's
}

}  // namespace
}  // namespace lcerl::dds
