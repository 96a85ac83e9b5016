#pragma once
// The build's identity, "VERSION (git HASH[, dirty DIFFHASH])": `wbc_host --version` and every
// summary's `version`, so a sweep can refuse to mix builds (cmake/BuildVersion.cmake makes it).

namespace wbc {
const char* build_version();
}  // namespace wbc
