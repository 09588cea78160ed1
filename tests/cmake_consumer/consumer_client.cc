// Links adcc::client from the installed package and runs it: with no daemon on a private
// domain, connecting must fail with a clear kUnavailable error (exit 0 means it did).
#include <cstdio>

#include "adcc/client/client.h"

int main() {
  adcc::ClientOptions o;
  o.dds.domain = 229;
  o.connect_timeout = std::chrono::milliseconds(200);
  try {
    adcc::Client client(o);
  } catch (const adcc::ClientError& e) {
    std::printf("%s\n", e.what());
    return e.code() == adcc::ErrorCode::kUnavailable ? 0 : 1;
  }
  return 1;
}
