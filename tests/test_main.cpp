// The one Catch2 main of every test executable. Debug builds trap floating-point invalid
// operations and division by zero, so a NaN born anywhere under test stops the test where it is
// born (libigl's practice).
#define CATCH_CONFIG_RUNNER
#include <catch2/catch.hpp>

#if !defined(NDEBUG) && defined(__GLIBC__)
#include <fenv.h>
#endif

int main(int argc, char* argv[]) {
#if !defined(NDEBUG) && defined(__GLIBC__)
    feenableexcept(FE_INVALID | FE_DIVBYZERO);
#endif
    return Catch::Session().run(argc, argv);
}
