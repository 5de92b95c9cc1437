// libFuzzer: the scene loader must accept or throw InputError on any text, never crash.
#include <cstdint>
#include <string>

#include "lnss/core/error.hpp"
#include "lnss/scene/scene.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    (void)lnss::scene::parseScene(text, "fuzz.toml", "/nonexistent-base");
  } catch (const lnss::InputError&) {
  }
  return 0;
}
