// Reports ABI 2.0 but registers a model anyway and claims success: the host must discard it.
#include "common_model.hpp"

static const fluidbed_model_desc kModel = unit_drag("test_abi2_model");

extern "C" FLUIDBED_PLUGIN_EXPORT int fluidbed_plugin_entry(const fluidbed_host* host, uint32_t* major,
                                                            uint32_t* minor) {
  *major = 2;
  *minor = 0;
  host->register_model(host->context, &kModel);
  return FLUIDBED_OK;
}
