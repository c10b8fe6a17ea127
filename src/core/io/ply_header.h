// facexfer — PLY headers (Turk's format: "ply", format line, elements and their properties),
// read for core/io/ply_io's body readers. Internal to core/io.
#pragma once

#include "core/io/io_params.h"

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace fx::ply {

enum class Type { Int8, UInt8, Int16, UInt16, Int32, UInt32, Float32, Float64 };

//! Bytes of a value of type t.
int type_size(Type t);
bool is_integer(Type t);

struct Property {
  std::string name;
  Type type = Type::Float32;
  bool is_list = false;
  Type count_type = Type::UInt8;
};

struct Element {
  std::string name;
  std::int64_t count = 0;
  std::vector<Property> properties;
};

enum class Format { Ascii, BinaryLE, BinaryBE };

struct Header {
  Format format = Format::Ascii;
  std::vector<Element> elements;
  std::size_t body_offset = 0;  //!< where the body starts in the file
};

//! The whitespace-separated words of a line.
std::vector<std::string_view> split_words(std::string_view line);

//! The header at the start of `data`. Throws ParseError naming `name` and the line.
Header parse_header(std::string_view data, const std::string& name, const ReadParams& params);

}  // namespace fx::ply
