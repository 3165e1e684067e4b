#pragma once
// CDR bytes of a topic type exactly as Fast DDS puts them on the wire: what the
// generated PubSubType::serialize writes (a 4-byte encapsulation header, then
// classic CDR in the host's little-endian order), done with the generated
// type's own serialize() and fastcdr, without the DDS library. A services test
// checks the bytes equal PubSubType::serialize's for every topic type.

#include <string>
#include <string_view>

#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>
#include <fastcdr/exceptions/Exception.h>

namespace ehs::recording {

template <class M>
std::string to_cdr(const M& m) {
  std::string out(M::getCdrSerializedSize(m) + 4, '\0');  // + encapsulation
  eprosima::fastcdr::FastBuffer buffer(out.data(), out.size());
  eprosima::fastcdr::Cdr cdr(buffer, eprosima::fastcdr::Cdr::DEFAULT_ENDIAN,
                             eprosima::fastcdr::Cdr::DDS_CDR);
  cdr.serialize_encapsulation();
  m.serialize(cdr);
  out.resize(cdr.getSerializedDataLength());
  return out;
}

// False when the bytes are not a complete M (too short, a string too long).
template <class M>
bool from_cdr(std::string_view bytes, M& m) {
  try {
    eprosima::fastcdr::FastBuffer buffer(const_cast<char*>(bytes.data()), bytes.size());
    eprosima::fastcdr::Cdr cdr(buffer, eprosima::fastcdr::Cdr::DEFAULT_ENDIAN,
                               eprosima::fastcdr::Cdr::DDS_CDR);
    cdr.read_encapsulation();
    m.deserialize(cdr);
    return true;
  } catch (const eprosima::fastcdr::exception::Exception&) {
    return false;
  }
}

}  // namespace ehs::recording
