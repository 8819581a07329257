// The doctest runner, compiled once into floe_doctest_main and shared by the
// test sources so editing a test never recompiles doctest's implementation.
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>
