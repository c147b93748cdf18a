#pragma once
// Internal (not installed): the buffers an estimate keeps per thread from call to call.

namespace beamequip::detail {

/// The calling thread's own T, default-constructed at its first use: buffers that a repeated
/// estimate reuses instead of allocating them again (each user has a type of its own). Not
/// inlined, so that the caller holds a plain reference: a thread_local used directly costs a
/// shared library (the Python extension) a __tls_get_addr call at every use, in loops too.
template <class T>
[[gnu::noinline]] T& per_thread() {
    thread_local T value;
    return value;
}

}  // namespace beamequip::detail
