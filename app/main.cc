#include "app/cli.h"

int main(int argc, char** argv) { return motive::RunCommandLine(argc, argv); }
