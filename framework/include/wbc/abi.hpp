#pragma once
// What a plugin and the host must share to exchange C++ objects: the framework ABI version and
// the compiler. Both are compiled into each side from the same macros and compared by the loader.

#include <cstdint>

namespace wbc {

// Bump on any change of a type that crosses the plugin boundary (Component, Interface, port types,
// SimBackend).
#define WBC_ABI_VERSION_NUMBER 13
inline constexpr std::uint32_t kAbiVersion = WBC_ABI_VERSION_NUMBER;

#define WBC_STR_(x) #x
#define WBC_STR(x) WBC_STR_(x)
#if defined(__clang__)
#define WBC_COMPILER_ID "clang-" WBC_STR(__clang_major__)
#elif defined(__GNUC__)
#define WBC_COMPILER_ID "gcc-" WBC_STR(__GNUC__)
#else
#define WBC_COMPILER_ID "unknown"
#endif
#ifndef WBC_BUILD_TYPE
#define WBC_BUILD_TYPE "unknown"
#endif

}  // namespace wbc
