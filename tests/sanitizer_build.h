// SHEARLAB_UNDER_ASAN is defined when this test binary is built with AddressSanitizer, for the
// few tests that cannot run there (GCC and clang announce it differently).
#pragma once
#if defined(__SANITIZE_ADDRESS__)
#define SHEARLAB_UNDER_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define SHEARLAB_UNDER_ASAN 1
#endif
#endif
