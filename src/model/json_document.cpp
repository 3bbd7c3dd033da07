#include "model/json_document.h"

#include "volcast/error.h"
#include "volcast/json_limits.h"

namespace volcast {

nlohmann::json parseJsonDocument(std::string_view text, const std::string& source,
                                 const std::string& expected) {
  checkJsonNesting(text, source);
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throwBadInput(source, "JSON", expected, e.what());
  }
}

}  // namespace volcast
