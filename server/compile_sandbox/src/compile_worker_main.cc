// adcc-compile-worker: compiles one scene upload for adccd in a process of its own
// (compile_sandbox.h says why and how).
#include "adcc/server/compile_sandbox.h"

int main(int argc, char** argv) { return adcc::server::CompileWorkerMain(argc, argv); }
