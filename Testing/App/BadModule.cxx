// A module built for another interface version: hosts must refuse it without creating it.
#include <cstdlib>

#include "SegmentedRayCastPluginAPI.h"

extern "C"
{
  int segrc_module_interface_version()
  {
    return 999;
  }
  segrc::plugin::Module* segrc_module_create()
  {
    std::abort(); // a host that calls this has ignored the version
  }
  void segrc_module_destroy(segrc::plugin::Module*) {}
}
