#include "commands.h"

#include <algorithm>
#include <utility>

namespace volcast::cli {

namespace {
std::vector<std::pair<int, AddCommand>>& registry() {
  static std::vector<std::pair<int, AddCommand>> r;
  return r;
}
}  // namespace

CommandRegistration::CommandRegistration(int order, AddCommand add) {
  registry().emplace_back(order, add);
}

std::vector<AddCommand> registeredCommands() {
  auto r = registry();
  std::stable_sort(r.begin(), r.end(), [](auto& a, auto& b) { return a.first < b.first; });
  std::vector<AddCommand> out;
  for (auto& [order, add] : r)
    out.push_back(add);
  return out;
}

}  // namespace volcast::cli
