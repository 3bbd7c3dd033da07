// Whether this build runs under AddressSanitizer (the sanitize preset builds the CLI and the
// tests alike): the address space cannot be limited there (ASan reserves terabytes of shadow),
// memory use is higher and freed memory stays resident in its quarantine.
#pragma once

namespace volcast::testing {

#if defined(__SANITIZE_ADDRESS__)
inline constexpr bool kSanitized = true;
#else
inline constexpr bool kSanitized = false;
#endif

}  // namespace volcast::testing
