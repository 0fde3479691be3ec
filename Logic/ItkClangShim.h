#pragma once
// Force-included into the Logic sources when they are compiled with clang (the fuzzer build).
// It belongs to the library's build, not to the fuzz targets: production code includes nothing
// from Testing/.
// Debian's ITK 5.2 was configured with GCC, and its generated itk_compiler_detection.h stops
// with "Unsupported compiler" for any other compiler. Clang 14 accepts everything that header
// switches on for GCC 12, so it is included here once as if the compiler were GCC 12.2; its
// include guard then keeps the real check from running again.
#pragma clang diagnostic push
#pragma clang diagnostic ignored "-Wbuiltin-macro-redefined"
#pragma push_macro("__GNUC__")
#pragma push_macro("__GNUC_MINOR__")
#undef __clang__
#undef __GNUC__
#define __GNUC__ 12
#undef __GNUC_MINOR__
#define __GNUC_MINOR__ 2
#include <itk_compiler_detection.h>
#pragma pop_macro("__GNUC__")
#pragma pop_macro("__GNUC_MINOR__")
#define __clang__ 1
#pragma clang diagnostic pop
