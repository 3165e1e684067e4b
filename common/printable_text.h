#pragma once
// Text from a user's file made safe to print: control bytes (below 0x20, and
// 0x7f) become \xNN, so a bad or binary file cannot move the cursor, clear the
// screen or ring the terminal through an error message. Bytes from 0x80 up are
// kept (UTF-8 names stay readable).

#include <string>
#include <string_view>

namespace ehs {

std::string printable_text(std::string_view text);

}  // namespace ehs
