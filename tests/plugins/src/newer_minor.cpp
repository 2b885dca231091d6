// Built for a newer minor ABI (1.7) whose model descriptor has a field appended: accepted.
#include "common_model.hpp"

namespace {
struct DescriptorV17 {
  fluidbed_model_desc base;
  const char* future_field;
};
DescriptorV17 make() {
  DescriptorV17 d{unit_drag("test_newer_minor"), "ignored by a 1.0 host"};
  d.base.struct_size = sizeof(DescriptorV17);
  return d;
}
const DescriptorV17 kModel = make();
}  // namespace

extern "C" FLUIDBED_PLUGIN_EXPORT int fluidbed_plugin_entry(const fluidbed_host* host, uint32_t* major,
                                                            uint32_t* minor) {
  *major = 1;
  *minor = 7;
  if (host->abi_major != 1) return FLUIDBED_ABI_MISMATCH;
  return host->register_model(host->context, &kModel.base);
}
