#pragma once
// Work over independent items shared between two threads (the prediction's bounds: triangles,
// blocks, vertices; a file's patches simplified).
#include <cstddef>
#include <exception>
#include <thread>

namespace shadelab {

// `range(begin, end)` over [0, n): two halves on two threads when there is enough to share
// (each item independent: a triangle, a block; `least` of them at least, fewer where each is
// much work: a patch), an exception on either thrown here.
template <typename Range>
void inHalves(std::size_t n, int threads, const Range& range, std::size_t least = 2048) {
    if (n < least || threads < 2 || std::thread::hardware_concurrency() < 2) {
        range(0, n);
        return;
    }
    std::exception_ptr failure;
    std::thread other([&] {
        try {
            range(n / 2, n);
        } catch (...) {
            failure = std::current_exception();
        }
    });
    try {
        range(0, n / 2);
    } catch (...) {
        other.join();
        throw;
    }
    other.join();
    if (failure) std::rethrow_exception(failure);
}

} // namespace shadelab
