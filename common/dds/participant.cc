#include "common/dds/participant.h"

#include <arpa/inet.h>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>
#include <netdb.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include "common/dds/fastdds_log.h"
#include "common/dds/security_identity.h"
#include "common/util/log.h"
#include "idl/lcerlTypeObject.h"

namespace lcerl::dds {
namespace fdds = eprosima::fastdds::dds;
namespace rtps = eprosima::fastrtps::rtps;

namespace {

// The SHM segment must hold the largest sample: a Humanoid task (actor + 256 states) is about 700 KB,
// above Fast DDS's 512 KB default.
constexpr uint32_t kShmSegmentBytes = 16u << 20;

StatusOr<std::pair<std::string, uint16_t>> ResolveHostPort(const std::string& host_port) {
  size_t colon = host_port.rfind(':');
  if (colon == std::string::npos) return Status::InvalidArgument("discovery server '" + host_port + "': expected HOST:PORT");
  const std::string host = host_port.substr(0, colon);
  const int port = std::atoi(host_port.c_str() + colon + 1);
  if (port <= 0 || port > 65535) return Status::InvalidArgument("discovery server '" + host_port + "': bad port");
  addrinfo hints{};
  hints.ai_family = AF_INET;
  addrinfo* found = nullptr;
  if (getaddrinfo(host.c_str(), nullptr, &hints, &found) != 0 || found == nullptr)
    return Status::InvalidArgument("discovery server '" + host_port + "': cannot resolve host '" + host + "'");
  char ip[INET_ADDRSTRLEN] = {0};
  inet_ntop(AF_INET, &reinterpret_cast<sockaddr_in*>(found->ai_addr)->sin_addr, ip, sizeof(ip));
  freeaddrinfo(found);
  return std::make_pair(std::string(ip), static_cast<uint16_t>(port));
}

std::string HostName() {
  char host[256] = {0};
  gethostname(host, sizeof(host) - 1);
  return host;
}

}  // namespace

ParticipantOptions OptionsFromConfig(const config::DdsConfig& dds, std::string role, int domain_flag,
                                     const std::string& discovery_server_flag, const std::string& security_flag) {
  ParticipantOptions o;
  o.domain = domain_flag >= 0 ? domain_flag : dds.domain();
  o.discovery_server = discovery_server_flag.empty() ? dds.discovery_server() : discovery_server_flag;
  o.shm_transport = dds.shm_transport();
  o.udp_transport = dds.udp_transport();
  o.socket_buffer_bytes = dds.socket_buffer_bytes();
  o.xml_profile = dds.xml_profile();
  o.security_dir = security_flag.empty() ? dds.security_dir() : security_flag;
  o.role = std::move(role);
  return o;
}

StatusOr<std::unique_ptr<Participant>> Participant::Create(const ParticipantOptions& options) {
  if (options.domain < 0 || options.domain > 232)
    return Status::InvalidArgument("DDS domain " + std::to_string(options.domain) + " is outside [0, 232]");
  if (!options.shm_transport && !options.udp_transport)
    return Status::InvalidArgument("DDS: both SHM and UDP transports are off");
  RouteFastDdsLogToSpdlog();
  std::unique_ptr<Participant> self(new Participant(options));
  if (self->options_.process_id.empty()) self->options_.process_id = DefaultProcessId();

  auto* factory = fdds::DomainParticipantFactory::get_instance();
  if (!options.xml_profile.empty() &&
      factory->load_XML_profiles_file(options.xml_profile) != ReturnCode_t::RETCODE_OK)
    return Status::InvalidArgument("DDS XML profile '" + options.xml_profile + "' could not be loaded");

  fdds::DomainParticipantQos qos = factory->get_default_participant_qos();
  qos.name("lcerl-" + options.role + "-" + self->options_.process_id);
  qos.properties().properties().emplace_back(kRoleProperty, options.role, true);
  qos.properties().properties().emplace_back(kHostProperty, HostName(), true);
  qos.properties().properties().emplace_back(kProcessProperty, self->options_.process_id, true);
  if (!options.security_dir.empty()) {
    // Fast DDS 2.9 (Debian 12's) cannot run EDP through a secured discovery server (eProsima completed it in 2.10):
    // the roles would never match. Refuse at start rather than hang.
    if (!options.discovery_server.empty())
      return Status::InvalidArgument("DDS Security with a discovery server needs Fast DDS 2.10 or newer (this is 2.9): "
                                     "use multicast discovery, or initial peers in dds.xml_profile (docs/deploy.md)");
    const std::string identity =
        options.security_identity.empty() ? DefaultSecurityIdentity(options.role) : options.security_identity;
    auto secured = LoadSecurityIdentity(options.security_dir, identity);
    if (!secured.ok()) return secured.status();
    AddSecurityProperties(*secured, &qos.properties());
    spdlog::debug("DDS Security on: identity {} ({})", secured->subject, secured->dir);
  }

  if (options.xml_profile.empty()) {
    // Transports: SHM for processes on one host, UDP with large socket buffers for other hosts
    // (dds-notes: default buffers lost 293 of 300 large samples at 100 Hz).
    qos.transport().use_builtin_transports = false;
    if (options.shm_transport) {
      auto shm = std::make_shared<eprosima::fastdds::rtps::SharedMemTransportDescriptor>();
      shm->segment_size(kShmSegmentBytes);
      qos.transport().user_transports.push_back(shm);
    }
    if (options.udp_transport) {
      auto udp = std::make_shared<eprosima::fastdds::rtps::UDPv4TransportDescriptor>();
      udp->sendBufferSize = options.socket_buffer_bytes;
      udp->receiveBufferSize = options.socket_buffer_bytes;
      qos.transport().user_transports.push_back(udp);
    }
    qos.transport().send_socket_buffer_size = options.socket_buffer_bytes;
    qos.transport().listen_socket_buffer_size = options.socket_buffer_bytes;
  }

  if (!options.discovery_server.empty()) {
    auto resolved = ResolveHostPort(options.discovery_server);
    if (!resolved.ok()) return resolved.status();
    auto& discovery = qos.wire_protocol().builtin.discovery_config;
    discovery.discoveryProtocol = options.observer ? rtps::DiscoveryProtocol_t::SUPER_CLIENT
                                                   : rtps::DiscoveryProtocol_t::CLIENT;
    rtps::RemoteServerAttributes server;
    // Server id 0, as started by `fastdds discovery -i 0`.
    rtps::get_server_client_default_guidPrefix(0, server.guidPrefix);
    rtps::Locator_t locator;
    rtps::IPLocator::setIPv4(locator, resolved->first);
    locator.port = resolved->second;
    server.metatrafficUnicastLocatorList.push_back(locator);
    discovery.m_DiscoveryServers.push_back(server);
    // A client's own locators need UDP; SHM alone cannot reach a server on another host.
    if (!options.udp_transport && options.xml_profile.empty())
      return Status::InvalidArgument("DDS: a discovery server needs the UDP transport");
  }

  self->participant_ = factory->create_participant(options.domain, qos);
  if (self->participant_ == nullptr)
    return Status::Unavailable("DDS participant could not be created on domain " + std::to_string(options.domain) +
                               " (Fast DDS reports only 'initialization error'; check the XML profile, "
                               "the discovery server address, and /dev/shm space: `fastdds shm clean`" +
                               (options.security_dir.empty() ? std::string(")")
                                                             : "; with DDS Security, Fast DDS's log above says why)"));
  self->publisher_ = self->participant_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  self->subscriber_ = self->participant_->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  if (self->publisher_ == nullptr || self->subscriber_ == nullptr)
    return Status::Unavailable("DDS publisher/subscriber could not be created");
  spdlog::debug("DDS participant on domain {} ({}{})", options.domain,
                options.discovery_server.empty() ? "multicast discovery" : "discovery server ",
                options.discovery_server);
  return self;
}

Participant::~Participant() {
  if (participant_ == nullptr) return;
  // Writers and readers were deleted by their owners; what remains is ours.
  participant_->delete_contained_entities();
  fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
}

StatusOr<fdds::Topic*> Participant::Topic(const std::string& name, fdds::TypeSupport type) {
  std::lock_guard<std::mutex> lock(mu_);
  if (auto it = topics_.find(name); it != topics_.end()) return it->second;
  // Type information is filled from the TypeObjectFactory at registration: register ours there first, or
  // writers announce no type and generic tools cannot decode them.
  static std::once_flag type_objects_registered;
  std::call_once(type_objects_registered, [] { registerlcerlTypes(); });
  const std::string type_name = type.get_type_name();
  if (participant_->find_type(type_name).empty() && type.register_type(participant_) != ReturnCode_t::RETCODE_OK)
    return Status::Internal("DDS type " + type_name + " could not be registered");
  fdds::Topic* topic = participant_->create_topic(name, type_name, fdds::TOPIC_QOS_DEFAULT);
  if (topic == nullptr) return Status::Internal("DDS topic " + name + " could not be created");
  topics_[name] = topic;
  return topic;
}

}  // namespace lcerl::dds
