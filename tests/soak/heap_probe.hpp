// Heap probes for the soak test: a count of every operator new in the
// process (the soak executable replaces the global operator new; malloc
// stays the C library's, or ASan's in the sanitizer build), and the bytes
// in use on the heap (glibc's mallinfo2, or ASan's allocator statistics).
#pragma once
#include <cstddef>
#include <cstdint>

namespace mien::soak {

// operator new calls since the start (all threads).
std::uint64_t allocations();
// Bytes the program holds on the heap now.
std::size_t heap_in_use();

}  // namespace mien::soak
