#pragma once
// Internal to dvm_media: the libavfilter functions the deinterlacer calls, from the
// library loaded (dlopen) the first time a video turns out to be interlaced. Debian's
// libavfilter brings 27 shared libraries of its own (speech recognition, text shaping,
// Vulkan …) that no progressive video needs; linked in, they made every `dvm track`,
// `dvm train` and `dvm batch` process start about 1.5 times slower (100 ms against 68).
//
//   const AvFilterLibrary& avfilter = AvFilter();   // throws if it cannot be loaded
//   AVFilterGraph* graph = avfilter.graph_alloc();

#include <cstdint>  // UINT64_C before libavutil's headers, which want it in C++

extern "C" {
#include <libavfilter/avfilter.h>
#include <libavfilter/buffersink.h>
#include <libavfilter/buffersrc.h>
}

namespace dvm::media {

struct AvFilterLibrary {
  decltype(&avfilter_graph_alloc) graph_alloc = nullptr;
  decltype(&avfilter_graph_free) graph_free = nullptr;
  decltype(&avfilter_get_by_name) get_by_name = nullptr;
  decltype(&avfilter_graph_create_filter) graph_create_filter = nullptr;
  decltype(&avfilter_link) link = nullptr;
  decltype(&avfilter_graph_config) graph_config = nullptr;
  decltype(&av_buffersrc_add_frame_flags) buffersrc_add_frame_flags = nullptr;
  decltype(&av_buffersink_get_frame) buffersink_get_frame = nullptr;
};

// The library of the major version dvm was built against (libavfilter.so.N), loaded on
// the first call (from any thread). Throws std::runtime_error naming the library and why
// when it cannot be loaded or lacks a function; a later call tries again.
const AvFilterLibrary& AvFilter();

}  // namespace dvm::media
