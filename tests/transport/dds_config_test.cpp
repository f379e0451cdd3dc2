// DdsConfig's deployment settings are checked when the DdsBus is made, before any participant
// exists: a bad discovery-server list or interface address throws std::invalid_argument naming
// the field (docs/DEPLOY.md). The discovery server's XML carries the prefix of its id.
#include "swarmnav/process/discovery_server.hpp"
#include "swarmnav/transport/dds_bus.hpp"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

namespace swarmnav::transport {
namespace {

std::string construction_error(const DdsConfig& cfg) {
  try {
    DdsBus bus(BusRole::agent(1), cfg);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(DdsConfigCheck, MoreServersThanServerIdsIsRejected) {
  DdsConfig cfg;
  for (int i = 0; i <= kMaxDiscoveryServers; ++i)
    cfg.discovery_server += (i ? "," : "") + std::string("127.0.0.1:") + std::to_string(11811 + i);
  EXPECT_NE(construction_error(cfg).find("DdsConfig.discovery_server"), std::string::npos);
}

TEST(DdsConfigCheck, ServerThatIsNotAnIpv4AddressIsRejected) {
  DdsConfig cfg;
  cfg.discovery_server = "127.0.0.1:11811,groundstation:11811";
  EXPECT_NE(construction_error(cfg).find("not an IPv4 address"), std::string::npos);
}

TEST(DdsConfigCheck, WildcardInterfaceIsRejected) {
  DdsConfig cfg;
  cfg.interface_address = "0.0.0.0";
  EXPECT_NE(construction_error(cfg).find("DdsConfig.interface_address"), std::string::npos);
}

TEST(DiscoveryServerXml, CarriesThePrefixOfItsIdAndOnlyItsAddress) {
  const std::string xml = process::discovery_server_xml("10.231.7.2", 11811, 1);
  EXPECT_NE(xml.find("<prefix>44.53.01.5f.45.50.52.4f.53.49.4d.41</prefix>"), std::string::npos) << xml;
  EXPECT_NE(xml.find("<address>10.231.7.2</address><port>11811</port>"), std::string::npos) << xml;
  EXPECT_EQ(xml.find("0.0.0.0"), std::string::npos) << xml;
  EXPECT_THROW(process::discovery_server_xml("10.231.7.2", 11811, kMaxDiscoveryServers), std::invalid_argument);
}

}  // namespace
}  // namespace swarmnav::transport
