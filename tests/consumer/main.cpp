// A program outside the primer tree, built against an installed primer via find_package.
#include <primer/error.hpp>
#include <primer/version.hpp>

#include <iostream>

int main() {
  std::cout << "primer " << primer::version_string << " consumer ok: " << primer::format_number(0.5)
            << "\n";
  return 0;
}
