#pragma once
// The words of a line of a text scene file (OBJ, ASCII PLY) and the numbers
// they spell, read without streams: checking a 126 MB OBJ file word by word
// through std::istringstream and strtod had taken twice as long as
// tinyobjloader's reading of it, most of it in the streams' locale
// machinery.

#include <charconv>
#include <string_view>
#include <system_error>
#include <vector>

namespace kdtrace {

// The line's words, separated by spaces, tabs or a carriage return.
inline void splitWords(std::string_view line, std::vector<std::string_view>& words) {
  words.clear();
  const auto space = [](char c) { return c == ' ' || c == '\t' || c == '\r'; };
  for (std::size_t i = 0; i < line.size();) {
    if (space(line[i])) {
      ++i;
      continue;
    }
    const std::size_t begin = i;
    while (i < line.size() && !space(line[i])) ++i;
    words.push_back(line.substr(begin, i - begin));
  }
}

// Whether the whole word is a number of type T (an integer type, or a
// floating point one, decimal or in exponent form, nan and inf included),
// with or without a leading '+'; the number in value.
template <typename T>
bool parseNumber(std::string_view word, T& value) {
  if (word.size() > 1 && word[0] == '+') word.remove_prefix(1);
  const auto [end, error] = std::from_chars(word.data(), word.data() + word.size(), value);
  return error == std::errc() && end == word.data() + word.size();
}

}  // namespace kdtrace
