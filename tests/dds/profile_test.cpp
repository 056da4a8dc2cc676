// Profiles: a broken, missing or unknown profile is a startup error with a clear message;
// the default profile is loopback-only; every topic has its writer and reader profiles.

#include <gtest/gtest.h>

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/rtps/transport/shared_mem/SharedMemTransportDescriptor.h>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>

#include <filesystem>
#include <fstream>
#include <memory>
#include <string>

#include "dds_domain.hpp"
#include "scratch_dir.hpp"
#include "teleop/dds/participant.hpp"
#include "teleop/dds/topics.hpp"

namespace teleop::dds {
namespace {

namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;

std::string SetupMessage(const ParticipantOptions& options) {
  try {
    Participant participant{options};
  } catch (const SetupError& error) {
    return error.what();
  }
  return "";
}

TEST(Profiles, BrokenFileIsAStartupErrorNamingTheFile) {
  const test::DdsDomain domain;
  const test::ScratchDir dir{"teleop_dds_profile"};
  const auto path = dir / "broken.xml";
  std::ofstream{path} << "<?xml version=\"1.0\"?>\n<dds><profiles>\n"
                         "<participant profile_name=\"loopback\"><rtps>"
                         "<interfaceWhitelist/></rtps></participant>\n";
  ParticipantOptions options;
  options.profiles_file = path;
  options.domain_id = domain.Id();
  const std::string message = SetupMessage(options);
  EXPECT_NE(message.find(path.string()), std::string::npos) << message;
  EXPECT_NE(message.find("not a valid"), std::string::npos) << message;
}

TEST(Profiles, MissingFileIsAStartupError) {
  ParticipantOptions options;
  options.profiles_file = "/nonexistent/teleop_profiles.xml";
  const std::string message = SetupMessage(options);
  EXPECT_NE(message.find("/nonexistent/teleop_profiles.xml"), std::string::npos) << message;
  EXPECT_NE(message.find("does not exist"), std::string::npos) << message;
}

TEST(Profiles, UnknownProfileIsAStartupError) {
  const test::DdsDomain domain;
  ParticipantOptions options;
  options.profile = "no-such-profile";
  options.domain_id = domain.Id();
  const std::string message = SetupMessage(options);
  EXPECT_NE(message.find("no participant profile \"no-such-profile\""), std::string::npos)
      << message;
}

TEST(Profiles, AnInterfaceAddressThatIsNotHereIsAStartupError) {
  const test::DdsDomain domain;
  ParticipantOptions options;
  options.interface_address = "198.51.100.77";  // TEST-NET-2: not an address of this host
  options.domain_id = domain.Id();
  std::string message = SetupMessage(options);
  EXPECT_NE(message.find("not the address of an interface of this host"), std::string::npos)
      << message;
  options.interface_address = "eth0";
  message = SetupMessage(options);
  EXPECT_NE(message.find("is not an IPv4 address"), std::string::npos) << message;
}

// --discovery-server replaces the discovery-client profile's server address; a malformed one,
// or one given to a profile that has no server, is a startup error.
TEST(Profiles, TheDiscoveryServerAddressCanBeGivenAtStartup) {
  const test::DdsDomain domain;
  ParticipantOptions options;
  // Without security: these are the address overrides alone (tests/dds/security_test.cpp
  // has the credentials).
  options.profile = "discovery-client-insecure";
  options.interface_address = "127.0.0.1";  // the LAN transport, here on loopback
  options.discovery_server = "127.0.0.1:11899";
  options.domain_id = domain.Id();
  {
    Participant participant{options};
    fdds::DomainParticipantQos qos = participant.Native().get_qos();
    const auto& servers = qos.wire_protocol().builtin.discovery_config.m_DiscoveryServers;
    ASSERT_EQ(servers.size(), 1U);
    ASSERT_EQ(servers.front().metatrafficUnicastLocatorList.size(), 1U);
    const auto& locator = *servers.front().metatrafficUnicastLocatorList.begin();
    EXPECT_EQ(eprosima::fastrtps::rtps::IPLocator::toIPv4string(locator), "127.0.0.1");
    EXPECT_EQ(locator.port, 11899U);
  }
  for (const char* bad : {"127.0.0.1:0", "127.0.0.1:70000", "127.0.0.1:x", "server.local"}) {
    options.discovery_server = bad;
    const std::string message = SetupMessage(options);
    EXPECT_NE(message.find(std::string{"discovery server \""} + bad), std::string::npos)
        << message;
  }
  options.profile = "loopback";
  options.interface_address.clear();
  options.discovery_server = "127.0.0.1";
  const std::string message = SetupMessage(options);
  EXPECT_NE(message.find("has no discovery server"), std::string::npos) << message;
}

TEST(Profiles, TheDefaultProfileIsLoopbackOnly) {
  const ParticipantOptions defaults;
  EXPECT_EQ(defaults.profile, "loopback");
  EXPECT_NE(defaults.domain_id, 0U);
  LoadProfilesFile(defaults.profiles_file);
  fdds::DomainParticipantQos qos;
  ASSERT_EQ(fdds::DomainParticipantFactory::get_instance()->get_participant_qos_from_profile(
                "loopback", qos),
            ReturnCode_t::RETCODE_OK);
  EXPECT_FALSE(qos.transport().use_builtin_transports);
  ASSERT_FALSE(qos.transport().user_transports.empty());
  for (const auto& transport : qos.transport().user_transports) {
    if (auto udp = std::dynamic_pointer_cast<eprosima::fastdds::rtps::UDPv4TransportDescriptor>(transport)) {
      ASSERT_EQ(udp->interfaceWhiteList.size(), 1U);
      EXPECT_EQ(udp->interfaceWhiteList.front(), "127.0.0.1");
      EXPECT_GE(udp->maxInitialPeersRange, 10U);
    } else {
      EXPECT_NE(std::dynamic_pointer_cast<eprosima::fastdds::rtps::SharedMemTransportDescriptor>(transport), nullptr)
          << "only UDPv4 on loopback and shared memory are allowed";
    }
  }
  const auto& peers = qos.wire_protocol().builtin.initialPeersList;
  ASSERT_FALSE(peers.empty());
  for (const auto& peer : peers) {
    EXPECT_EQ(eprosima::fastrtps::rtps::IPLocator::toIPv4string(peer), "127.0.0.1");
  }
  // Fast failure detection: a participant lease of seconds, not the default 20 s.
  EXPECT_LE(qos.wire_protocol().builtin.discovery_config.leaseDuration.seconds, 3);
}

TEST(Profiles, DeploymentProfilesParseAndEveryTopicHasItsQos) {
  const test::DdsDomain domain;
  const ParticipantOptions defaults;
  LoadProfilesFile(defaults.profiles_file);
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  for (const char* name : {"lan", "discovery-client"}) {
    fdds::DomainParticipantQos qos;
    EXPECT_EQ(factory->get_participant_qos_from_profile(name, qos), ReturnCode_t::RETCODE_OK)
        << name;
  }
  // The QoS lookups need a participant; the loopback one is harmless.
  ParticipantOptions options;
  options.domain_id = domain.Id();
  Participant participant{options};
  auto* publisher = participant.Native().create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  auto* subscriber = participant.Native().create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  ASSERT_NE(publisher, nullptr);
  ASSERT_NE(subscriber, nullptr);
  for (const TopicInfo& topic : kTopics) {
    fdds::DataWriterQos writer_qos;
    fdds::DataReaderQos reader_qos;
    EXPECT_EQ(publisher->get_datawriter_qos_from_profile(std::string{topic.writer_profile},
                                                         writer_qos),
              ReturnCode_t::RETCODE_OK)
        << topic.writer_profile;
    EXPECT_EQ(subscriber->get_datareader_qos_from_profile(std::string{topic.reader_profile},
                                                          reader_qos),
              ReturnCode_t::RETCODE_OK)
        << topic.reader_profile;
    // Both sides set deadline and liveliness, or they silently do not match.
    EXPECT_EQ(writer_qos.deadline().period, reader_qos.deadline().period) << topic.short_name;
    EXPECT_EQ(writer_qos.liveliness().lease_duration, reader_qos.liveliness().lease_duration)
        << topic.short_name;
    EXPECT_EQ(writer_qos.reliability().kind, reader_qos.reliability().kind) << topic.short_name;
    EXPECT_EQ(writer_qos.durability().kind, reader_qos.durability().kind) << topic.short_name;
  }
}

}  // namespace
}  // namespace teleop::dds
