// talus: the one executable (study/cli/commands.cpp).
#include "study/cli/commands.hpp"
#include "study/common/wait_policy.hpp"

int main(int argc, char** argv) {
  talus::choose_wait_policy(argv);  // before anything else: may run talus again with GOMP_SPINCOUNT set
  return talus::talus_main(argc, argv);
}
