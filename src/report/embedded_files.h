// Files compiled into the binary (cmake/embed_files.cmake): the vendored
// chart library (third_party/vega/), so that the binary alone writes a
// self-contained report page.
#pragma once

#include <cstddef>
#include <string>

namespace posebudget {

struct EmbeddedFile {
  const char* name;  // file name, e.g. "vega.min.js"
  const unsigned char* data;
  std::size_t size;
  std::string text() const { return std::string(reinterpret_cast<const char*>(data), size); }
};

// vega.min.js, vega-lite.min.js, vega-embed.min.js, in load order.
extern const EmbeddedFile kEmbeddedFiles[];
extern const int kEmbeddedFileCount;

}  // namespace posebudget
