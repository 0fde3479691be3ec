// Writes a small phantom with the installed Logic library, reads it back and checks what it got.
#include <iostream>

#include <segrc/BoundaryVoxels.h>
#include <segrc/Phantom.h>
#include <segrc/Study.h>

int main(int argc, char** argv)
{
  if (argc != 2)
  {
    std::cerr << "usage: segrc_consumer FOLDER\n";
    return 2;
  }
  const segrc::Phantom phantom = segrc::MakePhantom({ 32, 32, 16 });
  const segrc::StudyFiles files = segrc::WritePhantom(phantom, argv[1]);
  const segrc::Study study = segrc::LoadStudy(files);
  const segrc::BoundaryVoxels boundary = segrc::ExtractBoundaryVoxels(study.labels);
  const bool ok = study.labels.Objects().size() == 3 && study.tubes.Tubes().size() == 7 &&
                  !boundary.indices.empty();
  std::cout << "consumer: " << study.labels.Objects().size() << " objects, "
            << study.tubes.Tubes().size() << " tubes, " << boundary.indices.size()
            << " boundary voxels: " << (ok ? "ok" : "WRONG") << "\n";
  return ok ? 0 : 1;
}
