// gltf::parse on any bytes (a .glb, or .gltf JSON with data: URIs): no crash, no sanitizer
// report, no hang; an error names the input; a clip it reads is valid, and reading the same
// bytes again gives the same clip (the reader keeps no state).
#include <cstdint>
#include <string>

#include "fuzz_support.h"
#include "io/gltf_source.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  // Limits small enough that one input cannot ask for more than the fuzzer's memory limit.
  keyfit::gltf::ReadLimits limits;
  limits.max_samples = 1 << 22;
  limits.max_elements = 1 << 20;
  const std::string bytes(keyfit_fuzz::as_text(data, size));
  // No folder: a relative buffer URI names a file that is not there, an error like any other.
  const std::string name = "/nonexistent-keyfit-fuzz/fuzz.glb";
  keyfit::Result<keyfit::Clip> clip = keyfit::gltf::parse(bytes, name, limits);
  if (!clip) {
    keyfit_fuzz::check_error(clip.error(), name);
    return 0;
  }
  keyfit_fuzz::check_clip(*clip, [&](const keyfit::Clip&) {
    return keyfit::gltf::parse(bytes, name, limits);
  });
  return 0;
}
