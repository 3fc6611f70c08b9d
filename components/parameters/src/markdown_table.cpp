#include "cdik/parameters/markdown_table.hpp"

namespace cdik::parameters {
namespace {

std::string cell(const std::string& text) {
  std::string escaped;
  for (const char c : text) {
    if (c == '|') escaped += '\\';
    escaped += c;
  }
  return escaped;
}

std::string code(const std::string& text) {
  return text.empty() ? "" : "`" + text + "`";
}

}  // namespace

std::string markdownParameterTable(const std::vector<ParameterDeclaration>& declarations) {
  std::string table =
      "| Parameter | Type | Unit | Range | Default | At run time | Description |\n"
      "| --- | --- | --- | --- | --- | --- | --- |\n";
  for (const ParameterDeclaration& declaration : declarations) {
    table += "| " + code(declaration.name) + " | " + typeName(declaration.type) + " | " + cell(declaration.unit) +
             " | " + (declaration.range ? formatRange(*declaration.range) : std::string()) + " | " +
             code(formatValue(declaration.default_value)) + " | " + (declaration.read_only ? "read-only" : "settable") +
             " | " + cell(declaration.description) + " |\n";
  }
  return table;
}

}  // namespace cdik::parameters
