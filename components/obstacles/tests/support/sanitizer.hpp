#pragma once
// CDIK_UNDER_SANITIZER: defined in a sanitizer build (CDIK_SANITIZE), where the malloc interposition of the
// allocation tests cannot run and timings mean nothing (the instrumentation, not the code, sets them).

#if defined(__SANITIZE_ADDRESS__)
#define CDIK_UNDER_SANITIZER 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(memory_sanitizer) || __has_feature(thread_sanitizer)
#define CDIK_UNDER_SANITIZER 1
#endif
#endif
