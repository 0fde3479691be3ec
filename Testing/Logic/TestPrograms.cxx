// The command-line programs, run as a user runs them: exit codes and what they print.
#include <gtest/gtest.h>

#include <string>

#include "TestSupport.h"

namespace
{
const std::string kInfo = SEGRC_INFO_PROGRAM;
const std::string kPhantom = SEGRC_PHANTOM_PROGRAM;
} // namespace

TEST(Programs, PhantomThenInfo)
{
  const std::string dir = segrc::test::ScratchDir("programs-phantom");
  std::string out;
  ASSERT_EQ(segrc::test::Run(kPhantom + " --size 64x64x32 --output " + dir, out), 0) << out;
  EXPECT_NE(out.find("phantom-vessels.tre"), std::string::npos) << out;
  ASSERT_EQ(segrc::test::Run(kInfo + " --phantom " + dir, out), 0) << out;
  for (const char* expected : { "64 x 64 x 32", "int16", "organ", "kidney", "tumour", "7 tubes", "roots: 1", "boundary voxels" })
    EXPECT_NE(out.find(expected), std::string::npos) << expected << "\n" << out;
  EXPECT_EQ(out.find("warning"), std::string::npos) << out;
}

TEST(Programs, InfoErrorsNameTheProblem)
{
  std::string out;
  EXPECT_EQ(segrc::test::Run(kInfo + " --image /nowhere/mra.nrrd", out), 1);
  EXPECT_NE(out.find("/nowhere/mra.nrrd: no such file"), std::string::npos) << out;
  EXPECT_EQ(segrc::test::Run(kInfo + " --image x.mha --bogus", out), 1);
  EXPECT_NE(out.find("unknown option --bogus"), std::string::npos) << out;
  EXPECT_EQ(segrc::test::Run(kInfo + " --image x.mha --tube-frame XYZ", out), 1);
  EXPECT_NE(out.find("LPS or RAS"), std::string::npos) << out;
  EXPECT_EQ(segrc::test::Run(kInfo, out), 2);
  EXPECT_NE(out.find("usage"), std::string::npos) << out;
  EXPECT_EQ(segrc::test::Run(kPhantom + " --output /tmp/x --size 8x8", out), 1);
  EXPECT_NE(out.find("three sizes"), std::string::npos) << out;
}

TEST(Programs, InfoRejectsABadTubeFileAndKeepsTheMessage)
{
  const std::string dir = segrc::test::ScratchDir("programs-badtube");
  std::string out;
  ASSERT_EQ(segrc::test::Run(kPhantom + " --size 32x32x16 --output " + dir, out), 0) << out;
  const std::string tre = segrc::test::WriteText(dir + "/bad.tre",
    "ObjectType = Scene\nNDims = 3\nNObjects = 1\nObjectType = Tube\nNDims = 3\nID = 4\nParentID = -1\n"
    "PointDim = x y z r\nNPoints = 2\nPoints = \n0 0 0 1\n0 0 1 -2\n");
  EXPECT_EQ(segrc::test::Run(kInfo + " --phantom " + dir + " --tubes " + tre, out), 1);
  EXPECT_NE(out.find(tre + ": tube 4 point 1 has radius -2"), std::string::npos) << out;
}
