#include "media/avfilter_library.h"

#include <dlfcn.h>

#include <stdexcept>
#include <string>
#include <type_traits>

extern "C" {
#include <libavfilter/version.h>
}

namespace dvm::media {
namespace {

AvFilterLibrary Load() {
  const std::string name = "libavfilter.so." + std::to_string(LIBAVFILTER_VERSION_MAJOR);
  // Never closed: the filter graphs it makes live as long as the readers that use them.
  void* handle = dlopen(name.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (handle == nullptr) {
    const char* why = dlerror();
    throw std::runtime_error("cannot load " + name + " (Debian package libavfilter" +
                             std::to_string(LIBAVFILTER_VERSION_MAJOR) + "): " + (why ? why : "unknown error"));
  }
  AvFilterLibrary library;
  auto resolve = [&](auto& function, const char* symbol) {
    function = reinterpret_cast<std::remove_reference_t<decltype(function)>>(dlsym(handle, symbol));
    if (function == nullptr) throw std::runtime_error(name + " has no function " + symbol);
  };
  resolve(library.graph_alloc, "avfilter_graph_alloc");
  resolve(library.graph_free, "avfilter_graph_free");
  resolve(library.get_by_name, "avfilter_get_by_name");
  resolve(library.graph_create_filter, "avfilter_graph_create_filter");
  resolve(library.link, "avfilter_link");
  resolve(library.graph_config, "avfilter_graph_config");
  resolve(library.buffersrc_add_frame_flags, "av_buffersrc_add_frame_flags");
  resolve(library.buffersink_get_frame, "av_buffersink_get_frame");
  return library;
}

}  // namespace

const AvFilterLibrary& AvFilter() {
  static const AvFilterLibrary library = Load();  // a throw leaves it for the next call
  return library;
}

}  // namespace dvm::media
