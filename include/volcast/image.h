// A linear-light float RGBA image, row 0 at the top.
#pragma once

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <utility>
#include <vector>

namespace volcast {

namespace detail {
// Image's pixel storage: large blocks are recycled between Images of the same size
// (src/model/image_storage.cpp), so that a renderer's new frame touches no fresh pages.
void* allocateImageBytes(std::size_t bytes);
void releaseImageBytes(void* p, std::size_t bytes) noexcept;
}  // namespace detail

class Image {
 public:
  struct Uninitialised {};

  Image() = default;
  Image(int width, int height) : Image(width, height, Uninitialised{}) {
    std::fill(rgba_.begin(), rgba_.end(), 0.0f);
  }
  // Pixels left unset, for renderers that write every one (saves a pass over the image).
  Image(int width, int height, Uninitialised)
      : width_(width), height_(height), rgba_(std::size_t(width) * height * 4) {}

  int width() const noexcept { return width_; }
  int height() const noexcept { return height_; }
  float* data() noexcept { return rgba_.data(); }
  const float* data() const noexcept { return rgba_.data(); }
  std::array<float, 4> at(int x, int y) const noexcept {
    const float* p = &rgba_[(std::size_t(y) * width_ + x) * 4];
    return {p[0], p[1], p[2], p[3]};
  }
  std::size_t floatCount() const noexcept { return rgba_.size(); }

 private:
  // Default-initialises (leaves floats unset) where std::allocator would zero them; storage
  // from detail::allocateImageBytes.
  template <class T>
  struct NoInit : std::allocator<T> {
    template <class U>
    struct rebind {
      using other = NoInit<U>;
    };
    NoInit() = default;
    template <class U>
    NoInit(const NoInit<U>&) noexcept {}
    T* allocate(std::size_t n) {
      return static_cast<T*>(detail::allocateImageBytes(n * sizeof(T)));
    }
    void deallocate(T* p, std::size_t n) noexcept { detail::releaseImageBytes(p, n * sizeof(T)); }
    template <class U>
    void construct(U* p) noexcept {
      ::new (static_cast<void*>(p)) U;
    }
    template <class U, class... A>
    void construct(U* p, A&&... a) {
      ::new (static_cast<void*>(p)) U(std::forward<A>(a)...);
    }
  };
  int width_ = 0, height_ = 0;
  std::vector<float, NoInit<float>> rgba_;
};

// sRGB encoding of a linear value in [0,1] (8-bit PNG output is sRGB-encoded).
float linearToSrgb(float v) noexcept;
float srgbToLinear(float v) noexcept;

// What an 8-bit PNG stores: RGBA bytes, row 0 at the top, straight alpha, sRGB-encoded colour.
std::vector<uint8_t> toSrgba8(const Image& image);

}  // namespace volcast
