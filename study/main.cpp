// talus: the one executable (study/cli.cpp).
#include "study/cli.hpp"

int main(int argc, char** argv) { return talus::talus_main(argc, argv); }
