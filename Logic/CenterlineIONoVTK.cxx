// Built instead of CenterlineIO.cxx when the project is configured without VTK.
#include "Error.h"
#include "TubeTreeIOPrivate.h"

namespace segrc
{

VesselTree ReadCenterlineFile(const std::string& path, const TubeReadOptions&)
{
  throw Error(path +
              ": reading .vtp/.vtk centrelines needs VTK; this build has SEGRC_WITH_VTK=OFF");
}

} // namespace segrc
