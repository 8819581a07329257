// Smallest possible floe consumer: the umbrella header must compile on its own
// and the transitive Eigen3/fmt usage requirements must link.
#include <floe/floe.hpp>

#include <fmt/core.h>

int main() {
  fmt::print("floe {}\n", floe::version_string);
  return 0;
}
