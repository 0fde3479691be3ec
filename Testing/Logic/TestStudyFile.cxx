// A study file (.segrc) names a study's files, one option per line, relative to its folder;
// a bad one is refused with the file and line named.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "Error.h"
#include "Phantom.h"
#include "StudyOptions.h"
#include "TestSupport.h"

using namespace segrc;

namespace
{
std::string Refusal(const std::string& path)
{
  return test::ErrorOf([&] { ReadStudyFile(path); });
}
} // namespace

TEST(StudyFile, NamesFilesRelativeToItsFolder)
{
  const std::string dir = test::ScratchDir("study-file");
  const std::string path = test::WriteText(dir + "/case.segrc",
                                           "# a study\n"
                                           "image  scan.mha\n"
                                           "--labels sub/labels.nrrd   # the segmentation\n"
                                           "\n"
                                           "tubes /data/vessels.tre\n"
                                           "tube-frame RAS\n");
  StudyReadOptions allow; // the absolute path to the tubes
  allow.allowOutsidePaths = true;
  const StudyFiles files = ReadStudyFile(path, allow);
  EXPECT_EQ(files.image, (std::filesystem::path(dir) / "scan.mha").lexically_normal().string());
  EXPECT_EQ(files.labels,
            (std::filesystem::path(dir) / "sub/labels.nrrd").lexically_normal().string());
  EXPECT_EQ(files.tubes, "/data/vessels.tre");
  EXPECT_EQ(files.tubeOptions.frame, CoordinateFrame::RAS);
}

TEST(StudyFile, ThePhantomLineNamesThePhantomsFiles)
{
  const std::string dir = test::ScratchDir("study-file-phantom");
  const StudyFiles files = ReadStudyFile(test::WriteText(dir + "/phantom.segrc", "phantom .\n"));
  const StudyFiles expected = PhantomFiles(std::filesystem::path(dir).lexically_normal().string());
  EXPECT_EQ(files.image, std::filesystem::path(expected.image).lexically_normal().string());
  EXPECT_EQ(std::filesystem::path(files.tubes).filename(),
            std::filesystem::path(expected.tubes).filename());
}

TEST(StudyFile, BadFilesNameTheFileAndLine)
{
  const std::string dir = test::ScratchDir("study-file-bad");
  const std::string unknown =
    test::WriteText(dir + "/unknown.segrc", "image a.mha\nlabel b.nrrd\n");
  EXPECT_NE(Refusal(unknown).find("unknown.segrc line 2: \"label\" is not a study option"),
            std::string::npos)
    << Refusal(unknown);
  const std::string empty = test::WriteText(dir + "/novalue.segrc", "image\n");
  EXPECT_NE(Refusal(empty).find("novalue.segrc line 1: image has no value"), std::string::npos);
  const std::string twice = test::WriteText(dir + "/twice.segrc", "image a.mha\nimage b.mha\n");
  EXPECT_NE(Refusal(twice).find("twice.segrc line 2: image is given twice"), std::string::npos);
  const std::string nothing = test::WriteText(dir + "/nothing.segrc", "# nothing\n\n");
  EXPECT_NE(Refusal(nothing).find("names no files"), std::string::npos);
  EXPECT_NE(Refusal(dir + "/absent.segrc").find("absent.segrc: no such study file"),
            std::string::npos);
  const std::string big = test::WriteText(dir + "/big.segrc", std::string(70000, '#'));
  EXPECT_NE(Refusal(big).find("at most 65536"), std::string::npos);
  const std::string binary = test::WriteText(dir + "/binary.segrc", std::string("image a\0b", 9));
  EXPECT_NE(Refusal(binary).find("not a text file"), std::string::npos);
  const std::string badValue =
    test::WriteText(dir + "/frame.segrc", "image a.mha\ntube-frame XYZ\n");
  EXPECT_NE(Refusal(badValue).find("--tube-frame must be LPS or RAS"), std::string::npos);
}

// A study file is a document others send: it may name only files in its folder and below,
// unless the user allows more.
TEST(StudyFile, PathsOutsideItsFolderAreRefusedUnlessAllowed)
{
  const std::string dir = test::ScratchDir("study-file-outside");
  const std::string absolute =
    test::WriteText(dir + "/absolute.segrc", "image scan.mha\ntubes /etc/vessels.tre\n");
  EXPECT_NE(Refusal(absolute).find("absolute.segrc line 2: tubes \"/etc/vessels.tre\" is an "
                                   "absolute path"),
            std::string::npos)
    << Refusal(absolute);
  EXPECT_NE(Refusal(absolute).find("--allow-outside-paths"), std::string::npos);
  const std::string up =
    test::WriteText(dir + "/up.segrc", "image sub/../../scan.mha\nlabels sub/../l.nrrd\n");
  EXPECT_NE(Refusal(up).find("up.segrc line 1: image \"sub/../../scan.mha\" leaves the study "
                             "file's folder"),
            std::string::npos)
    << Refusal(up);
  StudyReadOptions allow;
  allow.allowOutsidePaths = true;
  const StudyFiles files = ReadStudyFile(up, allow);
  EXPECT_EQ(files.image, (std::filesystem::path(dir) / "../scan.mha").lexically_normal().string());
  EXPECT_EQ(ReadStudyFile(absolute, allow).tubes, "/etc/vessels.tre");
  // Inside the folder, through a subfolder and back: allowed.
  const StudyFiles inside =
    ReadStudyFile(test::WriteText(dir + "/inside.segrc", "image sub/../scan.mha\n"));
  EXPECT_EQ(inside.image, (std::filesystem::path(dir) / "scan.mha").lexically_normal().string());
}

TEST(StudyFile, CommentsStartOnlyAfterABlankAndThreadsIsNoStudyOption)
{
  const std::string dir = test::ScratchDir("study-file-comments");
  const StudyFiles files = ReadStudyFile(test::WriteText(
    dir + "/hash.segrc", "image scan#1.mha  # the first scan\n#labels x.nrrd\ntubes\tv.tre\t#x\n"));
  EXPECT_EQ(files.image, (std::filesystem::path(dir) / "scan#1.mha").lexically_normal().string());
  EXPECT_TRUE(files.labels.empty());
  EXPECT_EQ(files.tubes, (std::filesystem::path(dir) / "v.tre").lexically_normal().string());
  const std::string threads =
    test::WriteText(dir + "/threads.segrc", "image scan.mha\nthreads 4\n");
  EXPECT_NE(Refusal(threads).find("threads.segrc line 2: \"threads\" is not an option of a "
                                  "study file"),
            std::string::npos)
    << Refusal(threads);
}
