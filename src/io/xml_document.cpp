#include "io/xml_document.h"

#include <pugixml.hpp>

#include "volcast/error.h"

namespace volcast::io {

const std::string* XmlElement::attribute(const std::string& key) const {
  const auto it = attributes.find(key);
  return it == attributes.end() ? nullptr : &it->second;
}

const XmlElement* XmlElement::child(const std::string& childName) const {
  for (const auto& c : children)
    if (c->name == childName) return c.get();
  return nullptr;
}

namespace {

constexpr int kMaxDepth = 64;

[[noreturn]] void fail(const std::string& file, const std::string& what) {
  throwBadInput(file, "XML", "well-formed VTK XML", what);
}

// The end of the <AppendedData ...> start tag: the XML stops there (binary follows).
std::size_t appendedDataStart(std::string_view s) {
  const std::size_t at = s.find("<AppendedData");
  if (at == std::string_view::npos) return at;
  const std::size_t gt = s.find('>', at);
  return gt == std::string_view::npos ? gt : gt + 1;
}

std::unique_ptr<XmlElement> convert(const pugi::xml_node& node, XmlElement* parent, int depth,
                                    const std::string& file) {
  if (depth > kMaxDepth) fail(file, "elements nested deeper than " + std::to_string(kMaxDepth));
  auto el = std::make_unique<XmlElement>();
  el->name = node.name();
  el->parent = parent;
  for (const pugi::xml_attribute& a : node.attributes())
    el->attributes[a.name()] = a.value();
  el->text = node.child_value();
  for (const pugi::xml_node& c : node.children()) {
    if (c.type() == pugi::node_element)
      el->children.push_back(convert(c, el.get(), depth + 1, file));
  }
  return el;
}

}  // namespace

XmlDocument parseXml(std::string_view s, const std::string& file) {
  XmlDocument doc;
  doc.appendedStart = appendedDataStart(s);
  const std::string_view xml = s.substr(0, doc.appendedStart);
  auto parsed = std::make_shared<pugi::xml_document>();
  const pugi::xml_parse_result r =
      parsed->load_buffer(xml.data(), xml.size(), pugi::parse_default, pugi::encoding_utf8);
  // Cut at <AppendedData>, the text ends with its elements still open: pugixml keeps what it
  // parsed and reports exactly that, at the last byte.
  const bool cutOpen = doc.appendedStart != std::string_view::npos &&
                       r.status == pugi::status_end_element_mismatch &&
                       std::size_t(r.offset) + 1 >= xml.size();
  if (!r && !cutOpen) {
    fail(file, std::string(r.description()) + " at byte " + std::to_string(r.offset));
  }
  const pugi::xml_node root = parsed->document_element();
  if (!root) fail(file, "no root element");
  doc.root = convert(root, nullptr, 0, file);
  doc.storage = parsed;
  return doc;
}

}  // namespace volcast::io
