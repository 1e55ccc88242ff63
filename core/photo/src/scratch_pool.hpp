#pragma once
// (Private to apathy::photo.) Per-pixel buffers handed from one edit to the next. An edit step at
// 1024 x 1024 fills about 150 MB of rasters, masks and copies; taken fresh from the system each
// time, their pages cost more than the passes that fill them (the first touch of each page was
// 64% of an edit step), so a PhotoEditor keeps a pool, each edit borrows from it and gives back.
#include <Eigen/Core>
#include <algorithm>
#include <cstdint>
#include <mutex>
#include <tuple>
#include <vector>

namespace apathy::photo_detail {

class ScratchPool {
public:
    /// A vector of n copies of `value`, in the smallest free buffer that holds n (a fresh one when
    /// none does). Safe from several threads: each gets a buffer of its own.
    template <class T>
    std::vector<T> take(size_t n, const T& value) {
        std::vector<T> out = take_buffer<T>(n);
        out.assign(n, value);
        return out;
    }
    /// A vector of n elements whose values are left as a previous user left them: for a buffer
    /// that is written in full before it is read.
    template <class T>
    std::vector<T> take_for_overwrite(size_t n) {
        std::vector<T> out = take_buffer<T>(n);
        out.resize(n);
        return out;
    }
    /// Back to the pool (the largest few of each type are kept).
    template <class T>
    void give(std::vector<T>&& buffer) {
        if (buffer.capacity() == 0) return;
        const std::lock_guard<std::mutex> lock(mutex_);
        List<T>& free = std::get<List<T>>(free_);
        free.push_back(std::move(buffer));
        if (free.size() > kMostPerType)
            free.erase(
                std::min_element(free.begin(), free.end(), [](const auto& a, const auto& b) { return a.capacity() < b.capacity(); }));
    }

private:
    template <class T>
    using List = std::vector<std::vector<T>>;
    // The smallest free buffer that holds n (empty when none does), as its last user left it.
    template <class T>
    std::vector<T> take_buffer(size_t n) {
        const std::lock_guard<std::mutex> lock(mutex_);
        List<T>& free = std::get<List<T>>(free_);
        auto best = free.end();
        for (auto it = free.begin(); it != free.end(); ++it)
            if (it->capacity() >= n && (best == free.end() || it->capacity() < best->capacity())) best = it;
        if (best == free.end()) return {};
        std::vector<T> out = std::move(*best);
        free.erase(best);
        return out;
    }
    static constexpr size_t kMostPerType = 16;  // an edit holds a dozen masks at once
    std::mutex mutex_;
    std::tuple<List<char>, List<uint8_t>, List<uint16_t>, List<int>, List<float>, List<Eigen::Vector3f>, List<Eigen::Vector3d>> free_;
};

/// A buffer borrowed from a pool for one scope.
template <class T>
class Scratch {
public:
    Scratch(ScratchPool& pool, size_t n, const T& value) : pool_(pool), buffer_(pool.take<T>(n, value)) {}
    /// n elements to be written in full before they are read (take_for_overwrite).
    Scratch(ScratchPool& pool, size_t n) : pool_(pool), buffer_(pool.take_for_overwrite<T>(n)) {}
    ~Scratch() { pool_.give(std::move(buffer_)); }
    Scratch(const Scratch&) = delete;
    Scratch& operator=(const Scratch&) = delete;
    std::vector<T>& operator*() { return buffer_; }
    const std::vector<T>& operator*() const { return buffer_; }
    T& operator[](size_t i) { return buffer_[i]; }
    const T& operator[](size_t i) const { return buffer_[i]; }

private:
    ScratchPool& pool_;
    std::vector<T> buffer_;
};

}  // namespace apathy::photo_detail
