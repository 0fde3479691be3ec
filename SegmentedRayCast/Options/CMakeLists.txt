# segrc_options: the one command-line parser of the programs, the viewer and its module, and how
# option values are read (numbers, whole numbers, sizes). C++17's standard library only: it
# links no other project library, so that each of them can use it.
segrc_add_library(segrc_options NAME Options INSTALL
  SOURCES OptionParser.cxx OptionValues.cxx
  HEADERS OptionParser.h OptionValues.h)
target_link_libraries(segrc_options PRIVATE $<BUILD_INTERFACE:segrc_warnings>)
