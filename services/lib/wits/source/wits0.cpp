#include "mwd/wits/wits0.hpp"

#include <cctype>
#include <cmath>
#include <cstdio>

namespace mwd::wits {
namespace {

core::Status invalid(const std::string& message) {
  return {core::StatusCode::kInvalidArgument, "WITS: " + message};
}

bool valid(ItemId id) {
  return id.record >= 1 && id.record <= 99 && id.item >= 1 && id.item <= 99;
}

}  // namespace

std::string item_id_text(ItemId id) {
  char text[8];
  std::snprintf(text, sizeof text, "%02u%02u", static_cast<unsigned>(id.record % 100),
                static_cast<unsigned>(id.item % 100));
  return text;
}

core::Result<ItemId> parse_item_id(const std::string& text) {
  bool digits = text.size() == 4;
  for (char c : text) digits = digits && std::isdigit(static_cast<unsigned char>(c));
  if (!digits) return invalid("item id '" + text + "' is not 4 digits");
  const ItemId id{static_cast<std::uint8_t>(std::stoi(text.substr(0, 2))),
                  static_cast<std::uint8_t>(std::stoi(text.substr(2, 2)))};
  if (!valid(id)) return invalid("item id '" + text + "' has a record or item number 0");
  return id;
}

core::Result<ItemId> item_id_from_number(int number) {
  if (number < 101 || number > 9999) {
    return invalid("item id " + std::to_string(number) + " is outside 0101..9999");
  }
  const ItemId id{static_cast<std::uint8_t>(number / 100), static_cast<std::uint8_t>(number % 100)};
  if (!valid(id)) return invalid("item id " + std::to_string(number) + " has item number 0");
  return id;
}

core::Result<Item> numeric_item(ItemId id, double value, int decimals) {
  if (!valid(id)) return invalid("item id " + item_id_text(id) + " is not valid");
  if (!std::isfinite(value)) {
    return invalid("item " + item_id_text(id) + ": value is not a finite number");
  }
  if (decimals < 0 || decimals > 9) return invalid("decimals must be 0..9");
  char text[64];
  const int n = std::snprintf(text, sizeof text, "%.*f", decimals, value);
  if (n <= 0 || n >= static_cast<int>(sizeof text)) {
    return invalid("item " + item_id_text(id) + ": value too large to write");
  }
  std::string formatted(text);
  if (formatted.find_first_not_of("-0.") == std::string::npos && formatted[0] == '-') {
    formatted.erase(0, 1);  // -0.00 is 0.00
  }
  return Item{id, formatted};
}

core::Result<Item> text_item(ItemId id, const std::string& value) {
  if (!valid(id)) return invalid("item id " + item_id_text(id) + " is not valid");
  if (value.find_first_of("\r\n") != std::string::npos || value.find("&&") != std::string::npos ||
      value.find("!!") != std::string::npos) {
    return invalid("item " + item_id_text(id) + ": text would break the record framing");
  }
  return Item{id, value};
}

core::Result<std::string> encode_record(const std::vector<Item>& items) {
  if (items.empty()) return invalid("a record needs at least one item");
  std::string out = "&&\r\n";
  for (const Item& item : items) {
    if (!valid(item.id)) return invalid("item id " + item_id_text(item.id) + " is not valid");
    out += item_id_text(item.id);
    out += item.value;
    out += "\r\n";
  }
  out += "!!\r\n";
  return out;
}

}  // namespace mwd::wits
