// A small XML tag scanner for VTK's XML files: elements, attributes and text, up to the start
// of <AppendedData> (whose content is binary and is not XML).
#pragma once

#include <cstddef>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace volcast::io {

struct XmlElement {
  std::string name;
  std::map<std::string, std::string> attributes;
  std::string_view text;  // content between the start and end tags (children included)
  std::vector<std::unique_ptr<XmlElement>> children;
  XmlElement* parent = nullptr;

  const std::string* attribute(const std::string& key) const;
  const XmlElement* child(const std::string& childName) const;
};

struct XmlDocument {
  std::unique_ptr<XmlElement> root;
  // Offset of the first byte after the start tag of <AppendedData ...>, or npos.
  std::size_t appendedStart = std::string_view::npos;
};

// Parses the document; stops at <AppendedData>. Throws BadInput naming the file.
XmlDocument parseXml(std::string_view text, const std::string& file);

}  // namespace volcast::io
