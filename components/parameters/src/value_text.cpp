#include "cdik/parameters/value_text.hpp"

#include <cctype>
#include <charconv>
#include <cstdlib>
#include <vector>

namespace cdik::parameters {
namespace {

std::string trimmed(const std::string& text) {
  const std::size_t first = text.find_first_not_of(" \t");
  if (first == std::string::npos) return {};
  return text.substr(first, text.find_last_not_of(" \t") - first + 1);
}

std::string unquoted(const std::string& text) {
  if (text.size() >= 2 && (text.front() == '"' || text.front() == '\'') && text.back() == text.front()) {
    return text.substr(1, text.size() - 2);
  }
  return text;
}

std::optional<bool> parseBool(const std::string& text) {
  if (text == "true" || text == "True" || text == "TRUE") return true;
  if (text == "false" || text == "False" || text == "FALSE") return false;
  return std::nullopt;
}

std::optional<std::int64_t> parseInteger(const std::string& text) {
  std::int64_t value = 0;
  const char* end = text.data() + text.size();
  const auto result = std::from_chars(text.data(), end, value);
  if (text.empty() || result.ec != std::errc() || result.ptr != end) return std::nullopt;
  return value;
}

std::optional<double> parseDouble(const std::string& text) {
  if (text.empty() || std::isspace(static_cast<unsigned char>(text.front()))) return std::nullopt;
  char* end = nullptr;
  const double value = std::strtod(text.c_str(), &end);
  if (end != text.c_str() + text.size()) return std::nullopt;
  return value;
}

// The elements of "[a, b, c]" (no nesting: parameter arrays are flat), or nullopt when not bracketed.
std::optional<std::vector<std::string>> splitSequence(const std::string& text) {
  if (text.size() < 2 || text.front() != '[' || text.back() != ']') return std::nullopt;
  std::vector<std::string> elements;
  const std::string inner = trimmed(text.substr(1, text.size() - 2));
  if (inner.empty()) return elements;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = inner.find(',', start);
    elements.push_back(trimmed(inner.substr(start, comma == std::string::npos ? std::string::npos : comma - start)));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return elements;
}

template <typename Element, typename Parse>
std::optional<ParameterValue> parseArray(const std::string& text, Parse parse) {
  const std::optional<std::vector<std::string>> elements = splitSequence(text);
  if (!elements) return std::nullopt;
  std::vector<Element> values;
  for (const std::string& element : *elements) {
    const auto value = parse(element);
    if (!value) return std::nullopt;
    values.push_back(static_cast<Element>(*value));
  }
  return ParameterValue{values};
}

bool looksReal(const std::string& text) {
  return text.find_first_of(".eEnN") != std::string::npos;
}

}  // namespace

std::optional<ParameterValue> parseValueAs(const std::string& raw, ParameterType type) {
  const std::string text = trimmed(raw);
  auto string_element = [](const std::string& element) { return std::optional<std::string>(unquoted(element)); };
  auto byte_element = [](const std::string& element) -> std::optional<std::uint8_t> {
    const std::optional<std::int64_t> value = parseInteger(element);
    if (!value || *value < 0 || *value > 255) return std::nullopt;
    return static_cast<std::uint8_t>(*value);
  };
  switch (type) {
    case ParameterType::kNotSet:
      return std::nullopt;
    case ParameterType::kBool:
      if (const auto value = parseBool(text)) return ParameterValue{*value};
      return std::nullopt;
    case ParameterType::kInteger:
      if (const auto value = parseInteger(text)) return ParameterValue{*value};
      return std::nullopt;
    case ParameterType::kDouble:
      if (const auto value = parseDouble(text)) return ParameterValue{*value};
      return std::nullopt;
    case ParameterType::kString:
      return ParameterValue{unquoted(text)};
    case ParameterType::kByteArray:
      return parseArray<std::uint8_t>(text, byte_element);
    case ParameterType::kBoolArray:
      return parseArray<bool>(text, parseBool);
    case ParameterType::kIntegerArray:
      return parseArray<std::int64_t>(text, parseInteger);
    case ParameterType::kDoubleArray:
      return parseArray<double>(text, parseDouble);
    case ParameterType::kStringArray:
      return parseArray<std::string>(text, string_element);
  }
  return std::nullopt;
}

ParameterValue parseValueGuessingType(const std::string& raw) {
  const std::string text = trimmed(raw);
  if (const auto value = parseBool(text)) return *value;
  if (const auto value = parseInteger(text)) return *value;
  if (looksReal(text)) {
    if (const auto value = parseDouble(text)) return *value;
  }
  if (const std::optional<std::vector<std::string>> elements = splitSequence(text); elements && !elements->empty()) {
    const ParameterType element_type = typeOf(parseValueGuessingType(elements->front()));
    const ParameterType array_type = element_type == ParameterType::kBool      ? ParameterType::kBoolArray
                                     : element_type == ParameterType::kInteger ? ParameterType::kIntegerArray
                                     : element_type == ParameterType::kDouble  ? ParameterType::kDoubleArray
                                                                               : ParameterType::kStringArray;
    if (auto value = parseValueAs(text, array_type)) return *value;
    return *parseValueAs(text, ParameterType::kStringArray);
  }
  return unquoted(text);
}

}  // namespace cdik::parameters
