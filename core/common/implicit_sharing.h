// Containers whose copies share their elements (implicit sharing, copy on
// write), so a new version of a large immutable value copies only what it
// changes: SharedVector and SharedMap (one shared block, copied on the first
// write through a copy that shares it) and ChunkedSequence (an append-only
// sequence of shared blocks; appending never copies the blocks already there).
//
// Reading is free of synchronisation, as for any const object. A write goes
// to the elements in place only when this container is their sole holder;
// otherwise it detaches first. Writes are meant for a value that one thread
// holds and has not yet published (a scene before it is shared): a reference
// obtained through a non-const accessor must not be used after the container
// is copied.
#pragma once

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <initializer_list>
#include <iterator>
#include <memory>
#include <stdexcept>
#include <utility>
#include <vector>

namespace graft {

namespace sharing_detail {

// Whether `block` has no other holder. The count is read relaxed; the acquire
// fence then orders our writes after every access a former holder made before
// it let go (its release decrement is what we read).
template <class Block>
bool sole_holder(const std::shared_ptr<Block>& block) {
  if (block.use_count() != 1) return false;
  std::atomic_thread_fence(std::memory_order_acquire);
  return true;
}

}  // namespace sharing_detail

// A container held by shared pointer: copies share it, writes detach.
template <class Container>
class ImplicitlyShared {
 public:
  using value_type = typename Container::value_type;
  using size_type = typename Container::size_type;
  using const_iterator = typename Container::const_iterator;
  using iterator = typename Container::iterator;

  ImplicitlyShared() = default;
  ImplicitlyShared(Container contents) : block_(std::make_shared<Container>(std::move(contents))) {}  // NOLINT: implicit, as a value

  const Container& get() const { return block_ ? *block_ : nothing(); }
  operator const Container&() const { return get(); }  // NOLINT: reads as the container it wraps

  size_type size() const { return get().size(); }
  bool empty() const { return get().empty(); }
  const_iterator begin() const { return get().begin(); }
  const_iterator end() const { return get().end(); }
  const_iterator cbegin() const { return get().begin(); }
  const_iterator cend() const { return get().end(); }

  // The contents, for writing: detached from every other holder first.
  Container& mutate() {
    if (!block_) {
      block_ = std::make_shared<Container>();
    } else if (!sharing_detail::sole_holder(block_)) {
      block_ = std::make_shared<Container>(*block_);
    }
    return *block_;
  }
  iterator begin() { return mutate().begin(); }
  iterator end() { return mutate().end(); }
  void clear() { block_.reset(); }

  // Whether both hold the very same elements (no copy between them).
  bool shares_storage_with(const ImplicitlyShared& other) const { return block_ && block_ == other.block_; }

 private:
  static const Container& nothing() {
    static const Container none;
    return none;
  }
  std::shared_ptr<Container> block_;  // null while empty, so an empty one allocates nothing
};

template <class T>
class SharedVector : public ImplicitlyShared<std::vector<T>> {
  using Base = ImplicitlyShared<std::vector<T>>;

 public:
  using Base::Base;
  SharedVector() = default;
  SharedVector(std::initializer_list<T> items) : Base(std::vector<T>(items)) {}

  const T& operator[](size_t i) const { return this->get()[i]; }
  const T& at(size_t i) const { return this->get().at(i); }
  const T& front() const { return this->get().front(); }
  const T& back() const { return this->get().back(); }
  const T* data() const { return this->get().data(); }

  T& operator[](size_t i) { return this->mutate()[i]; }
  T& front() { return this->mutate().front(); }
  T& back() { return this->mutate().back(); }
  void push_back(T value) { this->mutate().push_back(std::move(value)); }
  template <class... Args>
  T& emplace_back(Args&&... args) {
    return this->mutate().emplace_back(std::forward<Args>(args)...);
  }
  void resize(size_t n) { this->mutate().resize(n); }
  void reserve(size_t n) { this->mutate().reserve(n); }
};

template <class Map>
class SharedMap : public ImplicitlyShared<Map> {
  using Base = ImplicitlyShared<Map>;

 public:
  using Base::Base;
  using key_type = typename Map::key_type;
  using mapped_type = typename Map::mapped_type;

  typename Map::const_iterator find(const key_type& key) const { return this->get().find(key); }
  size_t count(const key_type& key) const { return this->get().count(key); }
  const mapped_type& at(const key_type& key) const { return this->get().at(key); }

  mapped_type& operator[](const key_type& key) { return this->mutate()[key]; }
};

// An append-only sequence of T in shared, immutable blocks ("chunks") plus,
// at its end, a block this sequence alone holds and grows in place. A copy
// shares every block, so the next append to either starts a new block and
// never copies an old one. Small trailing blocks are merged so that each block
// is at least twice the size of the next (a binary counter): at most
// log2(size) + 1 blocks, however the elements arrived, and each element is
// copied O(log size) times over all appends.
template <class T>
class ChunkedSequence {
 public:
  using value_type = T;
  using Chunk = std::vector<T>;

  class const_iterator {
   public:
    using iterator_category = std::random_access_iterator_tag;
    using value_type = T;
    using difference_type = std::ptrdiff_t;
    using pointer = const T*;
    using reference = const T&;

    const_iterator() = default;
    const_iterator(const ChunkedSequence* sequence, size_t position) : sequence_(sequence), position_(position) {}
    reference operator*() const { return (*sequence_)[position_]; }
    pointer operator->() const { return &(*sequence_)[position_]; }
    reference operator[](difference_type n) const { return (*sequence_)[position_ + n]; }
    const_iterator& operator++() { return ++position_, *this; }
    const_iterator operator++(int) { const_iterator before = *this; ++position_; return before; }
    const_iterator& operator--() { return --position_, *this; }
    const_iterator operator--(int) { const_iterator before = *this; --position_; return before; }
    const_iterator& operator+=(difference_type n) { return position_ += n, *this; }
    const_iterator& operator-=(difference_type n) { return position_ -= n, *this; }
    friend const_iterator operator+(const_iterator it, difference_type n) { return it += n; }
    friend const_iterator operator+(difference_type n, const_iterator it) { return it += n; }
    friend const_iterator operator-(const_iterator it, difference_type n) { return it -= n; }
    friend difference_type operator-(const const_iterator& a, const const_iterator& b) {
      return static_cast<difference_type>(a.position_) - static_cast<difference_type>(b.position_);
    }
    friend bool operator==(const const_iterator& a, const const_iterator& b) { return a.position_ == b.position_; }
    friend bool operator!=(const const_iterator& a, const const_iterator& b) { return a.position_ != b.position_; }
    friend bool operator<(const const_iterator& a, const const_iterator& b) { return a.position_ < b.position_; }
    friend bool operator>(const const_iterator& a, const const_iterator& b) { return a.position_ > b.position_; }
    friend bool operator<=(const const_iterator& a, const const_iterator& b) { return a.position_ <= b.position_; }
    friend bool operator>=(const const_iterator& a, const const_iterator& b) { return a.position_ >= b.position_; }

   private:
    const ChunkedSequence* sequence_ = nullptr;
    size_t position_ = 0;
  };
  using iterator = const_iterator;  // elements are written through operator[] alone

  ChunkedSequence() = default;
  ChunkedSequence(std::vector<T> items) { append(std::move(items)); }  // NOLINT: implicit, as a value
  ChunkedSequence(std::initializer_list<T> items) : ChunkedSequence(std::vector<T>(items)) {}

  size_t size() const { return ends_.empty() ? 0 : ends_.back(); }
  bool empty() const { return ends_.empty(); }
  const T& operator[](size_t i) const {
    if (chunks_.size() == 1) return (*chunks_[0])[i];  // the usual loaded scene: one block
    const size_t c = chunk_of(i);
    return (*chunks_[c])[i - chunk_start(c)];
  }
  const T& at(size_t i) const {
    if (i >= size()) throw std::out_of_range("ChunkedSequence::at");
    return (*this)[i];
  }
  // An element for writing: its block is detached first when shared.
  T& operator[](size_t i) {
    const size_t c = chunk_of(i);
    if (!sharing_detail::sole_holder(chunks_[c])) chunks_[c] = std::make_shared<Chunk>(*chunks_[c]);
    return (*chunks_[c])[i - chunk_start(c)];
  }
  const T& front() const { return chunks_.front()->front(); }
  const T& back() const { return chunks_.back()->back(); }
  const_iterator begin() const { return {this, 0}; }
  const_iterator end() const { return {this, size()}; }
  std::vector<T> to_vector() const {
    std::vector<T> out;
    out.reserve(size());
    for (const auto& chunk : chunks_) out.insert(out.end(), chunk->begin(), chunk->end());
    return out;
  }

  // The blocks, in order: hot loops walk these rather than index each element.
  size_t chunk_count() const { return chunks_.size(); }
  const Chunk& chunk(size_t c) const { return *chunks_[c]; }
  size_t chunk_start(size_t c) const { return c == 0 ? 0 : ends_[c - 1]; }
  size_t chunk_of(size_t i) const {
    return static_cast<size_t>(std::upper_bound(ends_.begin(), ends_.end(), i) - ends_.begin());
  }

  void push_back(T value) {
    if (!chunks_.empty() && sharing_detail::sole_holder(chunks_.back())) {
      chunks_.back()->push_back(std::move(value));
      ++ends_.back();
    } else {
      add_chunk(Chunk{std::move(value)});
    }
    merge_trailing();
  }
  template <class... Args>
  void emplace_back(Args&&... args) {
    push_back(T(std::forward<Args>(args)...));
  }
  void append(std::vector<T> items) {
    if (items.empty()) return;
    if (!chunks_.empty() && sharing_detail::sole_holder(chunks_.back())) {
      Chunk& last = *chunks_.back();
      last.insert(last.end(), std::make_move_iterator(items.begin()), std::make_move_iterator(items.end()));
      ends_.back() += items.size();
    } else {
      add_chunk(std::move(items));
    }
    merge_trailing();
  }
  void clear() {
    chunks_.clear();
    ends_.clear();
  }

  friend bool operator==(const ChunkedSequence& a, const ChunkedSequence& b) {
    return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin());
  }
  friend bool operator!=(const ChunkedSequence& a, const ChunkedSequence& b) { return !(a == b); }

 private:
  void add_chunk(Chunk items) {
    const size_t n = items.size();
    chunks_.push_back(std::make_shared<Chunk>(std::move(items)));
    ends_.push_back(size() + n);
  }
  // Keeps each block at least twice the next one. The earlier block of a pair
  // grows in place when we alone hold it; otherwise both go into a new block.
  void merge_trailing() {
    while (chunks_.size() >= 2) {
      const size_t last = chunks_.size() - 1;
      if (chunks_[last - 1]->size() >= 2 * chunks_[last]->size()) return;
      std::shared_ptr<Chunk> tail = std::move(chunks_[last]);
      chunks_.pop_back();
      ends_.pop_back();
      std::shared_ptr<Chunk>& before = chunks_.back();
      if (!sharing_detail::sole_holder(before)) {
        auto merged = std::make_shared<Chunk>();
        merged->reserve(before->size() + tail->size());
        merged->insert(merged->end(), before->begin(), before->end());
        before = std::move(merged);
      }
      if (sharing_detail::sole_holder(tail)) {
        before->insert(before->end(), std::make_move_iterator(tail->begin()), std::make_move_iterator(tail->end()));
      } else {
        before->insert(before->end(), tail->begin(), tail->end());
      }
      ends_.back() += tail->size();
    }
  }

  std::vector<std::shared_ptr<Chunk>> chunks_;
  std::vector<size_t> ends_;  // ends_[c]: elements in blocks 0..c
};

}  // namespace graft
