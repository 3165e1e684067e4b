#include "services/pubsub/locator_preference.h"

#include <cstdint>

#include <fastdds/rtps/common/LocatorWithMask.hpp>

namespace ehs::services {

eprosima::fastdds::rtps::ExternalLocators prefer_shared_memory() {
  using eprosima::fastdds::rtps::LocatorWithMask;
  LocatorWithMask shm;  // its address is never compared at externality 0
  shm.kind = LOCATOR_KIND_SHM;
  shm.mask(0);
  LocatorWithMask any_udp;
  any_udp.kind = LOCATOR_KIND_UDPv4;
  any_udp.mask(0);  // matches every UDPv4 address: ranked with loopback, after shared memory
  eprosima::fastdds::rtps::ExternalLocators list;
  list[0][static_cast<std::uint8_t>(kSharedMemoryCost)].push_back(shm);
  list[0][static_cast<std::uint8_t>(kUdpCost)].push_back(any_udp);
  return list;
}

}  // namespace ehs::services
