#pragma once
// WITS level 0 (Wellsite Information Transfer Specification, ASCII): a record is the line
// "&&", one line per item — its 4-digit id (2-digit record number, 2-digit item number, so
// record 7 item 13 is "0713") followed at once by the value — and the line "!!". Lines end in
// CR LF. Receivers (EDR, rig-floor displays) read any subset of items, in any order.
//
// What can fail: the encoders refuse (kInvalidArgument) an item id outside 0101..9999 (record or
// item number 0), a value that is NaN or infinite (never sent as a number: the item is left
// out by the callers), text with a CR, LF or "&&"/"!!" that would break the framing, and a
// record with no items.

#include <cstdint>
#include <string>
#include <vector>

#include "mwd/core/status.hpp"

namespace mwd::wits {

struct ItemId {
  std::uint8_t record = 0;  // 1..99
  std::uint8_t item = 0;    // 1..99
};

// "0713" from {7, 13}; parse_item_id("0713") -> {7, 13}.
std::string item_id_text(ItemId id);
core::Result<ItemId> parse_item_id(const std::string& text);
core::Result<ItemId> item_id_from_number(int number);  // 713 -> {7, 13}

struct Item {
  ItemId id;
  std::string value;  // already formatted
};

// A numeric item with `decimals` digits after the point (fixed notation, '-' for negatives).
core::Result<Item> numeric_item(ItemId id, double value, int decimals);
core::Result<Item> text_item(ItemId id, const std::string& value);

// The record's bytes: "&&\r\n" + "<id><value>\r\n"... + "!!\r\n".
core::Result<std::string> encode_record(const std::vector<Item>& items);

}  // namespace mwd::wits
