#pragma once
// The documentation table of a parameter declaration list (README.md's table is this function's output,
// checked by a test, so the documentation cannot drift from the declaration).

#include <string>
#include <vector>

#include "cdik/parameters/parameter_declaration.hpp"

namespace cdik::parameters {

/// A GitHub-flavoured Markdown table, one row per declaration in order, ending with a newline.
std::string markdownParameterTable(const std::vector<ParameterDeclaration>& declarations);

}  // namespace cdik::parameters
