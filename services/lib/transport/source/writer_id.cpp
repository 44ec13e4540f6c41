#include <cstdio>
#include <string>

#include "mwd/transport/message_bus.hpp"

namespace mwd::transport {

std::string to_string(const WriterId& id) {
  // The participant's 12-byte prefix, then the 4-byte entity id, as Fast DDS's tools show them.
  std::string text;
  text.reserve(2 * id.size() + 1);
  char byte[3];
  for (std::size_t i = 0; i < id.size(); ++i) {
    if (i == 12) text += '|';
    std::snprintf(byte, sizeof byte, "%02x", static_cast<unsigned>(id[i]));
    text += byte;
  }
  return text;
}

}  // namespace mwd::transport
