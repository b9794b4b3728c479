#include "tests/support/xml_check.h"

#include <cctype>
#include <cstring>

namespace lcerl::testing_support {
namespace {

bool IsNameChar(char c) { return std::isalnum(static_cast<unsigned char>(c)) || std::strchr("_-.:", c) != nullptr; }

// Checks the text between markup: no '<' (the caller stops there) and only valid entities.
std::string CheckText(const std::string& text) {
  for (size_t i = 0; i < text.size(); ++i) {
    if (text[i] == '<') return "raw '<' in text or attribute";
    if (text[i] != '&') continue;
    const size_t end = text.find(';', i);
    if (end == std::string::npos) return "'&' without ';'";
    const std::string entity = text.substr(i + 1, end - i - 1);
    const bool numeric = entity.size() > 1 && entity[0] == '#';
    if (!numeric && entity != "amp" && entity != "lt" && entity != "gt" && entity != "quot" && entity != "apos")
      return "unknown entity &" + entity + ";";
    i = end;
  }
  return "";
}

// Walks the document; calls on_element for every start tag. Returns "" or the problem.
template <typename F>
std::string Walk(const std::string& xml, F on_element) {
  size_t i = 0;
  if (xml.rfind("<?xml", 0) == 0) {
    i = xml.find("?>");
    if (i == std::string::npos) return "unterminated XML declaration";
    i += 2;
  }
  std::vector<std::string> open;
  int roots = 0;
  while (i < xml.size()) {
    const size_t lt = xml.find('<', i);
    const std::string text = xml.substr(i, (lt == std::string::npos ? xml.size() : lt) - i);
    if (open.empty() && text.find_first_not_of(" \t\r\n") != std::string::npos) return "text outside the root";
    if (std::string p = CheckText(text); !p.empty()) return p;
    if (lt == std::string::npos) break;
    const size_t gt = xml.find('>', lt);
    if (gt == std::string::npos) return "unterminated tag";
    std::string tag = xml.substr(lt + 1, gt - lt - 1);
    i = gt + 1;
    if (!tag.empty() && tag[0] == '/') {
      const std::string name = tag.substr(1);
      if (open.empty() || open.back() != name) return "</" + name + "> does not close <" + (open.empty() ? "" : open.back()) + ">";
      open.pop_back();
      continue;
    }
    const bool self_closing = !tag.empty() && tag.back() == '/';
    if (self_closing) tag.pop_back();
    size_t k = 0;
    while (k < tag.size() && IsNameChar(tag[k])) ++k;
    const std::string name = tag.substr(0, k);
    if (name.empty()) return "tag without a name: <" + tag + ">";
    // Attributes: name="value" separated by white space, each name once.
    std::vector<std::string> attrs;
    while (k < tag.size()) {
      if (!std::isspace(static_cast<unsigned char>(tag[k]))) return "<" + name + ">: junk in tag";
      while (k < tag.size() && std::isspace(static_cast<unsigned char>(tag[k]))) ++k;
      if (k == tag.size()) break;
      const size_t a = k;
      while (k < tag.size() && IsNameChar(tag[k])) ++k;
      const std::string attr = tag.substr(a, k - a);
      if (attr.empty() || k + 1 >= tag.size() || tag[k] != '=' || (tag[k + 1] != '"' && tag[k + 1] != '\''))
        return "<" + name + ">: attribute not name=\"value\"";
      for (const std::string& seen : attrs)
        if (seen == attr) return "<" + name + ">: attribute " + attr + " twice";
      attrs.push_back(attr);
      const char quote = tag[k + 1];
      const size_t close = tag.find(quote, k + 2);
      if (close == std::string::npos) return "<" + name + ">: unterminated attribute value";
      if (std::string p = CheckText(tag.substr(k + 2, close - k - 2)); !p.empty()) return "<" + name + ">: " + p;
      k = close + 1;
    }
    if (open.empty() && ++roots > 1) return "more than one root element";
    on_element(name);
    if (!self_closing) open.push_back(name);
  }
  if (!open.empty()) return "<" + open.back() + "> is never closed";
  if (roots == 0) return "no root element";
  return "";
}

}  // namespace

std::string XmlProblem(const std::string& xml) {
  return Walk(xml, [](const std::string&) {});
}

std::vector<std::string> XmlElementNames(const std::string& xml) {
  std::vector<std::string> names;
  Walk(xml, [&](const std::string& name) { names.push_back(name); });
  return names;
}

}  // namespace lcerl::testing_support
