// A correct handshake that registers no model.
#include <fluidbed/plugin_sdk.hpp>

extern "C" FLUIDBED_PLUGIN_EXPORT int fluidbed_plugin_entry(const fluidbed_host* host, uint32_t* major,
                                                            uint32_t* minor) {
  return fluidbed::sdk::register_models(host, major, minor, {});
}
