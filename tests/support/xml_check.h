// A minimal XML well-formedness check for tests: one root element, balanced and properly nested tags, quoted
// attributes, no raw '<' in text or attributes, every '&' the start of a predefined or numeric entity.
// Enough for what the project writes (no DTDs, CDATA or comments). Returns "" when well-formed, else what is wrong.
#pragma once

#include <string>
#include <vector>

namespace lcerl::testing_support {

std::string XmlProblem(const std::string& xml);

// Names of every element in document order (to check that the expected parts are there).
std::vector<std::string> XmlElementNames(const std::string& xml);

}  // namespace lcerl::testing_support
