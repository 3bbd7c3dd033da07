// The built-in transfer functions' names, for the errors that list them.
#pragma once

#include <string>

namespace volcast {

std::string presetNameList();  // "grayscale, ct-bone, ..."

}  // namespace volcast
