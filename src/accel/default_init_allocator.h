#pragma once
// An allocator whose vectors default-initialise what they grow by rather
// than value-initialise it: for a type with a trivial default constructor
// resize() then writes nothing, so that the memory is first touched (its
// pages faulted in) by whoever fills it, on several threads at once if
// they fill it so.

#include <memory>
#include <new>
#include <utility>

namespace kdtrace {

template <typename T>
class DefaultInitAllocator : public std::allocator<T> {
public:
  template <typename U>
  struct rebind {
    using other = DefaultInitAllocator<U>;
  };

  DefaultInitAllocator() = default;
  template <typename U>
  DefaultInitAllocator(const DefaultInitAllocator<U>&) noexcept {}

  template <typename U>
  void construct(U* p) noexcept(noexcept(::new (static_cast<void*>(p)) U)) {
    ::new (static_cast<void*>(p)) U;
  }
  template <typename U, typename... Args>
  void construct(U* p, Args&&... args) {
    ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
  }
};

}  // namespace kdtrace
