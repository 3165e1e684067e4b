#pragma once
// Who wrote a sample: the identity a consumer pairs with (writer_pairing.h).
// The DDS layer fills it from SampleInfo (the writer's GUID, opaque here) and
// discovery (its participant's name); the in-memory twin leaves it empty,
// which writer_pairing.h treats as the one local writer.

#include <array>
#include <cstdint>
#include <string>

namespace ehs::services {

// 16 bytes: a 12-byte participant prefix, then the 4-byte entity id.
using WriterId = std::array<std::uint8_t, 16>;

struct SampleOrigin {
  WriterId writer{};
  std::string participant;  // the participant's name as discovered; empty: unknown
  // Under DDS-Security: the subject of the certificate the participant
  // announced in its identity token ("CN=operator-1,O=EHS Rig"); a sample
  // from it was matched only after it authenticated with that certificate.
  std::string identity;
  bool known = false;       // false: a local writer (the in-memory bus, unit tests)
};

// "01.0f.a3.5e.c2.11.00.00.01.00.00.00": the participant part of a writer id.
std::string participant_prefix_text(const WriterId& w);

// "01.0f.a3.5e.c2.11.00.00.01.00.00.00 (ehsctl, identity CN=operator-1)": the
// sender of a sample as a fault record names it; "" for a local writer.
std::string origin_text(const SampleOrigin& o);

}  // namespace ehs::services
