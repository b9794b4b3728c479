// Participant: the one DDS participant of a process, configured from one place (transports, discovery,
// an optional XML profile) and tagged with the process's role, host and id, which lcerl-topics shows.
// Owns the publisher, the subscriber and the topics; destroy the writers and readers made from it first.
// Thread safety: Topic() may be called from several threads; the rest is set once at creation.
#pragma once

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>

#include <map>
#include <memory>
#include <mutex>
#include <string>

#include "common/config/lcerl_config.pb.h"
#include "common/util/status.h"

namespace lcerl::dds {

struct ParticipantOptions {
  int domain = 42;
  std::string discovery_server;   // HOST:PORT of a Fast DDS Discovery Server; empty = multicast (SIMPLE)
  bool observer = false;          // with a discovery server: learn every endpoint (SUPER_CLIENT), for monitors
  bool shm_transport = true;
  bool udp_transport = true;
  int socket_buffer_bytes = 4 << 20;
  std::string xml_profile;        // Fast DDS XML profiles file; its default participant profile is the base QoS
  std::string role;               // "learner", "worker", "coordinator", "topics", "test", ...
  std::string process_id;         // default: <hostname>-<pid>
  // DDS Security (security_identity.h): a security root or one identity's directory; empty = unsecured.
  std::string security_dir;
  std::string security_identity;  // the identity in a security root; default: DefaultSecurityIdentity(role)
};

// dds.* of a run config, with the command line's --domain / --discovery-server / --security taking precedence
// when set.
ParticipantOptions OptionsFromConfig(const config::DdsConfig& dds, std::string role, int domain_flag = -1,
                                     const std::string& discovery_server_flag = "",
                                     const std::string& security_flag = "");

class Participant {
 public:
  static StatusOr<std::unique_ptr<Participant>> Create(const ParticipantOptions& options);
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  // The topic of that name, created on first use with type_support registered under its own name.
  StatusOr<eprosima::fastdds::dds::Topic*> Topic(const std::string& name, eprosima::fastdds::dds::TypeSupport type);

  eprosima::fastdds::dds::DomainParticipant* raw() { return participant_; }
  eprosima::fastdds::dds::Publisher* publisher() { return publisher_; }
  eprosima::fastdds::dds::Subscriber* subscriber() { return subscriber_; }
  const ParticipantOptions& options() const { return options_; }

 private:
  explicit Participant(ParticipantOptions options) : options_(std::move(options)) {}
  ParticipantOptions options_;
  eprosima::fastdds::dds::DomainParticipant* participant_ = nullptr;
  eprosima::fastdds::dds::Publisher* publisher_ = nullptr;
  eprosima::fastdds::dds::Subscriber* subscriber_ = nullptr;
  std::mutex mu_;
  std::map<std::string, eprosima::fastdds::dds::Topic*> topics_;
};

// Property names carried in participant discovery (propagated), read by lcerl-topics.
inline constexpr const char* kRoleProperty = "lcerl.role";
inline constexpr const char* kHostProperty = "lcerl.host";
inline constexpr const char* kProcessProperty = "lcerl.process";

}  // namespace lcerl::dds
