// shapes/embree_handles.hpp — PRIVATE to shapes/: move-only RAII owners of Embree 3 handles.
// Never include from a public header (no RTC* type leaves shapes/).
#pragma once

#include <embree3/rtcore.h>

#include <mutex>
#include <string>
#include <utility>

#include "lnss/core/error.hpp"

namespace lnss::shapes::detail {

template <class H, void (*Release)(H)>
class EmbreeHandle {
 public:
  EmbreeHandle() = default;
  explicit EmbreeHandle(H h) : h_(h) {}
  EmbreeHandle(const EmbreeHandle&) = delete;
  EmbreeHandle& operator=(const EmbreeHandle&) = delete;
  EmbreeHandle(EmbreeHandle&& o) noexcept : h_(std::exchange(o.h_, nullptr)) {}
  EmbreeHandle& operator=(EmbreeHandle&& o) noexcept {
    if (this != &o) {
      reset();
      h_ = std::exchange(o.h_, nullptr);
    }
    return *this;
  }
  ~EmbreeHandle() { reset(); }
  void reset() {
    if (h_) Release(h_);
    h_ = nullptr;
  }
  H get() const { return h_; }
  explicit operator bool() const { return h_ != nullptr; }

 private:
  H h_ = nullptr;
};

using DeviceHandle = EmbreeHandle<RTCDevice, rtcReleaseDevice>;
using SceneHandle = EmbreeHandle<RTCScene, rtcReleaseScene>;
using GeometryHandle = EmbreeHandle<RTCGeometry, rtcReleaseGeometry>;

//! The first error reported by the device callback, kept until `throwIfError` (outside hot loops).
struct DeviceErrors {
  std::mutex mutex;
  RTCError code = RTC_ERROR_NONE;
  std::string message;

  static void callback(void* user, RTCError code, const char* str) {
    auto* self = static_cast<DeviceErrors*>(user);
    std::lock_guard<std::mutex> lock(self->mutex);
    if (self->code == RTC_ERROR_NONE) {
      self->code = code;
      self->message = str ? str : "";
    }
  }
  void throwIfError(const char* where) {
    std::lock_guard<std::mutex> lock(mutex);
    if (code != RTC_ERROR_NONE) {
      std::string m = std::string("Embree error ") + std::to_string(static_cast<int>(code)) +
                      " in " + where + ": " + message;
      code = RTC_ERROR_NONE;
      message.clear();
      throw lnss::Error(m);
    }
  }
};

}  // namespace lnss::shapes::detail
