#pragma once
// Which of a remote endpoint's announced locators this process's writers and
// readers send to, when the transports are shared memory + UDP (rig
// transport SHARED_MEMORY): shared memory alone whenever the remote endpoint
// offers it, UDP only to endpoints that offer no shared memory (another host,
// a UDP-only recorder or container).
//
// Fast DDS 2.9.1 sends to every locator of every transport: a reader on this
// host that announces a shared-memory and a UDP locator gets each sample
// twice, once per transport, unless the endpoint has external locators
// (ExternalLocatorsProcessor::filter_remote_locators keeps only the best
// heuristic class when the list is not empty; eProsima/Fast-DDS#3655, in
// 2.9.2, makes the participant's list the default). Measured: with data-
// sharing off (payloads signed or encrypted) every loop sample also crossed
// UDP loopback, 5.4 datagrams per lockstep step (docs/benchmarks.md).
//
// The list has externality 0 only, which Fast DDS never announces: it
// changes where this endpoint sends, not what it offers.

#include <fastdds/rtps/attributes/ExternalLocators.hpp>

namespace ehs::services {

// Cost classes of the list (lower is preferred). Fast DDS ranks a remote
// shared-memory locator at externality 0, cost 0, and a loopback UDP one at
// externality 0, cost 1.
inline constexpr unsigned kSharedMemoryCost = 0;
inline constexpr unsigned kUdpCost = 1;

// {externality 0: {kSharedMemoryCost: [a shared-memory class marker],
//                  kUdpCost: [every UDPv4 address (mask 0)]}}.
eprosima::fastdds::rtps::ExternalLocators prefer_shared_memory();

}  // namespace ehs::services
