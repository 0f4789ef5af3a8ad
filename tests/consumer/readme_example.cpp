// The README's "Linking the library" C++ block as the body of main() (run_consumer_test.sh
// extracts it into readme_example_body.inc). It must build against the install and exit 0.
#include <algorithm>
#include <vector>

#include "salamander/salamander.hpp"

int main() {
#include "readme_example_body.inc"
  return r.status == "ok" ? 0 : 1;
}
